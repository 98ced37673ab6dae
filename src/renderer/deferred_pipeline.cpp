#include "renderer/deferred_pipeline.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>

#include "gpu/vk_check.h"
#include "renderer/ssgi_pass.h"
#include "shaders/shared/frame.h"

namespace voltex {

double FrameTimings::get(const std::string& name) const {
    for (const auto& [n, ms] : passes)
        if (n == name) return ms;
    return 0.0;
}

namespace {
Image makeConstantImage(const GpuContext& ctx, VkFormat format, const void* texel, size_t bytes,
                        const char* name) {
    Image image(ctx, {format, 1, 1, 1, 1, false,
                      VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, name});
    uploadImage(ctx, image, texel, bytes);
    return image;
}
}  // namespace

DeferredPipeline::DeferredPipeline(const GpuContext& ctx, const Scene& scene,
                                   const RenderSettings& settings)
    : ctx_(ctx), settings_(settings), camera_(scene.camera), light_(scene.light), timer_(ctx, 16) {
    const uint32_t w = settings.width, h = settings.height;
    scene_ = std::make_unique<GpuScene>(ctx, scene);
    frameUniform_ = Buffer(ctx, sizeof(gpu::FrameUniform), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                           VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                           "frame uniform");
    gbuffer_ = std::make_unique<GBuffer>(ctx, w, h);
    gbufferPass_ = std::make_unique<GBufferPass>(ctx, *scene_, frameUniform_);
    shadowMapPass_ = std::make_unique<ShadowMapPass>(ctx, *scene_, settings.shadowMapResolution);
    ibl_ = std::make_unique<Ibl>(ctx, settings.ibl);
    if (settings.ssgi) {
        ssgiPass_ = std::make_unique<SsgiPass>(ctx, w, h);
        ssgiPass_->setInputs(*gbuffer_, frameUniform_);
    }
    if (settings.backend != ShadowBackend::Pcf) {
        accel_ = std::make_unique<RtAccel>(ctx, *scene_);
        rtResources_ = std::make_unique<RtShadowResources>(ctx, w, h);
        rtPass_ = std::make_unique<RtShadowPass>(
            ctx, settings.backend == ShadowBackend::RayQuery ? RtShadowVariant::RayQuery
                                                             : RtShadowVariant::Pipeline);
        rtPass_->setInputs(*gbuffer_, *accel_, *rtResources_);
    }
    const uint16_t neutral[4] = {0, 0, 0, 0x3C00};  // half floats (0, 0, 0, 1)
    neutralSsgi_ = makeConstantImage(ctx, VK_FORMAT_R16G16B16A16_SFLOAT, neutral, sizeof neutral, "ssgi neutral");
    const uint8_t lit = 255;
    litMask_ = makeConstantImage(ctx, VK_FORMAT_R8_UNORM, &lit, 1, "lit mask");
    clampSampler_ = createSampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);

    // The shadow map is bound in every mode; give it a defined layout even if never drawn.
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        transitionImage(cmd, shadowMapPass_->shadowMap(), VK_IMAGE_LAYOUT_UNDEFINED,
                        VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                        VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT);
    });

    lightingPass_ = std::make_unique<DeferredLightingPass>(ctx, w, h);
    DeferredLightingPass::Inputs in{};
    in.frameUniform = &frameUniform_;
    in.gbuffer = gbuffer_.get();
    in.shadowMap = shadowMapPass_->shadowMap().view();
    in.shadowSampler = shadowMapPass_->comparisonSampler();
    in.shadowUniform = &shadowMapPass_->uniformBuffer();
    in.irradiance = ibl_->irradiance();
    in.prefiltered = ibl_->prefiltered();
    in.brdfLut = ibl_->brdfLut();
    in.iblSampler = ibl_->sampler();
    in.ssgi = ssgiPass_ ? ssgiPass_->output() : neutralSsgi_.view();
    in.ssgiSampler = ssgiPass_ ? ssgiPass_->sampler() : clampSampler_.get();
    in.rtShadow = rtResources_ ? rtResources_->shadow_view() : litMask_.view();
    lightingPass_->setInputs(in);
    tonemapPass_ = std::make_unique<TonemapPass>(ctx, w, h);
    tonemapPass_->setInputs(lightingPass_->hdr().view(), frameUniform_);
}

DeferredPipeline::~DeferredPipeline() = default;

glm::mat4 DeferredPipeline::viewProjection() const {
    const Bounds b = scene_->bounds();
    const float radius = std::max(b.radius(), 1e-6f);
    const float dist = glm::length(camera_.eye - b.center());
    const float zfar = dist + 2.0f * radius;
    const float znear = std::max(zfar * 1e-4f, std::max(dist - 1.5f * radius, 0.0f) * 0.5f);
    const float aspect = float(settings_.width) / float(settings_.height);
    glm::mat4 proj = glm::perspectiveRH_ZO(camera_.yfov, aspect, znear, zfar);
    proj[1][1] *= -1.0f;  // Vulkan's clip-space y points down
    return proj * glm::lookAt(camera_.eye, camera_.target, camera_.up);
}

