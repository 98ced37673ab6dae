// DeferredPipeline: owns the passes and the frame, and wires their inputs and outputs.
//
//   G-buffer ─┬─ shadow map (pcf only) ─┐
//             ├─ SSGI (if on) ──────────┤
//             └─ RT shadow (rt only) ───┴─ deferred lighting ─ tonemap ─ readback
//
// Headless: renderFrame() records one command buffer, submits and waits; GPU timestamps
// per pass come back with it. No render graph: the order above is the whole schedule.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gpu/gpu_timer.h"
#include "renderer/deferred_lighting_pass.h"
#include "renderer/gbuffer_pass.h"
#include "renderer/gpu_scene.h"
#include "renderer/ibl.h"
#include "renderer/rt_accel.h"
#include "renderer/rt_shadow.h"
#include "renderer/shadow_backend.h"
#include "renderer/shadow_map_pass.h"
#include "renderer/tonemap_pass.h"
#include "scene/image_io.h"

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
};

struct FrameTimings {
    std::vector<std::pair<std::string, double>> passes;  // GPU ms, recording order
    double frameMs = 0;                                  // sum of the pass scopes
    double get(const std::string& name) const;           // 0 if the pass did not run
};

class DeferredPipeline {
public:
    DeferredPipeline(const GpuContext& ctx, const Scene& scene, const RenderSettings& settings);
    ~DeferredPipeline();

    void setCamera(const Camera& camera) { camera_ = camera; }
    void setLight(const DirectionalLight& light) { light_ = light; }
    const Camera& camera() const { return camera_; }
    const DirectionalLight& light() const { return light_; }

    FrameTimings renderFrame();
    // World -> Vulkan clip space for the current camera (y down), as the G-buffer uses it.
    glm::mat4 viewProjection() const;

    // Readbacks of the last frame (top row first).
    Image8 readFinal() const;
    Image8 readShadowFactor() const;   // what lighting applied, 255 lit
    ImageRgb32f readPositions() const; // NaN where background
    ImageRgb32f readNormals() const;   // geometric normals the shadow pass used; NaN background
    std::vector<glm::vec4> readHdr() const;  // lighting's linear HDR RGBA (before tonemap)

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
    void updateFrameUniform();

    const GpuContext& ctx_;
    RenderSettings settings_;
    Camera camera_;
    DirectionalLight light_;
    std::unique_ptr<GpuScene> scene_;
    Buffer frameUniform_;
    std::unique_ptr<GBuffer> gbuffer_;
    std::unique_ptr<GBufferPass> gbufferPass_;
    std::unique_ptr<ShadowMapPass> shadowMapPass_;
    std::unique_ptr<Ibl> ibl_;
    std::unique_ptr<SsgiPass> ssgiPass_;
    std::unique_ptr<RtAccel> accel_;
    std::unique_ptr<RtShadowResources> rtResources_;
    std::unique_ptr<RtShadowPass> rtPass_;
    std::unique_ptr<DeferredLightingPass> lightingPass_;
    std::unique_ptr<TonemapPass> tonemapPass_;
    Image neutralSsgi_;   // rgb 0, a 1 (no indirect, no occlusion) when SSGI is off
    Image litMask_;       // 1x1 R8 = 1, bound at binding 7 when RT is not the source
    UniqueSampler clampSampler_;
    GpuTimer timer_;
};

}  // namespace voltex
