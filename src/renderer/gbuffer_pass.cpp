#include "renderer/gbuffer_pass.h"

#include "shaders/shared/bindings.h"
#include "shaders/shared/frame.h"
#include "shaders/shared/material.h"

namespace voltex {

namespace {
constexpr VkImageUsageFlags kTargetUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                                           VK_IMAGE_USAGE_SAMPLED_BIT |
                                           VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
constexpr VkFormat kFormats[VOLTEX_GBUFFER_COUNT] = {
    VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT,
    VK_FORMAT_R8G8B8A8_SRGB, VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R16G16_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT};
}  // namespace

GBuffer::GBuffer(const GpuContext& ctx, uint32_t w, uint32_t h)
    : width(w),
      height(h),
      position(ctx, {kFormats[VOLTEX_GBUFFER_POSITION], w, h, 1, 1, false, kTargetUsage, "gbuffer position"}),
      normal(ctx, {kFormats[VOLTEX_GBUFFER_NORMAL], w, h, 1, 1, false, kTargetUsage, "gbuffer normal"}),
      shadingNormal(ctx, {kFormats[VOLTEX_GBUFFER_SHADING_NORMAL], w, h, 1, 1, false, kTargetUsage,
                          "gbuffer shading normal"}),
      albedo(ctx, {kFormats[VOLTEX_GBUFFER_ALBEDO], w, h, 1, 1, false, kTargetUsage, "gbuffer albedo"}),
      material(ctx, {kFormats[VOLTEX_GBUFFER_MATERIAL], w, h, 1, 1, false, kTargetUsage, "gbuffer material"}),
      motion(ctx, {kFormats[VOLTEX_GBUFFER_MOTION], w, h, 1, 1, false, kTargetUsage, "gbuffer motion"}),
      emissive(ctx, {kFormats[VOLTEX_GBUFFER_EMISSIVE], w, h, 1, 1, false, kTargetUsage, "gbuffer emissive"}),
      depth(ctx, {VK_FORMAT_D32_SFLOAT, w, h, 1, 1, false,
                  VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                      VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                  "gbuffer depth"}) {}

GBufferPass::GBufferPass(const GpuContext& ctx, const GpuScene& scene, const PerFrameUniform& frameUniform,
                         bool drawBlended)
    : ctx_(ctx), scene_(scene), frameUniform_(frameUniform), drawBlended_(drawBlended) {
    const VkShaderStageFlags vf = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    frameLayout_ = createSetLayout(
        ctx,
        {{VOLTEX_BINDING_FRAME_UNIFORM, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, vf},
         {VOLTEX_BINDING_SCENE_VERTICES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT},
         {VOLTEX_BINDING_SCENE_INDICES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT},
         {VOLTEX_BINDING_SCENE_PREV_VERTICES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT},
         {VOLTEX_BINDING_SCENE_PREV_MODELS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT}},
        "gbuffer frame");
    layout_ = createPipelineLayout(ctx, {frameLayout_, scene.sceneSetLayout()}, sizeof(gpu::DrawPushConstants), vf);

    GraphicsPipelineDesc desc;
    desc.vertexShader = "gbuffer.vert";
    desc.fragmentShader = "gbuffer.frag";
    desc.colorFormats.assign(std::begin(kFormats), std::end(kFormats));
    desc.depthFormat = VK_FORMAT_D32_SFLOAT;
    setSceneVertexInput(desc, false, true);
    desc.dynamicCulling = true;  // per material: double-sided or not; per instance: mirrored or not
    desc.depthTest = true;
    desc.depthWrite = true;
    for (uint32_t mode = 0; mode < 3; ++mode) {
        desc.fragmentConstants = {mode};
        pipelines_[mode] = createGraphicsPipeline(ctx, layout_, desc);
    }

    pool_ = DescriptorPool(ctx, 1);
    frameSet_ = pool_.allocate(frameLayout_);
    DescriptorWriter()
        .perFrame(VOLTEX_BINDING_FRAME_UNIFORM, frameUniform)
        .buffer(VOLTEX_BINDING_SCENE_VERTICES, scene.vertexBuffer(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)
        .buffer(VOLTEX_BINDING_SCENE_INDICES, scene.indexBuffer(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)
        .buffer(VOLTEX_BINDING_SCENE_PREV_VERTICES, scene.previousVertexBuffer(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)
        .buffer(VOLTEX_BINDING_SCENE_PREV_MODELS, scene.previousTransformBuffer(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)
        .update(ctx.device(), frameSet_);
}

void GBufferPass::record(CommandRecorder& rec, const GBuffer& g) const {
    const Image* targets[VOLTEX_GBUFFER_COUNT] = {&g.position, &g.normal, &g.shadingNormal, &g.albedo,
                                                  &g.material, &g.motion, &g.emissive};
    // Every target is cleared and redrawn: last frame's contents are not needed.
    std::vector<ResourceUse> uses;
    for (const Image* t : targets) uses.push_back(write(*t, access::kColorAttachmentWrite, true));
    uses.push_back(write(g.depth, access::kDepthAttachmentWrite, true));
    uses.push_back(read(scene_.vertexBuffer(), {VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT | access::kFragment,
                                               VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT}));
    uses.push_back(read(scene_.indexBuffer(), {VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT | access::kFragment,
                                              VK_ACCESS_2_INDEX_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT}));
    uses.push_back(read(scene_.attributeBuffer(), {VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT,
                                                  VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT}));
    scene_.declareSceneSetReads(uses, access::kFragment);
    uses.push_back(read(scene_.previousVertexBuffer(), access::bufferRead(access::kVertex)));
    uses.push_back(read(scene_.previousTransformBuffer(), access::bufferRead(access::kVertex)));
    rec.require(uses);
    VkCommandBuffer cmd = rec.cmd();

    VkRenderingAttachmentInfo colors[VOLTEX_GBUFFER_COUNT];
    for (int i = 0; i < VOLTEX_GBUFFER_COUNT; ++i) {
        colors[i] = {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        colors[i].imageView = targets[i]->view();
        colors[i].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        colors[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;  // zero: position.w = 0 is background
        colors[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    }
    VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = g.depth.view();
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    depth.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {g.width, g.height}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = VOLTEX_GBUFFER_COUNT;
    ri.pColorAttachments = colors;
    ri.pDepthAttachment = &depth;
    vkCmdBeginRendering(cmd, &ri);

    setViewportAndScissor(cmd, g.width, g.height);
    const uint32_t frameOffset = frameUniform_.offset(rec.frame());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, VOLTEX_SET_FRAME, 1,
                            &frameSet_, 1, &frameOffset);
    const VkDescriptorSet sceneSet = scene_.sceneSet();
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, VOLTEX_SET_SCENE, 1, &sceneSet, 0, nullptr);
    const VkDeviceSize offsets[2] = {0, 0};
    const VkBuffer vbs[2] = {scene_.vertexBuffer(), scene_.attributeBuffer()};
    vkCmdBindVertexBuffers(cmd, 0, 2, vbs, offsets);
    vkCmdBindIndexBuffer(cmd, scene_.indexBuffer(), 0, VK_INDEX_TYPE_UINT32);

    const Scene& s = scene_.scene();
    static const Material kDefault{};  // a scene without materials (GpuMeshRange clamps to 0)
    int bound = -1;
    for (const Instance& inst : s.instances) {
        const GpuMeshRange& r = scene_.meshes()[inst.mesh];
        // By reference: a per-draw copy would allocate (Material::name) every draw of every frame.
        const Material& mat = r.material < s.materials.size() ? s.materials[r.material] : kDefault;
        if (mat.alphaMode == AlphaMode::Blend && !drawBlended_) continue;
        const int mode = int(mat.alphaMode);
        if (mode != bound) {
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_[mode]);
            bound = mode;
        }
        // glTF's front faces wind counter-clockwise; a mirroring transform reverses that.
        vkCmdSetCullMode(cmd, mat.doubleSided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT);
        vkCmdSetFrontFace(cmd, glm::determinant(glm::mat3(inst.transform)) < 0.0f ? VK_FRONT_FACE_CLOCKWISE
                                                                                  : VK_FRONT_FACE_COUNTER_CLOCKWISE);
        gpu::DrawPushConstants pc;
        pc.model = inst.transform;
        pc.geometry = {r.firstIndex, r.vertexOffset,
                       rec.frame() * uint32_t(s.instances.size()) + uint32_t(&inst - s.instances.data()), r.material};
        vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof pc, &pc);
        vkCmdDrawIndexed(cmd, r.indexCount, 1, r.firstIndex, int32_t(r.vertexOffset), 0);
    }
    vkCmdEndRendering(cmd);
}

}  // namespace voltex
