#include "renderer/ssgi_pass.h"

#include "gpu/vk_check.h"
#include "shaders/shared/ssgi.h"

namespace voltex {

SsgiPass::SsgiPass(const GpuContext& ctx, uint32_t width, uint32_t height, const SsgiSettings& settings)
    : ctx_(ctx), settings_(settings) {
    resize(width, height);
    // The output matches the lighting pass's resolution, so texel centres are hit exactly.
    sampler_ = createSampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);

    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    const VkDescriptorType img = VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
    const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    setLayout_ = createSetLayout(ctx,
                                 {{VOLTEX_BINDING_SSGI_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, cs},
                                  {VOLTEX_BINDING_SSGI_GBUFFER_POSITION, img, cs},
                                  {VOLTEX_BINDING_SSGI_GBUFFER_NORMAL, img, cs},
                                  {VOLTEX_BINDING_SSGI_GBUFFER_SHADING, img, cs},
                                  {VOLTEX_BINDING_SSGI_GBUFFER_ALBEDO, img, cs},
                                  {VOLTEX_BINDING_SSGI_GBUFFER_MATERIAL, img, cs},
                                  {VOLTEX_BINDING_SSGI_POSITION, storage, cs},
                                  {VOLTEX_BINDING_SSGI_NORMAL, storage, cs},
                                  {VOLTEX_BINDING_SSGI_RADIANCE, storage, cs},
                                  {VOLTEX_BINDING_SSGI_SOURCE, storage, cs},
                                  {VOLTEX_BINDING_SSGI_TARGET, storage, cs},
                                  {VOLTEX_BINDING_SSGI_LIGHTS, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, cs}},
                                 "ssgi");
    layout_ = createPipelineLayout(ctx, {setLayout_}, sizeof(gpu::SsgiPushConstants), cs);
    prepare_ = createComputePipeline(ctx, layout_, "ssgi_prepare.comp");
    trace_ = createComputePipeline(ctx, layout_, "ssgi_trace.comp");
    denoise_ = createComputePipeline(ctx, layout_, "ssgi_denoise.comp");
    upsample_ = createComputePipeline(ctx, layout_, "ssgi_upsample.comp");
}

SsgiPass::~SsgiPass() = default;

void SsgiPass::resize(uint32_t width, uint32_t height) {
    width_ = width;
    height_ = height;
    traceWidth_ = settings_.halfResolution ? (width + 1) / 2 : width;
    traceHeight_ = settings_.halfResolution ? (height + 1) / 2 : height;
    const VkImageUsageFlags usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    const VkFormat rgba16f = VK_FORMAT_R16G16B16A16_SFLOAT;
    auto traceImage = [&](Image& image, VkFormat format, const char* name) {
        ctx_.retire(std::move(image));
        image = Image(ctx_, {format, traceWidth_, traceHeight_, 1, 1, false, usage, name});
    };
    traceImage(position_, VK_FORMAT_R32G32B32A32_SFLOAT, "ssgi position");
    traceImage(normal_, rgba16f, "ssgi normal");
    traceImage(radiance_, rgba16f, "ssgi radiance");
    traceImage(pingPong_[0], rgba16f, "ssgi trace a");
    traceImage(pingPong_[1], rgba16f, "ssgi trace b");
    ctx_.retire(std::move(output_));
    output_ = Image(ctx_, {rgba16f, width, height, 1, 1, false, usage | VK_IMAGE_USAGE_SAMPLED_BIT, "ssgi output"});
}

void SsgiPass::setInputs(const GBuffer& g, const PerFrameUniform& frameUniform, const PerFrameUniform& lights) {
    gbuffer_ = &g;
    frameUniform_ = &frameUniform;
    lights_ = &lights;
    ctx_.retire(std::move(pool_));
    pool_ = DescriptorPool(ctx_, kSetCount);
    for (VkDescriptorSet& set : sets_) set = pool_.allocate(setLayout_);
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
            .perFrame(VOLTEX_BINDING_SSGI_FRAME, frameUniform)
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
            .perFrame(VOLTEX_BINDING_SSGI_LIGHTS, lights)
            .update(ctx_.device(), sets_[i]);
}

void SsgiPass::record(CommandRecorder& rec) const {
    using namespace access;
    const GBuffer& g = *gbuffer_;
    gpu::SsgiPushConstants pc{};
    pc.params = {settings_.radius, settings_.thickness, settings_.maxScreenRadius, 0.0f};
    pc.config = {settings_.slices, settings_.steps, 0, settings_.halfResolution ? 2u : 1u};
    // Dynamic offsets in binding order: the frame uniform (0), the light list (11).
    const uint32_t offsets[2] = {frameUniform_->offset(rec.frame()), lights_->offset(rec.frame())};
    const uint32_t wg = VOLTEX_SSGI_WORKGROUP;
    auto dispatch = [&](VkPipeline pipeline, int set, uint32_t w, uint32_t h) {
        vkCmdBindPipeline(rec, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
        vkCmdBindDescriptorSets(rec, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &sets_[set], 2, offsets);
        vkCmdPushConstants(rec, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof pc, &pc);
        vkCmdDispatch(rec, (w + wg - 1) / wg, (h + wg - 1) / wg, 1);
    };
    // Each dispatch writes every texel of its outputs: nothing is kept between frames.
    rec.require({read(g.position, sampledRead(kCompute)), read(g.normal, sampledRead(kCompute)),
                 read(g.shadingNormal, sampledRead(kCompute)), read(g.albedo, sampledRead(kCompute)),
                 read(g.material, sampledRead(kCompute)), write(position_, storageWrite(kCompute), true),
                 write(normal_, storageWrite(kCompute), true), write(radiance_, storageWrite(kCompute), true)});
    dispatch(prepare_, kPrepare, traceWidth_, traceHeight_);

    rec.require({read(position_, storageRead(kCompute)), read(normal_, storageRead(kCompute)),
                 read(radiance_, storageRead(kCompute)), write(pingPong_[0], storageWrite(kCompute), true)});
    dispatch(trace_, kTrace, traceWidth_, traceHeight_);

    // The filters weigh by the trace-resolution position and normal (read above, unchanged).
    rec.require({read(position_, storageRead(kCompute)), read(normal_, storageRead(kCompute)),
                 read(pingPong_[0], storageRead(kCompute)), write(pingPong_[1], storageWrite(kCompute), true)});
    dispatch(denoise_, kDenoiseX, traceWidth_, traceHeight_);

    pc.config.z = 1;  // along y
    rec.require({read(pingPong_[1], storageRead(kCompute)), write(pingPong_[0], storageWrite(kCompute), true)});
    dispatch(denoise_, kDenoiseY, traceWidth_, traceHeight_);

    rec.require({read(g.position, sampledRead(kCompute)), read(g.normal, sampledRead(kCompute)),
                 read(position_, storageRead(kCompute)), read(normal_, storageRead(kCompute)),
                 read(pingPong_[0], storageRead(kCompute)), write(output_, storageWrite(kCompute), true)});
    dispatch(upsample_, kUpsample, width_, height_);
}

}  // namespace voltex
