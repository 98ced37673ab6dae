#include "renderer/shadow_denoise_pass.h"

#include <string>

#include "common/errors.h"
#include "shaders/shared/bindings.h"
#include "shaders/shared/edge_fit.h"

namespace voltex {

namespace {
constexpr VkImageUsageFlags kUsage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                     VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
uint32_t groups(uint32_t n, uint32_t g) { return (n + g - 1) / g; }
}  // namespace

ShadowDenoisePass::ShadowDenoisePass(const GpuContext& ctx) : ctx_(ctx) {
    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    const VkDescriptorType img = VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
    setLayout_ = createSetLayout(ctx,
                                 {{VOLTEX_BINDING_DENOISE_LIGHTS, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, cs},
                                  {VOLTEX_BINDING_DENOISE_POSITION, img, cs},
                                  {VOLTEX_BINDING_DENOISE_NORMAL, img, cs},
                                  {VOLTEX_BINDING_DENOISE_MOTION, img, cs},
                                  {VOLTEX_BINDING_DENOISE_PREV_SURFACE, img, cs},
                                  {VOLTEX_BINDING_DENOISE_INPUT, img, cs},
                                  {VOLTEX_BINDING_DENOISE_AUX, img, cs},
                                  {VOLTEX_BINDING_DENOISE_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs},
                                  {VOLTEX_BINDING_DENOISE_SIDE_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs},
                                  {VOLTEX_BINDING_DENOISE_PREV_LABELS, img, cs},
                                  {VOLTEX_BINDING_DENOISE_LABELS, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs},
                                  {VOLTEX_BINDING_DENOISE_FIT_LIST, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs}},
                                 "shadow denoise");
    layout_ = createPipelineLayout(ctx, {setLayout_});
    temporal_ = createComputePipeline(ctx, layout_, "shadow_temporal.comp");
    along_ = createComputePipeline(ctx, layout_, "shadow_spatial_along.comp");
    across_ = createComputePipeline(ctx, layout_, "shadow_spatial_across.comp");
}

void ShadowDenoisePass::writeSet(VkDescriptorSet set, const Image& input, const Image& aux, const Image& output,
                                 const Image& sideOutput, const Image& labels, const Image& previousLabels) const {
    const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    const GBuffer& g = *in_.gbuffer;
    DescriptorWriter()
        .perFrame(VOLTEX_BINDING_DENOISE_LIGHTS, *in_.lights)
        .image(VOLTEX_BINDING_DENOISE_POSITION, g.position.view(), ro)
        .image(VOLTEX_BINDING_DENOISE_NORMAL, g.normal.view(), ro)
        .image(VOLTEX_BINDING_DENOISE_MOTION, g.motion.view(), ro)
        .image(VOLTEX_BINDING_DENOISE_PREV_SURFACE, in_.previousSurface->view(), ro)
        .image(VOLTEX_BINDING_DENOISE_INPUT, input.view(), ro)
        .image(VOLTEX_BINDING_DENOISE_AUX, aux.view(), ro)
        .image(VOLTEX_BINDING_DENOISE_OUTPUT, output.view(), VK_IMAGE_LAYOUT_GENERAL, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .image(VOLTEX_BINDING_DENOISE_SIDE_OUTPUT, sideOutput.view(), VK_IMAGE_LAYOUT_GENERAL,
               VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .image(VOLTEX_BINDING_DENOISE_PREV_LABELS, previousLabels.view(), ro)
        .image(VOLTEX_BINDING_DENOISE_LABELS, labels.view(), VK_IMAGE_LAYOUT_GENERAL, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .buffer(VOLTEX_BINDING_DENOISE_FIT_LIST, fitList_, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)
        .update(ctx_.device(), set);
}

void ShadowDenoisePass::setInputs(const Inputs& in) {
    in_ = in;
    const uint32_t rows = in.edgeFitRowGroups ? in.edgeFitRowGroups : VOLTEX_EDGE_FIT_ROW_GROUPS;
    // The temporal stage's constant 2: the reach shortcut (RenderSettings::temporalReachShortcut).
    if (in.reachShortcut != reachShortcut_) {
        reachShortcut_ = in.reachShortcut;
        const uint32_t constants[] = {0, rows, reachShortcut_};
        ctx_.retire(std::move(temporal_));
        temporal_ = createComputePipeline(ctx_, layout_, "shadow_temporal.comp", constants);
        ctx_.retire(std::move(temporalFit_));  // remade below where the fit is on
    }
    // Only when asked for: the edge fit's shader is large (lavapipe compiles it for seconds) and
    // holds about 24 KB of shared memory per workgroup, more than the 16 KB Vulkan guarantees.
    if (in.edgeFit && !edgeFit_) {
        // By count 23,324 B (the 8-lane variant 23,516 B); NVIDIA, padding its vec3 arrays to 16
        // bytes, reports 24,896 B.
        constexpr uint32_t kEdgeFitSharedBytes = 25 * 1024;
        if (ctx_.properties().limits.maxComputeSharedMemorySize < kEdgeFitSharedBytes)
            throw UserError("--edge-fit needs " + std::to_string(kEdgeFitSharedBytes / 1024) +
                                " KiB of compute shared memory; this device has " +
                                std::to_string(ctx_.properties().limits.maxComputeSharedMemorySize / 1024) + " KiB.",
                            2);
        // The sweep runs a subgroup per pixel (shadow_edge_fit.glsl): it needs these subgroup
        // operations, and its arrays are sized for the smallest subgroup a pipeline may get.
        const VkSubgroupFeatureFlags ops = VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_VOTE_BIT |
                                           VK_SUBGROUP_FEATURE_ARITHMETIC_BIT | VK_SUBGROUP_FEATURE_SHUFFLE_BIT;
        const GpuContext::Subgroups& subgroups = ctx_.subgroups();
        // Its two variants: for subgroups of 32-128 invocations, and of 8-32.
        const bool wide = subgroups.minSize >= 32;
        if ((subgroups.computeOperations & ops) != ops || subgroups.minSize < 8 || (!wide && subgroups.maxSize > 32))
            throw UserError("--edge-fit needs subgroups of at least 8 invocations with vote, arithmetic and "
                            "shuffle operations in compute shaders; this device lacks them.",
                            2);
        // Constant 1: the list's dispatch row; the temporal stage's constant 0 (kEdgeFit): it
        // also keeps the labels and lists the fit's tiles.
        // Constant 2: whether the sweep's lists are guarded by subgroupBarrier(). Not on
        // lavapipe (Mesa 25.0), where a subgroup's barrier in a workgroup whose subgroups have
        // parted ways (each sweeps its own pixels) corrupts the lists -- the first frame's
        // penumbra error on the 0.53-degree sun at 1080p went from 0.117 to 0.203; its subgroup
        // is one thread's SIMD vector, whose writes the next instruction sees.
        const uint32_t subgroupBarrier = ctx_.driverId() != VK_DRIVER_ID_MESA_LLVMPIPE;
        const uint32_t fitConstants[] = {0, rows, subgroupBarrier};
        edgeFit_ = createComputePipeline(
            ctx_, layout_, wide ? "shadow_edge_fit.comp" : "shadow_edge_fit_lanes8.comp", fitConstants);
    }
    if (in.edgeFit && !temporalFit_) {
        const uint32_t constants[] = {1, rows, reachShortcut_};
        temporalFit_ = createComputePipeline(ctx_, layout_, "shadow_temporal.comp", constants);
    }
    const uint32_t w = in.gbuffer->width, h = in.gbuffer->height, layers = in.layers;
    for (Image* image : {&accumulation_[0], &accumulation_[1], &tileInfo_, &alongImage_, &output_, &labels_[0], &labels_[1]})
        ctx_.retire(std::move(*image));
    for (Image& a : accumulation_)
        a = Image(ctx_, {VK_FORMAT_R16G16B16A16_SFLOAT, w, h, 1, layers, false, kUsage, "shadow accumulation", true});
    tileInfo_ = Image(ctx_, {VK_FORMAT_R16G16_SFLOAT, groups(w, VOLTEX_DENOISE_TILE), groups(h, VOLTEX_DENOISE_TILE),
                             1, layers, false, kUsage, "shadow tiles", true});
    alongImage_ = Image(ctx_, {VK_FORMAT_R16G16B16A16_SFLOAT, w, h, 1, layers, false, kUsage, "shadow spatial along", true});
    output_ = Image(ctx_, {VK_FORMAT_R16G16_SFLOAT, w, h, 1, layers, false, kUsage, "denoised visibility", true});
    // The edge fit's ray labels, 2 bits per light and 16 lights to a texel (R32UI is a storage
    // format every device has; R8UI needs an extended-formats feature). record() clears them to
    // "no ray" (2) before their first use: the first frame has no last frame's.
    const uint32_t labelLayers = (layers + VOLTEX_DENOISE_LABELS_PER_TEXEL - 1) / VOLTEX_DENOISE_LABELS_PER_TEXEL;
    // Without the fit the labels are bound (one set layout) but never read or written: 1x1.
    for (Image& l : labels_)
        l = Image(ctx_, {VK_FORMAT_R32_UINT, in.edgeFit ? w : 1u, in.edgeFit ? h : 1u, 1, labelLayers, false,
                         kUsage | VK_IMAGE_USAGE_TRANSFER_DST_BIT, "shadow ray labels", true});
    labelsCleared_ = false;
    // The fit's work list: at most one item per tile and light (edge_fit.h).
    ctx_.retire(std::move(fitList_));
    const VkDeviceSize items = in.edgeFit ? VkDeviceSize(groups(w, VOLTEX_DENOISE_TILE)) * groups(h, VOLTEX_DENOISE_TILE) * layers : 1;
    fitList_ = Buffer(ctx_, sizeof(gpu::EdgeFitListHeader) + items * sizeof(uint32_t),
                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "edge fit list");
    ctx_.retire(std::move(pool_));
    pool_ = DescriptorPool(ctx_, 8);  // 4 stages x 2 parities
    for (uint32_t p = 0; p < 2; ++p) {
        const Image& current = accumulation_[p];
        const Image& previous = accumulation_[1 - p];
        for (Stage* s : {&temporalSets_, &alongSets_, &acrossSets_, &edgeFitSets_}) s->sets[p] = pool_.allocate(setLayout_);
        // Only the temporal stage writes the labels and only the edge fit reads them (binding
        // them everywhere keeps one set layout).
        const Image& labels = labels_[p];
        const Image& lastLabels = labels_[1 - p];
        writeSet(temporalSets_.sets[p], *in.raw, previous, current, tileInfo_, labels, lastLabels);
        writeSet(alongSets_.sets[p], current, tileInfo_, alongImage_, output_, labels, lastLabels);
        writeSet(acrossSets_.sets[p], alongImage_, tileInfo_, output_, output_, labels, lastLabels);  // no side output
        writeSet(edgeFitSets_.sets[p], *in.raw, current, output_, output_, labels, lastLabels);  // no side output
    }
}

void ShadowDenoisePass::bind(CommandRecorder& rec, VkPipeline pipeline, VkDescriptorSet set) const {
    const uint32_t offset = in_.lights->offset(rec.frame());
    vkCmdBindPipeline(rec, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
    vkCmdBindDescriptorSets(rec, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set, 1, &offset);
}

void ShadowDenoisePass::dispatch(CommandRecorder& rec, VkPipeline pipeline, VkDescriptorSet set) const {
    bind(rec, pipeline, set);
    // Every stage but the edge fit runs one workgroup per tile, which loops over the lights: a
    // workgroup per tile and light (until 2026-12-15 for the spatial stages) cost more to launch
    // than most of them had to do.
    vkCmdDispatch(rec, groups(in_.gbuffer->width, VOLTEX_DENOISE_TILE), groups(in_.gbuffer->height, VOLTEX_DENOISE_TILE),
                  1);
}

void ShadowDenoisePass::record(CommandRecorder& rec, const std::function<void(const char*)>& beginStage) {
    using namespace access;
    const Access sampled = sampledRead(kCompute);
    const Access store = storageWrite(kCompute);
    const GBuffer& g = *in_.gbuffer;
    const uint32_t p = parity_;
    const Image& current = accumulation_[p];
    const Image& previous = accumulation_[1 - p];
    auto stage = [&](const char* name) {
        if (beginStage) beginStage(name);
    };
    // The accumulation's own layout and last use carry over from the last frame, so the
    // history read below waits for last frame's temporal write.
    if (in_.edgeFit && !labelsCleared_) {
        const Access clear{VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL};
        rec.require({write(labels_[0], clear, true), write(labels_[1], clear, true)});
        VkClearColorValue none{};
        none.uint32[0] = VOLTEX_DENOISE_LABELS_NONE;
        for (const Image& l : labels_) {
            const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, l.layers()};
            vkCmdClearColorImage(rec, l, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &none, 1, &range);
        }
        labelsCleared_ = true;
    }
    if (in_.edgeFit) {
        // The work list starts empty: no items, a dispatch of no workgroups (edge_fit.h).
        rec.require({write(fitList_, access::kBufferUpdate)});
        const gpu::EdgeFitListHeader empty{{0u, 0u, 1u, 0u}};
        vkCmdUpdateBuffer(rec, fitList_, 0, sizeof(empty), &empty);
    }
    stage("denoise_temporal");
    rec.require({read(g.position, sampled), read(g.normal, sampled), read(g.motion, sampled),
                 read(*in_.previousSurface, sampled), read(*in_.raw, sampled),
                 read(previous, sampled), write(current, store, true), write(tileInfo_, store, true)});
    // The labels are the temporal shader's either way (its non-fit pipeline never stores them,
    // but a specialization constant does not take the binding out of its interface).
    rec.require({write(labels_[p], store, true)});
    if (in_.edgeFit) rec.require({write(fitList_, bufferReadWrite(kCompute))});
    // Every light in one invocation per pixel.
    dispatch(rec, in_.edgeFit ? temporalFit_ : temporal_, temporalSets_.sets[p]);
    stage("denoise_along");
    rec.require({read(current, sampled), read(tileInfo_, sampled), write(alongImage_, store, true),
                 write(output_, store, true)});
    dispatch(rec, along_, alongSets_.sets[p]);
    stage("denoise_across");
    // The along stage wrote the output's tiles without a penumbra near them; this one the rest.
    rec.require({read(alongImage_, sampled), write(output_, store)});
    dispatch(rec, across_, acrossSets_.sets[p]);
    parity_ = 1 - p;  // next frame writes the other accumulation; p stays this frame's below
    if (!in_.edgeFit) return;
    stage("denoise_edge_fit");
    // Rewrites the filtered output in place where an edge fits this frame's and last frame's
    // rays (the accumulation gives the history length), one workgroup per listed tile and light.
    rec.require({read(*in_.raw, sampled), read(current, sampled), write(output_, storageReadWrite(kCompute)),
                 read(labels_[1 - p], sampled), read(fitList_, indirectAndBufferRead(kCompute))});
    bind(rec, edgeFit_, edgeFitSets_.sets[p]);
    vkCmdDispatchIndirect(rec, fitList_, 0);  // the list's header (edge_fit.h)
}

}  // namespace voltex
