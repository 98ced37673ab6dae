#include "renderer/ssgi_pass.h"

#include "gpu/vk_check.h"
#include "shaders/shared/ssgi.h"

namespace voltex {

SsgiPass::SsgiPass(const GpuContext& ctx, uint32_t width, uint32_t height, const SsgiSettings& settings)
    : ctx_(ctx),
      settings_(settings),
      width_(width),
      height_(height),
      traceWidth_(settings.halfResolution ? (width + 1) / 2 : width),
      traceHeight_(settings.halfResolution ? (height + 1) / 2 : height) {
    const VkImageUsageFlags usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    const VkFormat rgba16f = VK_FORMAT_R16G16B16A16_SFLOAT;
    auto traceImage = [&](VkFormat format, const char* name) {
        return Image(ctx, {format, traceWidth_, traceHeight_, 1, 1, false, usage, name});
    };
    position_ = traceImage(VK_FORMAT_R32G32B32A32_SFLOAT, "ssgi position");
    normal_ = traceImage(rgba16f, "ssgi normal");
    radiance_ = traceImage(rgba16f, "ssgi radiance");
    pingPong_[0] = traceImage(rgba16f, "ssgi trace a");
    pingPong_[1] = traceImage(rgba16f, "ssgi trace b");
    output_ = Image(ctx, {rgba16f, width, height, 1, 1, false, usage | VK_IMAGE_USAGE_SAMPLED_BIT, "ssgi output"});
    // The output matches the lighting pass's resolution, so texel centres are hit exactly.
    sampler_ = createSampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);

    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    const VkDescriptorType img = VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    setLayout_ = createSetLayout(ctx,
                                 {{VOLTEX_BINDING_SSGI_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cs},
                                  {VOLTEX_BINDING_SSGI_GBUFFER_POSITION, img, cs},
                                  {VOLTEX_BINDING_SSGI_GBUFFER_NORMAL, img, cs},
                                  {VOLTEX_BINDING_SSGI_GBUFFER_SHADING, img, cs},
                                  {VOLTEX_BINDING_SSGI_GBUFFER_ALBEDO, img, cs},
                                  {VOLTEX_BINDING_SSGI_GBUFFER_MATERIAL, img, cs},
                                  {VOLTEX_BINDING_SSGI_POSITION, storage, cs},
                                  {VOLTEX_BINDING_SSGI_NORMAL, storage, cs},
                                  {VOLTEX_BINDING_SSGI_RADIANCE, storage, cs},
                                  {VOLTEX_BINDING_SSGI_SOURCE, storage, cs},
                                  {VOLTEX_BINDING_SSGI_TARGET, storage, cs}},
                                 "ssgi");
    layout_ = createPipelineLayout(ctx, {setLayout_}, sizeof(gpu::SsgiPushConstants), cs);
    prepare_ = createComputePipeline(ctx, layout_, "ssgi_prepare.comp");
    trace_ = createComputePipeline(ctx, layout_, "ssgi_trace.comp");
    denoise_ = createComputePipeline(ctx, layout_, "ssgi_denoise.comp");
    upsample_ = createComputePipeline(ctx, layout_, "ssgi_upsample.comp");
    pool_ = DescriptorPool(ctx, kSetCount);
    for (VkDescriptorSet& set : sets_) set = pool_.allocate(setLayout_);
}

SsgiPass::~SsgiPass() = default;

void SsgiPass::setInputs(const GBuffer& g, const Buffer& frameUniform) {
    const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, general = VK_IMAGE_LAYOUT_GENERAL;
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    // Every set holds every binding; what differs is which image each dispatch filters and
    // writes (the ping-pong chain below).
    struct Chain {
        const Image* source;
        const Image* target;
    };
    const Chain chain[kSetCount] = {
        {&pingPong_[0], &pingPong_[0]},  // prepare: writes position/normal/radiance
        {&pingPong_[1], &pingPong_[0]},  // trace
        {&pingPong_[0], &pingPong_[1]},  // denoise x
        {&pingPong_[1], &pingPong_[0]},  // denoise y
        {&pingPong_[0], &output_},       // upsample
    };
    for (int i = 0; i < kSetCount; ++i)
        DescriptorWriter()
            .buffer(VOLTEX_BINDING_SSGI_FRAME, frameUniform, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER)
            .image(VOLTEX_BINDING_SSGI_GBUFFER_POSITION, g.position.view(), ro)
            .image(VOLTEX_BINDING_SSGI_GBUFFER_NORMAL, g.normal.view(), ro)
            .image(VOLTEX_BINDING_SSGI_GBUFFER_SHADING, g.shadingNormal.view(), ro)
            .image(VOLTEX_BINDING_SSGI_GBUFFER_ALBEDO, g.albedo.view(), ro)
            .image(VOLTEX_BINDING_SSGI_GBUFFER_MATERIAL, g.material.view(), ro)
            .image(VOLTEX_BINDING_SSGI_POSITION, position_.view(), general, storage)
            .image(VOLTEX_BINDING_SSGI_NORMAL, normal_.view(), general, storage)
            .image(VOLTEX_BINDING_SSGI_RADIANCE, radiance_.view(), general, storage)
            .image(VOLTEX_BINDING_SSGI_SOURCE, chain[i].source->view(), general, storage)
            .image(VOLTEX_BINDING_SSGI_TARGET, chain[i].target->view(), general, storage)
            .update(ctx_.device(), sets_[i]);
}

void SsgiPass::record(VkCommandBuffer cmd) const {
    const VkPipelineStageFlags2 compute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    // Nothing is kept between frames: every image starts UNDEFINED. The source stage covers
    // the previous frame's lighting pass still reading the output (write-after-read).
    for (const Image* image : {&position_, &normal_, &radiance_, &pingPong_[0], &pingPong_[1], &output_})
        transitionImage(cmd, *image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                        VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0, compute,
                        VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);

    gpu::SsgiPushConstants pc{};
    pc.params = {settings_.radius, settings_.thickness, settings_.maxScreenRadius, 0.0f};
    pc.config = {settings_.slices, settings_.steps, 0, settings_.halfResolution ? 2u : 1u};
    const uint32_t g = VOLTEX_SSGI_WORKGROUP;
    auto dispatch = [&](VkPipeline pipeline, int set, uint32_t w, uint32_t h) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &sets_[set], 0, nullptr);
        vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof pc, &pc);
        vkCmdDispatch(cmd, (w + g - 1) / g, (h + g - 1) / g, 1);
    };
    auto barrier = [&] {
        memoryBarrier(cmd, compute, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, compute,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    };

    dispatch(prepare_, kPrepare, traceWidth_, traceHeight_);
    barrier();
    dispatch(trace_, kTrace, traceWidth_, traceHeight_);
    barrier();
    dispatch(denoise_, kDenoiseX, traceWidth_, traceHeight_);
    barrier();
    pc.config.z = 1;  // along y
    dispatch(denoise_, kDenoiseY, traceWidth_, traceHeight_);
    barrier();
    dispatch(upsample_, kUpsample, width_, height_);
    transitionImage(cmd, output_, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, compute,
                    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

}  // namespace voltex