void DeferredPipeline::updateFrameUniform() {
    const Bounds b = scene_->bounds();
    const float radius = std::max(b.radius(), 1e-6f);
    gpu::FrameUniform u{};
    u.viewProj = viewProjection();
    u.invViewProj = glm::inverse(u.viewProj);
    u.cameraPos = glm::vec4(camera_.eye, 1.0f);
    u.lightDir = glm::vec4(glm::normalize(light_.direction), 0.0f);
    u.lightColor = glm::vec4(light_.color * light_.intensity, 0.0f);
    u.ambient = glm::vec4(0.30f, 0.34f, 0.40f, 1.0f);
    uint32_t source = settings_.backend == ShadowBackend::Pcf ? VOLTEX_SHADOW_SOURCE_PCF
                                                              : VOLTEX_SHADOW_SOURCE_RT;
    u.options = {source, settings_.viewMode, ibl_->enabled() ? 1u : 0u, ssgiPass_ ? 1u : 0u};
    u.viewport = {float(settings_.width), float(settings_.height), 1.0f / settings_.width,
                  1.0f / settings_.height};
    u.sceneScale = {radius, 0, 0, 0};
    frameUniform_.write(u);
}

FrameTimings DeferredPipeline::renderFrame() {
    updateFrameUniform();
    shadowMapPass_->setLight(light_.direction);
    ctx_.submitAndWait([&](VkCommandBuffer cmd) {
        timer_.begin(cmd);
        timer_.scope(cmd, "gbuffer");
        gbufferPass_->record(cmd, *gbuffer_);
        timer_.end(cmd);
        if (settings_.backend == ShadowBackend::Pcf) {
            timer_.scope(cmd, "shadow_map");
            shadowMapPass_->record(cmd);
            timer_.end(cmd);
        }
        if (ssgiPass_) {
            timer_.scope(cmd, "ssgi");
            ssgiPass_->record(cmd);
            timer_.end(cmd);
        }
        if (rtPass_) {
            timer_.scope(cmd, "rt_shadow");
            rtPass_->record(cmd, *rtResources_, light_.direction);
            timer_.end(cmd);
        }
        timer_.scope(cmd, "lighting");
        lightingPass_->record(cmd);
        timer_.end(cmd);
        timer_.scope(cmd, "tonemap");
        tonemapPass_->record(cmd);
        timer_.end(cmd);
    });
    FrameTimings t;
    t.passes = timer_.results();
    for (const auto& p : t.passes) t.frameMs += p.second;
    return t;
}

Image8 DeferredPipeline::readFinal() const {
    Image8 img{settings_.width, settings_.height, 4, {}};
    img.pixels = readbackImage(ctx_, tonemapPass_->output(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    return img;
}

Image8 DeferredPipeline::readShadowFactor() const {
    Image8 img{settings_.width, settings_.height, 1, {}};
    img.pixels = readbackImage(ctx_, lightingPass_->shadowFactor(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    return img;
}

ImageRgb32f DeferredPipeline::readPositions() const {
    std::vector<uint8_t> raw = readbackImage(ctx_, gbuffer_->position, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    ImageRgb32f img{settings_.width, settings_.height, {}};
    const float* f = reinterpret_cast<const float*>(raw.data());
    const float nan = std::numeric_limits<float>::quiet_NaN();
    img.pixels.resize(size_t(img.width) * img.height);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = f[4 * i + 3] == 0.0f ? glm::vec3(nan) : glm::vec3(f[4 * i], f[4 * i + 1], f[4 * i + 2]);
    return img;
}

ImageRgb32f DeferredPipeline::readNormals() const {
    std::vector<uint8_t> raw = readbackImage(ctx_, gbuffer_->normal, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    std::vector<uint8_t> pos = readbackImage(ctx_, gbuffer_->position, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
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

std::vector<glm::vec4> DeferredPipeline::readHdr() const {
    std::vector<uint8_t> raw = readbackImage(ctx_, lightingPass_->hdr(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    const uint16_t* h = reinterpret_cast<const uint16_t*>(raw.data());
    std::vector<glm::vec4> img(size_t(settings_.width) * settings_.height);
    for (size_t i = 0; i < img.size(); ++i)
        img[i] = {glm::unpackHalf1x16(h[4 * i]), glm::unpackHalf1x16(h[4 * i + 1]), glm::unpackHalf1x16(h[4 * i + 2]),
                  glm::unpackHalf1x16(h[4 * i + 3])};
    return img;
}

}  // namespace voltex
