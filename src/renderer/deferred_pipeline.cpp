#include "renderer/deferred_pipeline.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <glm/gtc/packing.hpp>

#include "gpu/vk_check.h"
#include "renderer/ssgi_pass.h"
#include "shaders/shared/exposure.h"
#include "shaders/shared/frame.h"

namespace voltex {

double FrameTimings::get(const std::string& name) const {
    for (const auto& [n, ms] : passes)
        if (n == name) return ms;
    return 0.0;
}

namespace {
Image makeConstantImage(const GpuContext& ctx, VkFormat format, const void* texel, size_t bytes,
                        const char* name, bool array = false) {
    Image image(ctx, {format, 1, 1, 1, 1, false,
                      VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, name, array});
    uploadImage(ctx, image, texel, bytes);
    return image;
}
}  // namespace

namespace {
// Every mode shades the lights from one uniform list: refuse what does not fit before any
// frame is recorded (a file's light count is otherwise only limited by LoadLimits).
void checkLightCount(const DirectionalLight& sun, const std::vector<LocalLight>& locals) {
    const size_t count = locals.size() + (sun.enabled() ? 1 : 0);
    if (count > VOLTEX_MAX_SHADOW_LIGHTS)
        throw UserError("the scene has " + std::to_string(count) + " lights; Voltex renders at most " +
                        std::to_string(VOLTEX_MAX_SHADOW_LIGHTS) + " (the sun and " +
                        std::to_string(VOLTEX_MAX_SHADOW_LIGHTS - 1) + " point or spot lights)", 2);
}

// Channel x of an RG16F array's layer as 8-bit visibility, 255 = 1 (visibility_<i>.png).
Image8 readVisibilityLayer(const GpuContext& ctx, const Image& image, uint32_t layer) {
    std::vector<uint8_t> raw = readbackImage(ctx, image, layer);
    const uint16_t* h = reinterpret_cast<const uint16_t*>(raw.data());
    Image8 img{image.width(), image.height(), 1, {}};
    img.pixels.resize(size_t(img.width) * img.height);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = uint8_t(std::lround(std::clamp(glm::unpackHalf1x16(h[2 * i]), 0.0f, 1.0f) * 255.0f));
    return img;
}
}  // namespace

DeferredPipeline::DeferredPipeline(const GpuContext& ctx, const Scene& scene,
                                   const RenderSettings& settings)
    : ctx_(ctx), settings_(settings), camera_(scene.camera), light_(scene.light),
      localLights_(scene.localLights), frames_(ctx, 16) {
    checkLightCount(scene.light, scene.localLights);
    const uint32_t w = settings.width, h = settings.height;
    scene_ = std::make_unique<GpuScene>(ctx, scene);
    const bool animated = !scene.nodes.empty();
    // A moving scene keeps the bounds of its whole animation: a fixed depth range and
    // shadow-map fit, instead of ones that breathe with the pose.
    if (animated) scene_->setFixedBounds(animationBounds(scene, settings.animation));
    if (scene_->deforms()) skinningPass_ = std::make_unique<SkinningPass>(ctx, *scene_);
    frameUniform_ = PerFrameUniform(ctx, sizeof(gpu::FrameUniform), kFramesInFlight, "frame uniform");
    // Blended materials: composited over the lit image by the transparent pass where rays are
    // traced, else drawn into the G-buffer as stochastic coverage.
    const bool traceBlended = settings.backend != ShadowBackend::Pcf && scene_->anyBlended();
    gbufferPass_ = std::make_unique<GBufferPass>(ctx, *scene_, frameUniform_, !traceBlended);
    shadowMapPass_ = std::make_unique<ShadowMapPass>(ctx, *scene_, settings.shadowMapResolution);
    ibl_ = std::make_unique<Ibl>(ctx, settings.ibl);
    if (settings.ssgi) ssgiPass_ = std::make_unique<SsgiPass>(ctx, w, h);
    if (settings.backend != ShadowBackend::Pcf) {
        accel_ = std::make_unique<RtAccel>(ctx, *scene_, settings.tlasUpdates);
        rtResources_ = std::make_unique<RtShadowResources>(ctx, w, h);
        const RtShadowVariant variant =
            settings.backend == ShadowBackend::RayQuery ? RtShadowVariant::RayQuery : RtShadowVariant::Pipeline;
        rtPass_ = std::make_unique<RtShadowPass>(ctx, variant, scene_->sceneSetLayout());
        softPass_ = std::make_unique<RtSoftShadowPass>(ctx, variant, scene_->sceneSetLayout());
        denoisePass_ = std::make_unique<ShadowDenoisePass>(ctx);
        if (traceBlended) transparentPass_ = std::make_unique<TransparentPass>(ctx, variant, scene_->sceneSetLayout());
    }
    // Every mode reads the light list: lighting shades point and spot lights from it.
    shadowLights_ = PerFrameUniform(ctx, sizeof(gpu::ShadowLightsUniform), kFramesInFlight, "shadow lights");
    const uint16_t visible[2] = {0x3C00, 0};  // half floats (1, 0)
    litVisibility_ = makeConstantImage(ctx, VK_FORMAT_R16G16_SFLOAT, visible, sizeof visible, "lit visibility", true);
    const uint16_t neutral[4] = {0, 0, 0, 0x3C00};  // half floats (0, 0, 0, 1)
    neutralSsgi_ = makeConstantImage(ctx, VK_FORMAT_R16G16B16A16_SFLOAT, neutral, sizeof neutral, "ssgi neutral");
    const uint8_t lit = 255;
    litMask_ = makeConstantImage(ctx, VK_FORMAT_R8_UNORM, &lit, 1, "lit mask");
    clampSampler_ = createSampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    lightingPass_ = std::make_unique<DeferredLightingPass>(ctx, w, h);
    exposurePass_ = std::make_unique<ExposurePass>(ctx);
    tonemapPass_ = std::make_unique<TonemapPass>(ctx, w, h);
    tonemapPass_->setExposure(!settings.exposureEv100,
                              settings.exposureEv100 ? ExposurePass::scaleForEv100(*settings.exposureEv100) : 1.0f);
    if (settings.fxaa) fxaaPass_ = std::make_unique<FxaaPass>(ctx, w, h);
    createSizeDependent();
    if (animated) {
        SceneUpdate first;
        first.pose = evaluatePose(scene, settings.animation, settings.time);
        update(first);
    } else if (skinningPass_) {
        // Morph targets in a file without animations or skins (no hierarchy to pose) still take
        // their mesh's default weights: deform once, at rest.
        deformDirty_ = true;
    }
}

DeferredPipeline::~DeferredPipeline() {
    // The passes below must outlive the frames still running on the GPU.
    frames_.waitIdle();
}

void DeferredPipeline::createSizeDependent() {
    const uint32_t w = settings_.width, h = settings_.height;
    ctx_.retire(std::move(gbuffer_));
    gbuffer_ = std::make_unique<GBuffer>(ctx_, w, h);
    if (settings_.history || history_) {
        ctx_.retire(std::move(history_));
        history_ = std::make_unique<History>(ctx_, w, h);
    }
    historyValid_ = false;
    softWasActive_ = false;
    if (softPass_) softPass_->setInputs(*gbuffer_, *accel_, shadowLights_, lightCount());
    // Without a history (no soft light yet, so the denoiser does not run) the G-buffer's position
    // stands in for last frame's surface only to complete the descriptor sets: its w is no
    // packed normal (history_surface.glsl), and prepareSoftShadows() makes the history before the
    // denoiser's first frame.
    if (denoisePass_) denoisePass_->setInputs({settings_.edgeFit, gbuffer_.get(), history_ ? &history_->surface : &gbuffer_->position,
                                               &softPass_->rawVisibility(), &shadowLights_, softPass_->layers(),
                                               settings_.edgeFitRowGroups, settings_.temporalReachShortcut});
    bindPasses();
}

void DeferredPipeline::bindPasses() {
    if (ssgiPass_) ssgiPass_->setInputs(*gbuffer_, frameUniform_, shadowLights_);
    if (rtPass_) rtPass_->setInputs(*gbuffer_, *accel_, *rtResources_);
    DeferredLightingPass::Inputs in{};
    in.frameUniform = &frameUniform_;
    in.gbuffer = gbuffer_.get();
    in.shadowMap = &shadowMapPass_->shadowMap();
    in.shadowSampler = shadowMapPass_->comparisonSampler();
    in.shadowUniform = &shadowMapPass_->uniformBuffer();
    in.irradiance = &ibl_->irradianceImage();
    in.prefiltered = &ibl_->prefilteredImage();
    in.brdfLut = &ibl_->brdfLutImage();
    in.iblSampler = ibl_->sampler();
    in.ssgi = ssgiPass_ ? &ssgiPass_->outputImage() : &neutralSsgi_;
    in.ssgiSampler = ssgiPass_ ? ssgiPass_->sampler() : clampSampler_.get();
    in.rtShadow = rtResources_ ? &rtResources_->shadow_texture : &litMask_;
    in.visibility = softActive_ ? &denoisePass_->output() : &litVisibility_;
    in.shadowLights = &shadowLights_;
    lightingPass_->setInputs(in);
    if (transparentPass_)
        transparentPass_->setInputs({&frameUniform_, &shadowLights_, accel_.get(), gbuffer_.get(), &lightingPass_->hdr(),
                                     ibl_.get()});
    exposurePass_->setInputs(lightingPass_->hdr());
    tonemapPass_->setInputs(lightingPass_->hdr(), frameUniform_, exposurePass_->result());
    if (fxaaPass_) fxaaPass_->setInputs(tonemapPass_->output());
    if (history_) {
        if (!historyPass_) historyPass_ = std::make_unique<HistoryPass>(ctx_);
        historyPass_->setInputs({&lightingPass_->shadowFactor(), &gbuffer_->position, &gbuffer_->normal}, *history_);
    }
}

void DeferredPipeline::resize(uint32_t width, uint32_t height) {
    if (width == 0 || height == 0) throw UserError("cannot render a frame of size 0", 2);
    if (width == settings_.width && height == settings_.height) return;
    settings_.width = width;
    settings_.height = height;
    try {
        if (ssgiPass_) ssgiPass_->resize(width, height);
        if (rtResources_) rtResources_->resize(ctx_, width, height);
        lightingPass_->resize(width, height);
        tonemapPass_->resize(width, height);
        if (fxaaPass_) fxaaPass_->resize(width, height);
        createSizeDependent();
    } catch (...) {
        // Out of memory part way: some passes hold images of the new size, and others'
        // descriptor sets still name images just retired. Nothing may be rendered until a
        // resize succeeds; the size 0 makes the next one, even to this size, redo all of it.
        settings_.width = settings_.height = 0;
        throw;
    }
}

void DeferredPipeline::update(const SceneUpdate& change) {
    // All or nothing: what can be refused is checked before anything changes, so that a refused
    // update leaves the pipeline rendering what it did (a light list that became too long
    // would otherwise throw from inside the next frame).
    const size_t instances = scene_->scene().instances.size();
    for (const auto& [instance, transform] : change.instanceTransforms)
        if (instance >= instances)
            throw std::out_of_range("update: no instance " + std::to_string(instance) + " of " + std::to_string(instances));
    if (change.pose && change.pose->instanceTransforms.size() > instances)
        throw std::out_of_range("update: a pose of " + std::to_string(change.pose->instanceTransforms.size()) +
                                " instances for a scene of " + std::to_string(instances));
    // The lights after this update: a pose's (its sun only if it hangs on a node) over the
    // change's own, over the current ones.
    DirectionalLight sun = change.light.value_or(light_);
    const std::vector<LocalLight>* locals = change.localLights ? &*change.localLights : &localLights_;
    if (change.pose) {
        if (scene_->scene().lightNode >= 0) sun = change.pose->light;
        locals = &change.pose->localLights;
    }
    checkLightCount(sun, *locals);

    if (change.camera) camera_ = *change.camera;
    light_ = sun;
    if (locals != &localLights_) localLights_ = *locals;
    for (const auto& [instance, transform] : change.instanceTransforms) {
        scene_->setInstanceTransform(instance, transform);
        tlasDirty_ = true;
    }
    if (change.pose) {
        const Pose& pose = *change.pose;
        for (uint32_t i = 0; i < pose.instanceTransforms.size(); ++i)
            scene_->setInstanceTransform(i, pose.instanceTransforms[i]);
        tlasDirty_ = true;
        if (skinningPass_) {
            pose_ = pose;
            deformDirty_ = true;
        }
    }
}

glm::mat4 DeferredPipeline::viewProjection() const {
    const ClipRange clip = clipRange(camera_, scene_->bounds());
    const float aspect = float(settings_.width) / float(settings_.height);
    return camera_.projectionMatrix(aspect, clip.znear, clip.zfar) * camera_.view();
}

void DeferredPipeline::writeFrameUniform(uint32_t frame) {
    const Bounds b = scene_->bounds();
    const float radius = std::max(b.radius(), 1e-6f);
    gpu::FrameUniform u{};
    u.viewProj = viewProjection();
    u.invViewProj = glm::inverse(u.viewProj);
    u.cameraPos = glm::vec4(camera_.eye, 1.0f);
    const glm::vec3 forward = camera_.target - camera_.eye;
    u.viewDirection = glm::vec4(glm::length(forward) > 0.0f ? glm::normalize(forward) : glm::vec3(0, 0, -1),
                                camera_.projection == Projection::Orthographic ? 1.0f : 0.0f);
    u.lightDir = glm::vec4(glm::normalize(light_.direction), 0.0f);
    // The sun's illuminance in lux, in the renderer's units (shaders/shared/exposure.h).
    u.lightColor = glm::vec4(light_.color * light_.intensity / float(VOLTEX_NITS_PER_UNIT), 0.0f);
    u.ambient = glm::vec4(0.30f, 0.34f, 0.40f, 1.0f);
    uint32_t source = settings_.backend == ShadowBackend::Pcf ? VOLTEX_SHADOW_SOURCE_PCF
                      : softActive_                           ? VOLTEX_SHADOW_SOURCE_SOFT
                                                              : VOLTEX_SHADOW_SOURCE_RT;
    u.options = {source, settings_.viewMode, ibl_->enabled() ? 1u : 0u, ssgiPass_ ? 1u : 0u};
    u.viewport = {float(settings_.width), float(settings_.height), 1.0f / settings_.width,
                  1.0f / settings_.height};
    u.sceneScale = {radius, 0, 0, 0};
    u.prevViewProj = framesSubmitted() == 0 ? u.viewProj : prevViewProj_;
    viewMovedBefore_ = viewMoved_;
    viewMoved_ = u.prevViewProj != u.viewProj;
    prevViewProj_ = u.viewProj;
    frameUniform_.write(frame, u);
}

void DeferredPipeline::prepareSoftShadows() {
    const bool soft = softPass_ && needsSoftShadows(light_, localLights_);
    const bool layersChanged = soft && softPass_->layers() != std::max(lightCount(), 1u);
    if (soft && (!history_ || layersChanged)) {
        // The denoiser reprojects against last frame's G-buffer: keep it from now on.
        if (!history_) history_ = std::make_unique<History>(ctx_, settings_.width, settings_.height);
        createSizeDependent();  // fresh soft images for this light count, the history restarts
    }
    if (soft != softActive_) {
        softActive_ = soft;
        bindPasses();  // lighting reads the denoised visibility or the constant "lit" one
    }
}

gpu::ShadowLightsUniform DeferredPipeline::writeShadowLights(uint32_t frame) {
    ShadowLightsFrame f;
    f.width = settings_.width;
    f.height = settings_.height;
    f.eye = camera_.eye;
    f.yfov = camera_.yfov;
    f.samples = settings_.shadowRays;
    f.frameIndex = uint32_t(framesSubmitted());
    f.viewStopped = viewMovedBefore_ && !viewMoved_;
    f.sceneRadius = scene_->bounds().radius();
    // The denoiser may reuse last frame's accumulation only when there is one for this image.
    const bool reusable = softActive_ && softWasActive_ && historyValid_;
    // Nothing the rays meet moved since last frame (a pose or deformation rebuilds the TLAS).
    f.sameGeometry = reusable && !tlasDirty_ && !(skinningPass_ && deformDirty_);
    const gpu::ShadowLightsUniform u = packShadowLights(light_, localLights_, f, reusable ? &lastShadowLights_ : nullptr);
    shadowLights_.write(frame, u);
    return u;
}

void DeferredPipeline::submitFrame() {
    if (settings_.width == 0) throw std::logic_error("submitFrame: the last resize() failed; resize again first");
    prepareSoftShadows();
    CommandRecorder rec = frames_.begin();
    // A frame whose recording throws is ended unsubmitted, not left open: the next one can begin.
    struct AbandonUnlessSubmitted {
        FrameRing& ring;
        ~AbandonUnlessSubmitted() { ring.abandon(); }
    } abandonUnlessSubmitted{frames_};
    const uint32_t frame = rec.frame();
    collectFrameStats(frame);  // begin() waited for the slot's last frame
    writeFrameUniform(frame);
    // What the next frame compares its lights with, once this one is submitted: a frame that
    // is abandoned rendered nothing, and a reset it saw must still be seen by the next.
    const gpu::ShadowLightsUniform shadowLights = writeShadowLights(frame);
    scene_->latchPreviousTransforms(frame);
    shadowMapPass_->setLight(frame, light_.direction);  // lighting reads it in every mode
    GpuTimer& timer = frames_.timer();
    timer.begin(rec);
    auto pass = [&](const char* name, auto&& record) {
        timer.scope(rec, name);
        record();
        timer.end(rec);
    };

    if (history_ && historyValid_)
        pass("history", [&] {  // before this frame overwrites what the last one left
            historyPass_->record(rec);
        });
    if (scene_->deforms()) pass("previous_vertices", [&] { scene_->recordPreviousVertices(rec); });
    if (skinningPass_ && deformDirty_) {
        skinningPass_->setPose(frame, pose_);
        pass("skinning", [&] { skinningPass_->record(rec); });
        if (accel_) {
            const bool rebuild = refitsSinceRebuild_ == 0 || refitsSinceRebuild_ >= settings_.blasRebuildInterval;
            pass(rebuild ? "blas_rebuild" : "blas_refit", [&] { accel_->recordBlasRefit(rec, rebuild); });
            refitsSinceRebuild_ = rebuild ? 1 : refitsSinceRebuild_ + 1;
            // The TLAS holds its instances' bounds from their BLASes as they were: deformed
            // geometry outside them is never traced. A pose moves instances too and marks it
            // already; a file's morph targets at rest (no pose) and requestBlasRebuild() do not.
            tlasDirty_ = true;
        }
        deformDirty_ = false;
    }
    if (accel_ && tlasDirty_) {
        pass(accel_->tlasUpdates() ? "tlas_update" : "tlas_build", [&] { accel_->recordTlasBuild(rec); });
        tlasDirty_ = false;
    }
    pass("gbuffer", [&] { gbufferPass_->record(rec, *gbuffer_); });
    if (settings_.backend == ShadowBackend::Pcf) pass("shadow_map", [&] { shadowMapPass_->record(rec); });
    if (ssgiPass_) pass("ssgi", [&] { ssgiPass_->record(rec); });
    if (rtPass_ && softActive_) {
        pass("rt_soft_shadow", [&] { softPass_->record(rec); });
        // Each of the denoiser's stages is a scope of its own; FrameTimings adds their sum
        // as "shadow_denoise".
        bool open = false;
        denoisePass_->record(rec, [&](const char* stage) {
            if (open) timer.end(rec);
            timer.scope(rec, stage);
            open = true;
        });
        if (open) timer.end(rec);
    } else if (rtPass_) {
        pass("rt_shadow", [&] { rtPass_->record(rec, *rtResources_, light_.direction); });
    }
    pass("lighting", [&] { lightingPass_->record(rec); });
    if (transparentActive()) pass("transparent", [&] { transparentPass_->record(rec); });
    if (!settings_.exposureEv100) pass("exposure", [&] { exposurePass_->record(rec); });
    pass("tonemap", [&] { tonemapPass_->record(rec); });
    if (fxaaActive()) pass("fxaa", [&] { fxaaPass_->record(rec); });
    frames_.submit();
    lastShadowLights_ = shadowLights;
    historyValid_ = history_ != nullptr;
    softWasActive_ = softActive_;
    lightsRendered_ = lightCount();
}

FrameTimings DeferredPipeline::toTimings(std::vector<std::pair<std::string, double>> passes) {
    FrameTimings t;
    t.passes = std::move(passes);
    double denoise = 0.0;
    bool denoised = false;
    for (const auto& p : t.passes) {
        t.frameMs += p.second;
        if (p.first.starts_with("denoise_")) {
            denoise += p.second;
            denoised = true;
        }
    }
    // The denoiser as one pass, as the benchmark and the demo's report count it (after its
    // stages, and not in the frame's sum twice).
    if (denoised) t.passes.emplace_back("shadow_denoise", denoise);
    return t;
}

void DeferredPipeline::collectTimings() {
    for (auto& passes : frames_.takeCompletedTimings()) completed_.push_back(toTimings(std::move(passes)));
    if (!completed_.empty()) lastTimings_ = completed_.back();
}

std::vector<FrameTimings> DeferredPipeline::takeCompletedTimings() {
    collectTimings();
    return std::exchange(completed_, {});
}

void DeferredPipeline::collectFrameStats(uint32_t frame) {
    if (transparentPass_)
        blendedPixelsDropped_ = std::max(blendedPixelsDropped_, transparentPass_->takeDroppedPixels(frame));
}

FrameTimings DeferredPipeline::finish() {
    frames_.waitIdle();
    for (uint32_t f = 0; f < kFramesInFlight; ++f) collectFrameStats(f);
    collectTimings();
    return lastTimings_;
}

FrameTimings DeferredPipeline::renderFrame() {
    submitFrame();
    FrameTimings t = finish();
    completed_.clear();
    return t;
}

Image8 DeferredPipeline::readFinal() const {
    Image8 img{settings_.width, settings_.height, 4, {}};
    img.pixels = readbackImage(ctx_, finalImage());
    return img;
}

ExposureInfo DeferredPipeline::readExposure() const {
    ExposureInfo e;
    e.automatic = !settings_.exposureEv100;
    if (!e.automatic) {
        e.ev100 = *settings_.exposureEv100;
        e.scale = ExposurePass::scaleForEv100(e.ev100);
        return e;
    }
    const gpu::ExposureResult r = exposurePass_->readResult();
    e.ev100 = r.ev100;
    e.averageLuminanceNits = std::exp2(r.averageLog2Nits);
    e.scale = r.scale;
    return e;
}

Image8 DeferredPipeline::readShadowFactor() const {
    Image8 img{settings_.width, settings_.height, 1, {}};
    img.pixels = readbackImage(ctx_, lightingPass_->shadowFactor());
    return img;
}

Image8 DeferredPipeline::readVisibility(uint32_t index) const {
    // The images hold the lights of the last frame submitted; an update() since may have
    // changed the list without a frame that renders it.
    if (index >= lightsRendered_)
        throw std::out_of_range("light " + std::to_string(index) + " of the " + std::to_string(lightsRendered_) +
                                " the last frame rendered");
    // Without the soft path (PCF, or the hard mask of a sun alone) only the sun is shadowed:
    // its visibility is the shadow factor, and a point or spot light lights every pixel it
    // reaches unoccluded (deferred_lighting.comp), visibility 1.
    // A dark light lit nothing and was traced by no ray: unshadowed, as such a point light is.
    if (!lightShadowed(index))
        return Image8{settings_.width, settings_.height, 1,
                      std::vector<uint8_t>(size_t(settings_.width) * settings_.height, 255)};
    if (!softWasActive_) return readShadowFactor();  // the sun's (lightShadowed: index 0, a sun)
    return readVisibilityLayer(ctx_, denoisePass_->output(), index);
}

bool DeferredPipeline::lightShadowed(uint32_t index) const {
    if (index >= lightsRendered_)
        throw std::out_of_range("light " + std::to_string(index) + " of the " + std::to_string(lightsRendered_) +
                                " the last frame rendered");
    if (!softWasActive_) return index == 0 && light_.enabled();
    return (lastShadowLights_.lights[index].params.y & VOLTEX_LIGHT_FLAG_DARK) == 0u;
}

Image8 DeferredPipeline::readRawVisibility(uint32_t index) const {
    if (!softWasActive_ || index >= lightsRendered_) return readVisibility(index);  // the same answer or error
    return readVisibilityLayer(ctx_, softPass_->rawVisibility(), index);
}

Image8 DeferredPipeline::readPreviousShadowFactor() const {
    if (!history_) throw std::logic_error("readPreviousShadowFactor: RenderSettings::history is off");
    Image8 img{settings_.width, settings_.height, 1, {}};
    img.pixels = readbackImage(ctx_, history_->shadowFactor);
    return img;
}

ImageRgb32f DeferredPipeline::readPositions() const {
    std::vector<uint8_t> raw = readbackImage(ctx_, gbuffer_->position);
    ImageRgb32f img{settings_.width, settings_.height, {}};
    const float* f = reinterpret_cast<const float*>(raw.data());
    const float nan = std::numeric_limits<float>::quiet_NaN();
    img.pixels.resize(size_t(img.width) * img.height);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = f[4 * i + 3] == 0.0f ? glm::vec3(nan) : glm::vec3(f[4 * i], f[4 * i + 1], f[4 * i + 2]);
    return img;
}

ImageRgb32f DeferredPipeline::readNormals() const {
    std::vector<uint8_t> raw = readbackImage(ctx_, gbuffer_->normal);
    std::vector<uint8_t> pos = readbackImage(ctx_, gbuffer_->position);
    const uint16_t* h = reinterpret_cast<const uint16_t*>(raw.data());
    const float* p = reinterpret_cast<const float*>(pos.data());
    ImageRgb32f img{settings_.width, settings_.height, {}};
    const float nan = std::numeric_limits<float>::quiet_NaN();
    img.pixels.resize(size_t(img.width) * img.height);
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        if (p[4 * i + 3] == 0.0f) {
            img.pixels[i] = glm::vec3(nan);
            continue;
        }
        // The shadow pass normalises what it reads; dump exactly that vector.
        glm::vec3 n(glm::unpackHalf1x16(h[4 * i]), glm::unpackHalf1x16(h[4 * i + 1]), glm::unpackHalf1x16(h[4 * i + 2]));
        img.pixels[i] = glm::normalize(n);
    }
    return img;
}

std::vector<glm::vec2> DeferredPipeline::readMotion() const {
    std::vector<uint8_t> raw = readbackImage(ctx_, gbuffer_->motion);
    const uint16_t* h = reinterpret_cast<const uint16_t*>(raw.data());
    std::vector<glm::vec2> img(size_t(settings_.width) * settings_.height);
    for (size_t i = 0; i < img.size(); ++i) img[i] = {glm::unpackHalf1x16(h[2 * i]), glm::unpackHalf1x16(h[2 * i + 1])};
    return img;
}

std::vector<glm::vec4> DeferredPipeline::readHdr() const {
    std::vector<uint8_t> raw = readbackImage(ctx_, lightingPass_->hdr());
    const uint16_t* h = reinterpret_cast<const uint16_t*>(raw.data());
    std::vector<glm::vec4> img(size_t(settings_.width) * settings_.height);
    for (size_t i = 0; i < img.size(); ++i)
        img[i] = {glm::unpackHalf1x16(h[4 * i]), glm::unpackHalf1x16(h[4 * i + 1]), glm::unpackHalf1x16(h[4 * i + 2]),
                  glm::unpackHalf1x16(h[4 * i + 3])};
    return img;
}

}  // namespace voltex
