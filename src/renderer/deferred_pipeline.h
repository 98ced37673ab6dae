// DeferredPipeline: owns the passes and the frame, and wires their inputs and outputs.
//
//   [skinning + BLAS refit if meshes deform]
//   [history copies if kept] [TLAS rebuild if instances moved]
//      ─ G-buffer ─┬─ shadow map (pcf only) ─────────────────────┐
//                  ├─ SSGI (if on) ──────────────────────────────┤
//                  ├─ RT shadow (rt, hard sun alone) ────────────┤
//                  └─ RT soft shadow ─ shadow denoise (rt, else) ┴─ lighting ─ transparent ─ exposure ─ tonemap ─ fxaa
//
// The transparent pass (rt, scenes with BLEND materials, the final view) composites the
// blended surfaces over the lit image; without rays the G-buffer draws them as coverage.
// Exposure runs when it is automatic, FXAA when it is on and the view is the final image
// (docs/images.md: units, exposure and anti-aliasing).
//
// The soft path (docs/soft_shadows.md) runs whenever a light has a size or there are point
// and spot lights; the spec's one-ray mask traces the hard sun alone, bit-identical to it.
//
// Continuous rendering: submitFrame() records one frame into the FrameRing's next command
// buffer and submits it without waiting for it; the CPU waits only when it reuses the slot
// of the frame two back. Each pass declares what it reads and writes (resource_state.h) and
// the barriers between passes -- and between frames -- are derived from that, so the order
// above is the whole schedule and no pass writes a barrier for its consumer.
//
// Resources: per-frame (uniform slices, TLAS instance slices, command buffers, timestamps),
// transient per frame (G-buffer, mask, HDR: rewritten whole each frame) and persistent (the
// optional history: last frame's shadow factor and G-buffer surface (position, normal), for temporal
// filters). Whatever a resize() or a TLAS change replaces is retired to the context, which
// destroys it when the frames that may use it have completed.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gpu/frame_ring.h"
#include "renderer/deferred_lighting_pass.h"
#include "renderer/exposure_pass.h"
#include "renderer/fxaa_pass.h"
#include "renderer/gbuffer_pass.h"
#include "renderer/gpu_scene.h"
#include "renderer/history_pass.h"
#include "renderer/ibl.h"
#include "renderer/rt_accel.h"
#include "renderer/rt_shadow.h"
#include "renderer/rt_soft_shadow.h"
#include "renderer/shadow_denoise_pass.h"
#include "renderer/shadow_lights.h"
#include "renderer/shadow_backend.h"
#include "renderer/shadow_map_pass.h"
#include "renderer/skinning_pass.h"
#include "renderer/tonemap_pass.h"
#include "renderer/transparent_pass.h"
#include "scene/image_io.h"
#include "shaders/shared/frame.h"

namespace voltex {

class SsgiPass;

struct RenderSettings {
    uint32_t width = 1280;
    uint32_t height = 720;
    ShadowBackend backend = ShadowBackend::Pcf;
    uint32_t viewMode = 0;  // VOLTEX_VIEW_*
    IblOptions ibl;
    bool ssgi = false;
    uint32_t shadowMapResolution = 2048;
    // Keep last frame's shadow factor, position and normal (temporal filters read them).
    bool history = false;
    // Animated scenes: which animation (-1 = rest pose) and the time of the first frame.
    int animation = -1;
    float time = 0.0f;
    uint32_t blasRebuildInterval = 60;  // deforming BLASes: a full rebuild after this many refits
    bool tlasUpdates = false;           // moved instances refit the TLAS instead of rebuilding it
    // Soft shadows (docs/soft_shadows.md): samples per light per pixel per frame.
    uint32_t shadowRays = 1;
    // The denoiser's edge fit (docs/soft_shadows.md, "The edge fit"): meets the quality targets
    // for penumbrae narrower than a pixel, but its GPU cost (on an H100 the sun's 0.169 ms in the
    // 16 frames after a reset and 0.130 ms orbiting, docs/benchmarks.md run 43) is above what the
    // denoiser's budget leaves it: opt-in.
    bool edgeFit = false;
    // Its work list's dispatch row, in workgroups (0: shaders/shared/edge_fit.h's 32768); tests
    // set a few so that a small frame's list takes several rows.
    uint32_t edgeFitRowGroups = 0;
    // The denoiser's temporal stage takes every reprojection tap as within a local light's reach
    // where the light's range and cone cuts lie farther from the pixel than its farthest tap
    // (reachMargin(), shaders/shadow_denoise_common.glsl). Off, it tests every tap: tests hold
    // the two to the same image.
    bool temporalReachShortcut = true;
    // docs/images.md: a manual exposure (EV100), else automatic from the frame's luminance;
    // FXAA on the final view.
    std::optional<float> exposureEv100;
    bool fxaa = true;
};

// The exposure the last frame was tonemapped with.
struct ExposureInfo {
    bool automatic = true;
    float ev100 = 0.0f;
    float averageLuminanceNits = 0.0f;  // the meter's geometric mean (automatic only, else 0)
    float scale = 1.0f;                 // what HDR values were multiplied by before ACES
};

struct FrameTimings {
    std::vector<std::pair<std::string, double>> passes;  // GPU ms, recording order
    double frameMs = 0;                                  // sum of the pass scopes (shadow_denoise is the
                                                         // sum of the denoise_* stages, counted once)
    double get(const std::string& name) const;           // 0 if the pass did not run
};

// What changes between frames, applied by DeferredPipeline::update() before the next one.
struct SceneUpdate {
    std::optional<Camera> camera;
    std::optional<DirectionalLight> light;
    std::optional<std::vector<LocalLight>> localLights;  // the whole list (count may change)
    std::vector<std::pair<uint32_t, glm::mat4>> instanceTransforms;  // instance index, object -> world
    // An animated scene's pose (scene/animation.h): every instance transform, the joints and
    // morph weights the skinning pass deforms with, and the light if it hangs on a node.
    std::optional<Pose> pose;
};

class DeferredPipeline {
public:
    DeferredPipeline(const GpuContext& ctx, const Scene& scene, const RenderSettings& settings);
    ~DeferredPipeline();

