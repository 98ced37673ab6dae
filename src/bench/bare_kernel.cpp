#include "bench/bare_kernel.h"

#include <cstring>

#include "gpu/vk_check.h"
#include "shaders/shared/bindings.h"
#include "shaders/shared/rt_shadow.h"

namespace voltex::bench {

namespace {

// A host-visible buffer the GPU writes and the CPU reads: cached memory where the device has
// it (reading write-combined memory is an order of magnitude slower on discrete GPUs).
Buffer readbackBuffer(const GpuContext& ctx, VkDeviceSize size, VkBufferUsageFlags usage, const char* name) {
    const VkMemoryPropertyFlags coherent = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    try {
        return Buffer(ctx, size, usage, coherent | VK_MEMORY_PROPERTY_HOST_CACHED_BIT, name);
    } catch (const VulkanError&) {
        return Buffer(ctx, size, usage, coherent, name);
    }
}

}  // namespace

ShadowRays generateShadowRays(const GpuContext& ctx, const DeferredPipeline& pipeline) {
    const RtShadowResources* rt = pipeline.rtShadowResources();
    if (!rt) throw std::logic_error("generateShadowRays needs an RT backend");
    const GBuffer& g = pipeline.gbuffer();
    const uint32_t w = g.width, h = g.height;
    const VkShaderStageFlags stage = VK_SHADER_STAGE_COMPUTE_BIT;

    // Sets 0 and 1 as the RT shadow pass lays them out (minus the TLAS and the mask, which the
    // setup function does not touch), set 2 the dense ray output.
    UniqueDescriptorSetLayout gbufferLayout = createSetLayout(
        ctx,
        {{VOLTEX_BINDING_RT_POSITION, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, stage},
         {VOLTEX_BINDING_RT_NORMAL, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, stage}},
        "bare gen gbuffer");
    UniqueDescriptorSetLayout dataLayout = createSetLayout(
        ctx, {{VOLTEX_BINDING_RT_UNIFORM, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, stage}}, "bare gen data");
    UniqueDescriptorSetLayout raysLayout = createSetLayout(
        ctx, {{VOLTEX_BINDING_BARE_GEN_RAYS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, stage}}, "bare gen rays");
    static_assert(VOLTEX_SET_RT_GBUFFER == 0 && VOLTEX_SET_RT_DATA == 1 && VOLTEX_SET_BARE_GEN == 2);
    UniquePipelineLayout layout = createPipelineLayout(ctx, {gbufferLayout, dataLayout, raysLayout});
    UniquePipeline gen = createComputePipeline(ctx, layout, "rt_bare_gen.comp");

    // The uniform exactly as RtShadowPass::record() writes it.
    Buffer uniform(ctx, sizeof(gpu::RtShadowUniform), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                   VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, "bare gen uniform");
    gpu::RtShadowUniform u{};
    u.light_direction = glm::normalize(pipeline.light().direction);
    u.width = w;
    u.height = h;
    uniform.write(u);
    const VkDeviceSize bytes = VkDeviceSize(w) * h * sizeof(gpu::BareRay);
    Buffer dense = readbackBuffer(ctx, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "bare gen rays");

    DescriptorPool pool(ctx, 3);
    VkDescriptorSet sets[3] = {pool.allocate(gbufferLayout), pool.allocate(dataLayout), pool.allocate(raysLayout)};
    const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    DescriptorWriter()
        .image(VOLTEX_BINDING_RT_POSITION, g.position.view(), ro)
        .image(VOLTEX_BINDING_RT_NORMAL, g.normal.view(), ro)
        .update(ctx.device(), sets[0]);
    DescriptorWriter().buffer(VOLTEX_BINDING_RT_UNIFORM, uniform, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER).update(ctx.device(), sets[1]);
    DescriptorWriter().buffer(VOLTEX_BINDING_BARE_GEN_RAYS, dense, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER).update(ctx.device(), sets[2]);

    ctx.submitAndWait([&](CommandRecorder& rec) {
        using namespace access;
        rec.require({read(g.position, sampledRead(kCompute)), read(g.normal, sampledRead(kCompute)),
                     write(dense, bufferWrite(kCompute))});
        vkCmdBindPipeline(rec, VK_PIPELINE_BIND_POINT_COMPUTE, gen);
        vkCmdBindDescriptorSets(rec, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 3, sets, 0, nullptr);
        const uint32_t t = VOLTEX_RT_SHADOW_WORKGROUP;
        vkCmdDispatch(rec, (w + t - 1) / t, (h + t - 1) / t, 1);
        rec.require({read(dense, kHostRead)});
    });

    // Coverage and the traced rays, compacted in the order the pass's 8x8 workgroups run.
    std::vector<uint8_t> position = readbackImage(ctx, g.position);
    const float* pos = reinterpret_cast<const float*>(position.data());
    const auto* all = static_cast<const gpu::BareRay*>(dense.data());
    ShadowRays out;
    out.width = w;
    out.height = h;
    out.dense.reserve(size_t(w) * h);
    const uint32_t t = VOLTEX_RT_SHADOW_WORKGROUP;
    for (uint32_t ty = 0; ty < h; ty += t)
        for (uint32_t tx = 0; tx < w; tx += t)
            for (uint32_t y = ty; y < std::min(h, ty + t); ++y)
                for (uint32_t x = tx; x < std::min(w, tx + t); ++x) {
                    const uint32_t p = y * w + x;
                    if (pos[4 * size_t(p) + 3] != 0.0f) ++out.coveredPixels;
                    out.dense.push_back(all[p]);
                    if (all[p].origin.w != 1.0f) continue;
                    out.rays.push_back(all[p]);
                    out.pixels.push_back(p);
                }
    return out;
}

BareShadowKernel::BareShadowKernel(const GpuContext& ctx, RtShadowVariant variant, const RtAccel& accel,
                                   const std::vector<gpu::BareRay>& rays)
    : ctx_(ctx), variant_(variant), accel_(accel), count_(uint32_t(rays.size())), timer_(ctx, 2) {
    const VkShaderStageFlags stage =
        variant == RtShadowVariant::RayQuery ? VK_SHADER_STAGE_COMPUTE_BIT : VK_SHADER_STAGE_RAYGEN_BIT_KHR;
    // Uploaded once here: nothing but the trace happens inside the timed region.
    if (rays.empty())
        rays_ = Buffer(ctx, sizeof(gpu::BareRay), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                       "bare rays");
    else
        rays_ = createDeviceBuffer(ctx, rays.data(), rays.size() * sizeof(gpu::BareRay),
                                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "bare rays");
    hits_ = Buffer(ctx, std::max<VkDeviceSize>(count_, 1) * 4,
                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                   VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "bare hits");

    setLayout_ = createSetLayout(ctx,
                                 {{VOLTEX_BINDING_BARE_TLAS, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, stage},
                                  {VOLTEX_BINDING_BARE_RAYS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, stage},
                                  {VOLTEX_BINDING_BARE_HITS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, stage}},
                                 "bare kernel");
    // The scene set at set 2, where the RT shadow passes have it: the kernel tests alpha with
    // the same alpha_test.glsl and any-hit shader, so it traces exactly the pass's rays.
    emptyLayout_ = createSetLayout(ctx, std::initializer_list<DescriptorBinding>{}, "bare kernel (empty)");
    layout_ = createPipelineLayout(ctx, {setLayout_, emptyLayout_, accel.scene().sceneSetLayout()},
                                   sizeof(gpu::BarePushConstants), stage);
    if (variant == RtShadowVariant::RayQuery)
        pipeline_ = createComputePipeline(ctx, layout_, "rt_bare.comp");
    else
        rtPipeline_ = VisibilityRayPipeline(ctx, layout_, "rt_bare.rgen", "rt_shadow.rmiss",
                                            "bare kernel pipeline", {}, "rt_alpha.rahit");
    pool_ = DescriptorPool(ctx, 1);
    set_ = pool_.allocate(setLayout_);
    DescriptorWriter()
        .accelerationStructure(VOLTEX_BINDING_BARE_TLAS, accel.tlas())
        .buffer(VOLTEX_BINDING_BARE_RAYS, rays_, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)
        .buffer(VOLTEX_BINDING_BARE_HITS, hits_, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)
        .update(ctx.device(), set_);
}


double BareShadowKernel::trace() {
    if (count_ == 0) return 0.0;
    const gpu::BarePushConstants push{count_};
    const bool rq = variant_ == RtShadowVariant::RayQuery;
    const VkPipelineBindPoint bind = rq ? VK_PIPELINE_BIND_POINT_COMPUTE : VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR;
    const VkShaderStageFlags stage = rq ? VK_SHADER_STAGE_COMPUTE_BIT : VK_SHADER_STAGE_RAYGEN_BIT_KHR;
    const VkPhysicalDeviceLimits& limits = ctx_.properties().limits;
    const VkPipelineStageFlags2 stage2 = rq ? access::kCompute : access::kRayTracing;
    ctx_.submitAndWait([&](CommandRecorder& rec) {
        VkCommandBuffer cmd = rec.cmd();
        timer_.begin(cmd);
        // Outside the timed region, as the ray upload is.
        std::vector<ResourceUse> uses{read(accel_.tlasBuffer(), access::accelRead(stage2)),
                                      read(rays_, access::bufferRead(stage2)), write(hits_, access::bufferWrite(stage2))};
        accel_.scene().declareSceneSetReads(uses, stage2);
        rec.require(uses);
        vkCmdBindPipeline(cmd, bind, rtPipeline_ ? rtPipeline_.pipeline() : pipeline_.get());
        vkCmdBindDescriptorSets(cmd, bind, layout_, 0, 1, &set_, 0, nullptr);
        const VkDescriptorSet sceneSet = accel_.scene().sceneSet();
        vkCmdBindDescriptorSets(cmd, bind, layout_, 2, 1, &sceneSet, 0, nullptr);
        vkCmdPushConstants(cmd, layout_, stage, 0, sizeof push, &push);
        timer_.scope(cmd, "bare");
        if (rq) {
            const uint32_t groups = (count_ + VOLTEX_RT_BARE_WORKGROUP - 1) / VOLTEX_RT_BARE_WORKGROUP;
            const uint32_t x = std::min<uint32_t>(groups, VOLTEX_RT_BARE_ROW_GROUPS);
            vkCmdDispatch(cmd, x, (groups + x - 1) / x, 1);
        } else {
            // 1D where the launch width allows (consecutive rays share a warp, as in the tile
            // order above); rows of the widest allowed launch beyond that.
            const uint64_t maxWidth = uint64_t(limits.maxComputeWorkGroupCount[0]) * limits.maxComputeWorkGroupSize[0];
            const uint32_t width = uint32_t(std::min<uint64_t>(count_, maxWidth / 64 * 64));
            rtPipeline_.traceRays(cmd, width, (count_ + width - 1) / width);
        }
        timer_.end(cmd);
    });
    return timer_.results()[0].second;
}

std::vector<uint32_t> BareShadowKernel::readHits() const {
    std::vector<uint32_t> hits(count_);
    if (count_ == 0) return hits;
    Buffer staging = readbackBuffer(ctx_, VkDeviceSize(count_) * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, "bare hits readback");
    ctx_.submitAndWait([&](CommandRecorder& rec) {
        rec.require({read(hits_, {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT}),
                     write(staging, {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT})});
        VkBufferCopy region{0, 0, VkDeviceSize(count_) * 4};
        vkCmdCopyBuffer(rec, hits_, staging, 1, &region);
        rec.require({read(staging, access::kHostRead)});
    });
    memcpy(hits.data(), staging.data(), hits.size() * 4);
    return hits;
}

}  // namespace voltex::bench
