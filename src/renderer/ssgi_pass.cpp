#include "renderer/ssgi_pass.h"

#include "gpu/vk_check.h"

namespace voltex {

SsgiPass::SsgiPass(const GpuContext& ctx, uint32_t, uint32_t) : ctx_(ctx) {
    throw UserError("SSGI is not implemented yet (use --ssgi off)", 2);
}
SsgiPass::~SsgiPass() = default;
void SsgiPass::setInputs(const GBuffer&, const Buffer&) {}
void SsgiPass::record(VkCommandBuffer) const {}
VkImageView SsgiPass::output() const { return VK_NULL_HANDLE; }
VkSampler SsgiPass::sampler() const { return VK_NULL_HANDLE; }

}  // namespace voltex