    // Camera, light and instance transforms for the frames that follow. Moving an instance
    // rebuilds the TLAS in the next frame (RT backends) and refits the scene bounds.
    void update(const SceneUpdate& change);
    // Recreates every size-dependent image and descriptor set; frames in flight keep theirs.
    void resize(uint32_t width, uint32_t height);

    // Records and submits one frame; returns without waiting for it.
    void submitFrame();
    // Waits for every frame in flight; the timings of the last one.
    FrameTimings finish();
    // submitFrame() + finish(): one frame, rendered and timed.
    FrameTimings renderFrame();
    // Timings of every frame that completed since the last call, oldest first.
    std::vector<FrameTimings> takeCompletedTimings();
    uint64_t framesSubmitted() const { return frames_.framesSubmitted(); }
    // The most pixels of one completed frame that left a blended surface undrawn, beyond the
    // layers a pixel composites (transparent_pass.h); 0 when none did. The demo and the viewer
    // report it: what a file asks for is drawn or said to be missing.
    uint32_t blendedPixelsDropped() const { return blendedPixelsDropped_; }
    // The next frame rebuilds the deforming BLASes (and re-deforms) whatever the interval says.
    void requestBlasRebuild() {
        refitsSinceRebuild_ = 0;
        deformDirty_ = skinningPass_ != nullptr;
    }

    const Camera& camera() const { return camera_; }
    const DirectionalLight& light() const { return light_; }
    const std::vector<LocalLight>& localLights() const { return localLights_; }
    // The dump's light order (docs/soft_shadows.md): the sun if it is enabled, then the local
    // lights. lightCount() is the length of that list.
    uint32_t lightCount() const { return (light_.enabled() ? 1u : 0u) + uint32_t(localLights_.size()); }
    // World -> Vulkan clip space for the current camera (y down), as the G-buffer uses it.
    glm::mat4 viewProjection() const;

    // The tonemapped frame (RGBA8 UNORM holding sRGB-encoded values), for presenting it.
    const Image& finalImage() const { return fxaaActive() ? fxaaPass_->output() : tonemapPass_->output(); }
    // The exposure of the last submitted frame (waits for it).
    ExposureInfo readExposure() const;

    // Readbacks of the last submitted frame (they wait for it; top row first).
    Image8 readFinal() const;
    Image8 readShadowFactor() const;   // what lighting applied, 255 lit
    // The visibility lighting used for light `index` of the dump's order, 255 = fully visible.
    Image8 readVisibility(uint32_t index) const;
    // The soft path's raw visibility of light `index` in the last frame, before the denoiser
    // (docs images; the shadow factor when the soft path did not run).
    Image8 readRawVisibility(uint32_t index) const;
    // Whether the last frame shadowed its point and spot lights (the soft path); PCF lights
    // them unshadowed (docs/soft_shadows.md).
    bool localLightsShadowed() const { return softWasActive_; }
    // Whether the last frame shadowed light `index` of the dump's order: the sun always (by its
    // mask or shadow map), a point or spot light on the soft path; a dark light (colour or
    // intensity 0, VOLTEX_LIGHT_FLAG_DARK) never, as no ray traced it. Throws out_of_range
    // past the lights that frame rendered.
    bool lightShadowed(uint32_t index) const;
    // Whether FXAA runs: on the final view only (debug views show their buffers as they are).
    bool fxaaActive() const { return fxaaPass_ && settings_.viewMode == VOLTEX_VIEW_FINAL; }
    ImageRgb32f readPositions() const; // NaN where background
    ImageRgb32f readNormals() const;   // geometric normals the shadow pass used; NaN background
    std::vector<glm::vec4> readHdr() const;  // lighting's linear HDR RGBA (before tonemap)
    // The G-buffer's motion vectors: pixels from each pixel to where its surface was the
    // frame before (0 on the first frame and on background).
    std::vector<glm::vec2> readMotion() const;
    // The frame before the last one's shadow factor (RenderSettings::history).
    Image8 readPreviousShadowFactor() const;

