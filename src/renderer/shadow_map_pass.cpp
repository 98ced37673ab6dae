#include "renderer/shadow_map_pass.h"

#include <glm/gtc/matrix_transform.hpp>

#include "shaders/shared/shadow_map.h"

namespace voltex {

ShadowMapPass::ShadowMapPass(const GpuContext& ctx, const GpuScene& scene, uint32_t resolution)
    : ctx_(ctx), scene_(scene), resolution_(resolution) {
    map_ = Image(ctx, {VK_FORMAT_D32_SFLOAT, resolution, resolution, 1, 1, false,
                       VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                       "shadow map"});
    uniform_ = PerFrameUniform(ctx, sizeof(gpu::ShadowUniform), kFramesInFlight, "shadow uniform");
    // Outside the map counts as lit (border white + compare LESS_OR_EQUAL -> 1).
    sampler_ = createSampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER, true);

    setLayout_ = createSetLayout(
        ctx, {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, VK_SHADER_STAGE_VERTEX_BIT}}, "shadow map");
    layout_ = createPipelineLayout(ctx, {setLayout_, scene.sceneSetLayout()}, sizeof(gpu::ShadowDrawPushConstants),
                                   VK_SHADER_STAGE_VERTEX_BIT);
    GraphicsPipelineDesc desc;
    desc.vertexShader = "shadow_map.vert";
    desc.depthFormat = VK_FORMAT_D32_SFLOAT;
    setSceneVertexInput(desc, true);
    desc.depthTest = true;
    desc.depthWrite = true;
    desc.depthBias = true;
    pipeline_ = createGraphicsPipeline(ctx, layout_, desc);
    if (scene.anyAlphaTested()) {
        desc.vertexShader = "shadow_map_alpha.vert";
        desc.fragmentShader = "shadow_map_alpha.frag";
        desc.vertexStrides = {sizeof(Vertex), sizeof(VertexAttributes)};
        desc.vertexAttributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
                                 {2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)},
                                 {4, 1, VK_FORMAT_R32G32_SFLOAT, offsetof(VertexAttributes, uv1)},
                                 {5, 1, VK_FORMAT_R16G16B16A16_UNORM, offsetof(VertexAttributes, color)}};
        alphaPipeline_ = createGraphicsPipeline(ctx, layout_, desc);
    }
    pool_ = DescriptorPool(ctx, 1);
    set_ = pool_.allocate(setLayout_);
    DescriptorWriter().perFrame(0, uniform_).update(ctx.device(), set_);
}

void ShadowMapPass::setLight(uint32_t frame, const glm::vec3& lightDirection) {
    Bounds b = scene_.bounds();
    glm::vec3 c = b.center();
    float r = std::max(b.radius(), 1e-4f);
    glm::vec3 d = glm::normalize(lightDirection);
    glm::vec3 up = std::abs(d.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    glm::mat4 view = glm::lookAt(c - d * (2.0f * r), c, up);
    glm::mat4 proj = glm::orthoRH_ZO(-r, r, -r, r, r * 0.5f, r * 3.5f);
    float texelWorld = 2.0f * r / float(resolution_);

    gpu::ShadowUniform u;
    u.lightViewProj = proj * view;
    u.params = {1.0f / float(resolution_), 2.0f,  // 5x5 PCF
                1.5f * texelWorld,                // normal offset: 1.5 texels in world units
                texelWorld / (3.0f * r)};         // constant bias: one texel of depth
    uniform_.write(frame, u);
}

void ShadowMapPass::record(CommandRecorder& rec) const {
    std::vector<ResourceUse> uses{write(map_, access::kDepthAttachmentWrite, true),
                                  read(scene_.vertexBuffer(), {VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT,
                                                               VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT}),
                                  read(scene_.indexBuffer(), {VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT, VK_ACCESS_2_INDEX_READ_BIT})};
    if (alphaPipeline_) {
        uses.push_back(read(scene_.attributeBuffer(), {VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT,
                                                       VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT}));
        scene_.declareSceneSetReads(uses, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
    }
    rec.require(uses);
    VkCommandBuffer cmd = rec.cmd();
    VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = map_.view();
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    depth.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {resolution_, resolution_}};
    ri.layerCount = 1;
    ri.pDepthAttachment = &depth;
    vkCmdBeginRendering(cmd, &ri);
    setViewportAndScissor(cmd, resolution_, resolution_);
    // Slope-scaled bias: grows with the depth slope of each triangle, so grazing faces get
    // the larger bias they need and faces toward the sun keep contact shadows.
    vkCmdSetDepthBias(cmd, 0.0f, 0.0f, 1.5f);
    const uint32_t uniformOffset = uniform_.offset(rec.frame());
    const VkDescriptorSet sets[2] = {set_, scene_.sceneSet()};
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, alphaPipeline_ ? 2 : 1, sets, 1,
                            &uniformOffset);
    const VkDeviceSize offsets[2] = {0, 0};
    const VkBuffer vbs[2] = {scene_.vertexBuffer(), scene_.attributeBuffer()};
    vkCmdBindVertexBuffers(cmd, 0, alphaPipeline_ ? 2 : 1, vbs, offsets);
    vkCmdBindIndexBuffer(cmd, scene_.indexBuffer(), 0, VK_INDEX_TYPE_UINT32);
    // Opaque instances first (depth only), then the alpha-tested ones (discard in the holes).
    const Scene& sc = scene_.scene();
    for (int alphaPass = 0; alphaPass < (alphaPipeline_ ? 2 : 1); ++alphaPass) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, alphaPass ? alphaPipeline_.get() : pipeline_.get());
        for (uint32_t i = 0; i < sc.instances.size(); ++i) {
            const Instance& inst = sc.instances[i];
            const GpuMeshRange& r = scene_.meshes()[inst.mesh];
            const bool alpha = scene_.meshAlphaTested(inst.mesh);
            if (alpha != bool(alphaPass) || r.indexCount == 0) continue;
            gpu::ShadowDrawPushConstants pc{inst.transform,
                                            glm::uvec4(i, r.material, sc.meshes[inst.mesh].hasColors ? 1u : 0u, 0u)};
            vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof pc, &pc);
            vkCmdDrawIndexed(cmd, r.indexCount, 1, r.firstIndex, int32_t(r.vertexOffset), 0);
        }
    }
    vkCmdEndRendering(cmd);
}

}  // namespace voltex
