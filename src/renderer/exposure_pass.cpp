#include "renderer/exposure_pass.h"

#include <cmath>
#include <cstring>

namespace voltex {

ExposurePass::ExposurePass(const GpuContext& ctx) : ctx_(ctx) {
    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    // The result, then one partial sum per 16x16 block of grid points: cols * rows <=
    // MAX_SAMPLES with cols, rows <= 16384 (the largest image), so at most MAX_SAMPLES / 256
    // whole blocks plus a row and a column of partial ones, 1024 + 1024 + 1.
    const VkDeviceSize blocks = VOLTEX_EXPOSURE_MAX_SAMPLES / 256 + 2 * 1024 + 1;
    result_ = Buffer(ctx, sizeof(gpu::ExposureResult) + blocks * sizeof(float),
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                     VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "exposure result");
    setLayout_ = createSetLayout(ctx,
                                 {{VOLTEX_BINDING_EXPOSURE_HDR, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                                  {VOLTEX_BINDING_EXPOSURE_RESULT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs}},
                                 "exposure");
    layout_ = createPipelineLayout(ctx, {setLayout_}, sizeof(gpu::ExposurePush), cs);
    pipeline_ = createComputePipeline(ctx, layout_, "exposure.comp");
}

void ExposurePass::setInputs(const Image& hdr) {
    hdr_ = &hdr;
    ctx_.retire(std::move(pool_));
    pool_ = DescriptorPool(ctx_, 1);
    set_ = pool_.allocate(setLayout_);
    DescriptorWriter()
        .image(VOLTEX_BINDING_EXPOSURE_HDR, hdr.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL)
        .buffer(VOLTEX_BINDING_EXPOSURE_RESULT, result_, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)
        .update(ctx_.device(), set_);
}

uint32_t ExposurePass::gridStep(uint32_t width, uint32_t height) {
    uint32_t step = 1;
    while (uint64_t((width + step - 1) / step) * ((height + step - 1) / step) > VOLTEX_EXPOSURE_MAX_SAMPLES) ++step;
    return step;
}

float ExposurePass::scaleForEv100(float ev100) {
    return float(VOLTEX_NITS_PER_UNIT / (1.2 * std::exp2(double(ev100))));
}

void ExposurePass::record(CommandRecorder& rec) const {
    using namespace access;
    rec.require({read(*hdr_, sampledRead(kCompute)), write(result_, bufferWrite(kCompute))});
    const uint32_t step = gridStep(hdr_->width(), hdr_->height());
    const uint32_t cols = (hdr_->width() + step - 1) / step, rows = (hdr_->height() + step - 1) / step;
    const uint32_t blocks = ((cols + 15) / 16) * ((rows + 15) / 16);
    gpu::ExposurePush pc{};
    pc.size = {hdr_->width(), hdr_->height(), step, 0u};
    vkCmdBindPipeline(rec, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(rec, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
    vkCmdPushConstants(rec, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof pc, &pc);
    vkCmdDispatch(rec, blocks, 1, 1);
    // The resolve reads the blocks' partial sums (the same buffer: read-after-write).
    rec.require({write(result_, {kCompute, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT})});
    pc.size.w = 1u;
    vkCmdPushConstants(rec, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof pc, &pc);
    vkCmdDispatch(rec, 1, 1, 1);
}

gpu::ExposureResult ExposurePass::readResult() const {
    Buffer staging(ctx_, sizeof(gpu::ExposureResult), VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                   VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, "exposure readback");
    ctx_.submitAndWait([&](CommandRecorder& rec) {
        rec.require({read(result_, access::kTransferRead), write(staging, access::kTransferWrite)});
        VkBufferCopy region{0, 0, sizeof(gpu::ExposureResult)};
        vkCmdCopyBuffer(rec, result_, staging, 1, &region);
        rec.require({read(staging, access::kHostRead)});
    });
    gpu::ExposureResult r{};
    std::memcpy(&r, staging.data(), sizeof r);
    return r;
}

}  // namespace voltex