    const RtAccelStats* accelStats() const { return accel_ ? &accel_->stats() : nullptr; }
    // The last frame's resources, for voltex_bench's bare shadow-ray kernel (it traces the RT
    // pass's rays through the same TLAS). rtAccel/rtShadowResources are null with PCF.
    const GBuffer& gbuffer() const { return *gbuffer_; }
    const RtAccel* rtAccel() const { return accel_.get(); }
    const RtShadowResources* rtShadowResources() const { return rtResources_.get(); }
    const GpuScene& gpuScene() const { return *scene_; }
    const RenderSettings& settings() const { return settings_; }
    const Ibl& ibl() const { return *ibl_; }

private:
    void createSizeDependent();  // G-buffer, RT mask, history, and every pass's bindings
    void bindPasses();
    void writeFrameUniform(uint32_t frame);
    void collectTimings();  // the FrameRing's completed frames into completed_ / lastTimings_
    void collectFrameStats(uint32_t frame);  // slot `frame`'s completed frame's counts
    void prepareSoftShadows();  // history, soft pass and denoiser bound for this light count
    // This frame's light list into slot `frame` (each light's reset flag and restart count
    // against lastShadowLights_); returned for lastShadowLights_ once the frame is submitted.
    gpu::ShadowLightsUniform writeShadowLights(uint32_t frame);
    static FrameTimings toTimings(std::vector<std::pair<std::string, double>> passes);

    const GpuContext& ctx_;
    RenderSettings settings_;
    Camera camera_;
    DirectionalLight light_;
    std::vector<LocalLight> localLights_;
    bool tlasDirty_ = false;
    bool deformDirty_ = false;
    uint32_t refitsSinceRebuild_ = 0;
    Pose pose_;
    glm::mat4 prevViewProj_{1.0f};
    bool viewMoved_ = false, viewMovedBefore_ = false;  // this frame's view differs from the last; the last one's did
    bool historyValid_ = false;  // the history images hold a frame of the current size
    std::unique_ptr<GpuScene> scene_;
    FrameRing frames_;
    PerFrameUniform frameUniform_;
    std::unique_ptr<GBuffer> gbuffer_;
    std::unique_ptr<SkinningPass> skinningPass_;
    std::unique_ptr<GBufferPass> gbufferPass_;
    std::unique_ptr<ShadowMapPass> shadowMapPass_;
    std::unique_ptr<Ibl> ibl_;
    std::unique_ptr<SsgiPass> ssgiPass_;
    std::unique_ptr<RtAccel> accel_;
    std::unique_ptr<RtShadowResources> rtResources_;
    std::unique_ptr<RtShadowPass> rtPass_;
    std::unique_ptr<RtSoftShadowPass> softPass_;
    std::unique_ptr<ShadowDenoisePass> denoisePass_;
    PerFrameUniform shadowLights_;
    gpu::ShadowLightsUniform lastShadowLights_{};
    bool softActive_ = false;      // this frame takes the soft path
    bool softWasActive_ = false;   // the last frame did (its accumulation is usable)
    uint32_t lightsRendered_ = 0;  // lightCount() of the last frame submitted: its images' layers
    Image litVisibility_;          // 1x1x1 RG16F = 1, bound at binding 9 when soft is off
    std::unique_ptr<DeferredLightingPass> lightingPass_;
    std::unique_ptr<TransparentPass> transparentPass_;
    bool transparentActive() const { return transparentPass_ && settings_.viewMode == VOLTEX_VIEW_FINAL; }
    std::unique_ptr<ExposurePass> exposurePass_;
    std::unique_ptr<TonemapPass> tonemapPass_;
    std::unique_ptr<FxaaPass> fxaaPass_;
    std::unique_ptr<History> history_;  // the frame before (renderer/history_pass.h)
    std::unique_ptr<HistoryPass> historyPass_;
    Image neutralSsgi_;   // rgb 0, a 1 (no indirect, no occlusion) when SSGI is off
    Image litMask_;       // 1x1 R8 = 1, bound at binding 7 when RT is not the source
    UniqueSampler clampSampler_;
    FrameTimings lastTimings_;
    std::vector<FrameTimings> completed_;
    uint32_t blendedPixelsDropped_ = 0;
};

}  // namespace voltex
