#include "renderer/history_pass.h"

#include "shaders/shared/bindings.h"

namespace voltex {

History::History(const GpuContext& ctx, uint32_t w, uint32_t h) {
    // TRANSFER_SRC: readbacks (readPreviousShadowFactor, tests).
    const VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    shadowFactor = Image(ctx, {VK_FORMAT_R8_UNORM, w, h, 1, 1, false, usage, "history shadow factor"});
    surface = Image(ctx, {VK_FORMAT_R32G32B32A32_SFLOAT, w, h, 1, 1, false, usage, "history surface"});
}

HistoryPass::HistoryPass(const GpuContext& ctx) : ctx_(ctx) {
    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    const VkDescriptorType img = VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, storage = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    setLayout_ = createSetLayout(ctx,
                                 {{VOLTEX_BINDING_HISTORY_SHADOW_IN, img, cs},
                                  {VOLTEX_BINDING_HISTORY_POSITION_IN, img, cs},
                                  {VOLTEX_BINDING_HISTORY_NORMAL_IN, img, cs},
                                  {VOLTEX_BINDING_HISTORY_SHADOW_OUT, storage, cs},
                                  {VOLTEX_BINDING_HISTORY_SURFACE_OUT, storage, cs}},
                                 "history");
    layout_ = createPipelineLayout(ctx, {setLayout_});
    pipeline_ = createComputePipeline(ctx, layout_, "history_copy.comp");
}

void HistoryPass::setInputs(const Inputs& in, const History& out) {
    in_ = in;
    out_ = &out;
    ctx_.retire(std::move(pool_));
    pool_ = DescriptorPool(ctx_, 1);
    set_ = pool_.allocate(setLayout_);
    const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, general = VK_IMAGE_LAYOUT_GENERAL;
    DescriptorWriter()
        .image(VOLTEX_BINDING_HISTORY_SHADOW_IN, in.shadowFactor->view(), ro)
        .image(VOLTEX_BINDING_HISTORY_POSITION_IN, in.position->view(), ro)
        .image(VOLTEX_BINDING_HISTORY_NORMAL_IN, in.normal->view(), ro)
        .image(VOLTEX_BINDING_HISTORY_SHADOW_OUT, out.shadowFactor.view(), general, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .image(VOLTEX_BINDING_HISTORY_SURFACE_OUT, out.surface.view(), general, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .update(ctx_.device(), set_);
}

void HistoryPass::record(CommandRecorder& rec) const {
    using namespace access;
    rec.require({read(*in_.shadowFactor, sampledRead(kCompute)), read(*in_.position, sampledRead(kCompute)),
                 read(*in_.normal, sampledRead(kCompute)), write(out_->shadowFactor, storageWrite(kCompute), true),
                 write(out_->surface, storageWrite(kCompute), true)});
    vkCmdBindPipeline(rec, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(rec, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
    const uint32_t wg = VOLTEX_SCREEN_WORKGROUP;
    vkCmdDispatch(rec, (out_->surface.width() + wg - 1) / wg, (out_->surface.height() + wg - 1) / wg, 1);
}

}  // namespace voltex
