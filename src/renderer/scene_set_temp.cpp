#include "renderer/scene_set_temp.h"

#include "gpu/vk_check.h"
#include "shaders/shared/material.h"

namespace voltex {

namespace {
VkSamplerAddressMode addressMode(TextureWrap w) {
    switch (w) {
    case TextureWrap::Repeat: return VK_SAMPLER_ADDRESS_MODE_REPEAT;
    case TextureWrap::ClampToEdge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    case TextureWrap::MirroredRepeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
    }
    return VK_SAMPLER_ADDRESS_MODE_REPEAT;
}
VkFilter filter(TextureFilter f) { return f == TextureFilter::Nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR; }
}  // namespace

TempSceneSet::TempSceneSet(const GpuContext& ctx, const GpuScene& gs) : scene_(gs) {
    const Scene& scene = gs.scene();
    const VkShaderStageFlags stages = VK_SHADER_STAGE_ALL;
    std::vector<gpu::MaterialGpu> mats;
    std::vector<SamplerDesc> samplerOf(scene.textures.size());
    for (const Material& m : scene.materials) {
        gpu::MaterialGpu g{};
        g.baseColorFactor = m.baseColorFactor;
        g.params = {m.metallic, m.roughness, m.occlusionStrength, m.shadowAlphaCutoff()};
        uint32_t flags = 0;
        if (m.baseColorTexture.valid() && size_t(m.baseColorTexture.texture) < scene.textures.size()) {
            g.textures.x = uint32_t(m.baseColorTexture.texture) + 1;
            flags |= VOLTEX_MATERIAL_HAS_TEXTURE(VOLTEX_SLOT_BASE_COLOR);
            if (m.baseColorTexture.texCoord == 1) flags |= VOLTEX_MATERIAL_TEXCOORD1(VOLTEX_SLOT_BASE_COLOR);
            samplerOf[size_t(m.baseColorTexture.texture)] = m.baseColorTexture.sampler;
        }
        if (m.alphaMode == AlphaMode::Mask) flags |= VOLTEX_MATERIAL_ALPHA_MASK;
        if (m.alphaMode == AlphaMode::Blend) flags |= VOLTEX_MATERIAL_ALPHA_BLEND;
        g.textures2.y = flags;
        for (int s = 0; s < VOLTEX_TEXTURE_SLOTS; ++s) {
            glm::mat3 t = s == 0 ? m.baseColorTexture.transform.matrix() : glm::mat3(1.0f);
            g.uvTransform[2 * s] = {t[0][0], t[1][0], t[2][0], 0.0f};
            g.uvTransform[2 * s + 1] = {t[0][1], t[1][1], t[2][1], 0.0f};
        }
        mats.push_back(g);
    }
    if (mats.empty()) mats.push_back({});
    std::vector<gpu::InstanceGpu> insts;
    for (const Instance& inst : scene.instances) {
        const GpuMeshRange& r = gs.meshes()[inst.mesh];
        uint32_t flags = 0;
        if (scene.materials.size() > r.material && scene.materials[r.material].alphaTested())
            flags |= VOLTEX_INSTANCE_ALPHA_TESTED;
        if (scene.meshes[inst.mesh].hasColors) flags |= VOLTEX_INSTANCE_HAS_COLORS;
        insts.push_back({r.firstIndex, r.vertexOffset, r.material, flags});
    }
    if (insts.empty()) insts.push_back({});
    std::vector<VertexAttributes> attrs;
    for (const Mesh& m : scene.meshes)
        for (size_t v = 0; v < m.vertices.size(); ++v)
            attrs.push_back(v < m.attributes.size() ? m.attributes[v] : VertexAttributes{});
    if (attrs.empty()) attrs.push_back({});
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    materials_ = createDeviceBuffer(ctx, std::span<const gpu::MaterialGpu>(mats), usage, "temp scene materials");
    instances_ = createDeviceBuffer(ctx, std::span<const gpu::InstanceGpu>(insts), usage, "temp scene instances");
    attributes_ = createDeviceBuffer(ctx, std::span<const VertexAttributes>(attrs), usage, "temp scene attributes");

    const std::vector<const Image*> textures = gs.textures();  // white first
    for (size_t i = 0; i < textures.size(); ++i) {
        SamplerDesc d = i == 0 ? SamplerDesc{} : samplerOf[i - 1];
        VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
        si.magFilter = filter(d.magFilter);
        si.minFilter = filter(d.minFilter);
        si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
        si.addressModeU = addressMode(d.wrapS);
        si.addressModeV = addressMode(d.wrapT);
        si.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
        si.maxLod = 0.0f;
        VkSampler raw;
        VK_CHECK(vkCreateSampler(ctx.device(), &si, nullptr, &raw));
        samplers_.emplace_back(ctx.device(), raw);
    }

    const uint32_t textureCount = uint32_t(textures.size());
    VkDescriptorSetLayoutBinding b[6] = {
        {VOLTEX_BINDING_SCENE_MATERIALS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr},
        {VOLTEX_BINDING_SCENE_INSTANCES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr},
        {VOLTEX_BINDING_SCENE_GEOMETRY, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr},
        {VOLTEX_BINDING_SCENE_TRIANGLES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr},
        {VOLTEX_BINDING_SCENE_ATTRIBUTES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr},
        {VOLTEX_BINDING_SCENE_TEXTURES, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4096, stages, nullptr}};
    VkDescriptorBindingFlags flags[6] = {0, 0, 0, 0, 0,
                                         VK_DESCRIPTOR_BINDING_PARTIALLY_BOUND_BIT |
                                             VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT};
    VkDescriptorSetLayoutBindingFlagsCreateInfo fi{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_BINDING_FLAGS_CREATE_INFO};
    fi.bindingCount = 6;
    fi.pBindingFlags = flags;
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.pNext = &fi;
    li.bindingCount = 6;
    li.pBindings = b;
    VkDescriptorSetLayout rawLayout;
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &li, nullptr, &rawLayout));
    layout_ = UniqueDescriptorSetLayout(ctx.device(), rawLayout);

    VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 5},
                                     {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, textureCount}};
    VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pi.maxSets = 1;
    pi.poolSizeCount = 2;
    pi.pPoolSizes = sizes;
    VkDescriptorPool rawPool;
    VK_CHECK(vkCreateDescriptorPool(ctx.device(), &pi, nullptr, &rawPool));
    pool_ = UniqueDescriptorPool(ctx.device(), rawPool);
    VkDescriptorSetVariableDescriptorCountAllocateInfo vi{
        VK_STRUCTURE_TYPE_DESCRIPTOR_SET_VARIABLE_DESCRIPTOR_COUNT_ALLOCATE_INFO};
    vi.descriptorSetCount = 1;
    vi.pDescriptorCounts = &textureCount;
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.pNext = &vi;
    ai.descriptorPool = pool_;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &rawLayout;
    VK_CHECK(vkAllocateDescriptorSets(ctx.device(), &ai, &set_));

    VkDescriptorBufferInfo bi[5] = {{materials_, 0, VK_WHOLE_SIZE}, {instances_, 0, VK_WHOLE_SIZE},
                                    {gs.vertexBuffer(), 0, VK_WHOLE_SIZE}, {gs.indexBuffer(), 0, VK_WHOLE_SIZE},
                                    {attributes_, 0, VK_WHOLE_SIZE}};
    std::vector<VkDescriptorImageInfo> ii;
    for (size_t i = 0; i < textures.size(); ++i)
        ii.push_back({samplers_[i], textures[i]->view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
    std::vector<VkWriteDescriptorSet> w;
    for (uint32_t i = 0; i < 5; ++i) {
        VkWriteDescriptorSet x{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        x.dstSet = set_;
        x.dstBinding = i;
        x.descriptorCount = 1;
        x.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        x.pBufferInfo = &bi[i];
        w.push_back(x);
    }
    VkWriteDescriptorSet x{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    x.dstSet = set_;
    x.dstBinding = VOLTEX_BINDING_SCENE_TEXTURES;
    x.descriptorCount = textureCount;
    x.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    x.pImageInfo = ii.data();
    w.push_back(x);
    vkUpdateDescriptorSets(ctx.device(), uint32_t(w.size()), w.data(), 0, nullptr);
}

std::vector<const Buffer*> TempSceneSet::buffers() const {
    return {&materials_, &instances_, &scene_.vertexBuffer(), &scene_.indexBuffer(), &attributes_};
}

}  // namespace voltex
