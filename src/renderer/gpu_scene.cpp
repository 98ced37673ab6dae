#include "renderer/gpu_scene.h"

#include <algorithm>

#include <meshoptimizer.h>

#include "gpu/pipelines.h"
#include "gpu/vk_check.h"
#include "renderer/scene_set_temp.h"

namespace voltex {

void setSceneVertexInput(GraphicsPipelineDesc& desc, bool positionOnly) {
    desc.vertexStride = sizeof(Vertex);
    desc.vertexAttributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)}};
    if (positionOnly) return;
    desc.vertexAttributes.push_back({1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)});
    desc.vertexAttributes.push_back({2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)});
}

GpuScene::GpuScene(const GpuContext& ctx, const Scene& scene) : scene_(scene) {
    // The loader caps textures at a size any desktop GPU has; this device may have less.
    const uint32_t maxDim = ctx.properties().limits.maxImageDimension2D;
    if (scene.maxTextureDimension() > maxDim)
        throw UserError(scene.name + ": a texture is " + std::to_string(scene.maxTextureDimension()) +
                        " texels wide or high, above " + ctx.deviceName() + "'s limit of " +
                        std::to_string(maxDim));
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    for (const Mesh& mesh : scene.meshes) {
        GpuMeshRange range;
        range.firstIndex = uint32_t(indices.size());
        range.indexCount = uint32_t(mesh.indices.size());
        range.vertexOffset = uint32_t(vertices.size());
        range.vertexCount = uint32_t(mesh.vertices.size());
        range.material = mesh.material < scene.materials.size() ? mesh.material : 0;
        meshes_.push_back(range);
        size_t base = indices.size();
        indices.resize(base + mesh.indices.size());
        if (!mesh.indices.empty())
            meshopt_spatialSortTriangles(indices.data() + base, mesh.indices.data(), mesh.indices.size(),
                                         &mesh.vertices[0].position.x, mesh.vertices.size(),
                                         sizeof(Vertex));
        vertices.insert(vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
    }
    if (vertices.empty()) vertices.push_back({});
    if (indices.empty()) indices = {0, 0, 0};

    // Read by the vertex stage, the G-buffer fragment shader (geometric normals) and the
    // acceleration-structure builder.
    VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                               VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
    if (ctx.features().accelerationStructure)
        usage |= VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR;
    vertices_ = createDeviceBuffer(ctx, std::span<const Vertex>(vertices),
                                   usage | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, "scene vertices");
    indices_ = createDeviceBuffer(ctx, std::span<const uint32_t>(indices),
                                  usage | VK_BUFFER_USAGE_INDEX_BUFFER_BIT, "scene indices");
    deforms_ = std::any_of(scene.meshes.begin(), scene.meshes.end(),
                           [](const Mesh& m) { return m.deformation.deforms(); });
    if (deforms_) {
        deformed_ = createDeviceBuffer(ctx, std::span<const Vertex>(vertices),
                                       usage | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                       "scene deformed vertices");
        previousDeformed_ = createDeviceBuffer(ctx, std::span<const Vertex>(vertices), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                               "scene previous vertices");
    }
    for (const Instance& inst : scene.instances) lastTransforms_.push_back(inst.transform);
    previousTransforms_ = Buffer(ctx, std::max<size_t>(lastTransforms_.size(), 1) * kFramesInFlight * sizeof(glm::mat4),
                                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                 VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                                 "previous instance transforms");

    for (const Texture& t : scene.textures) {
        Image image(ctx, {VK_FORMAT_R8G8B8A8_SRGB, t.width, t.height, 1, 1, false,
                          VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                          "base colour texture"});
        uploadImage(ctx, image, t.rgba.data(), t.rgba.size());
        textures_.push_back(std::move(image));
    }
    white_ = Image(ctx, {VK_FORMAT_R8G8B8A8_SRGB, 1, 1, 1, 1, false,
                         VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, "white"});
    const uint8_t white[4] = {255, 255, 255, 255};
    uploadImage(ctx, white_, white, 4);
    sampler_ = createSampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_REPEAT);

    bounds_ = scene.bounds();
    if (bounds_.empty()) bounds_.grow(glm::vec3(0.0f));
    triangles_ = scene.triangleCount();
    tempSceneSet_ = std::make_unique<TempSceneSet>(ctx, *this);
}

GpuScene::~GpuScene() = default;
VkDescriptorSetLayout GpuScene::sceneSetLayout() const { return tempSceneSet_->layout(); }
VkDescriptorSet GpuScene::sceneSet() const { return tempSceneSet_->set(); }
std::vector<const Buffer*> GpuScene::sceneSetBuffers() const { return tempSceneSet_->buffers(); }
std::vector<const Image*> GpuScene::sceneSetTextures() const { return tempSceneSet_->textures(); }

std::vector<const Image*> GpuScene::textures() const {
    std::vector<const Image*> out{&white_};
    for (const Image& t : textures_) out.push_back(&t);
    return out;
}

void GpuScene::setInstanceTransform(uint32_t instance, const glm::mat4& transform) {
    if (instance >= scene_.instances.size())
        throw std::out_of_range("GpuScene::setInstanceTransform: no instance " + std::to_string(instance));
    scene_.instances[instance].transform = transform;
    boundsDirty_ = !fixedBounds_;
}

Bounds GpuScene::bounds() const {
    if (boundsDirty_) {
        bounds_ = scene_.bounds();
        if (bounds_.empty()) bounds_.grow(glm::vec3(0.0f));
        boundsDirty_ = false;
    }
    return bounds_;
}

void GpuScene::latchPreviousTransforms(uint32_t frame) {
    auto* slice = static_cast<glm::mat4*>(previousTransforms_.data()) + size_t(frame) * lastTransforms_.size();
    std::copy(lastTransforms_.begin(), lastTransforms_.end(), slice);
    for (size_t i = 0; i < lastTransforms_.size(); ++i) lastTransforms_[i] = scene_.instances[i].transform;
}

void GpuScene::recordPreviousVertices(CommandRecorder& rec) const {
    if (!deforms_) return;
    rec.require({read(deformed_, {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT}),
                 write(previousDeformed_, {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT})});
    const VkBufferCopy region{0, 0, deformed_.size()};
    vkCmdCopyBuffer(rec, deformed_, previousDeformed_, 1, &region);
}

void GpuScene::setFixedBounds(const Bounds& bounds) {
    fixedBounds_ = !bounds.empty();
    if (fixedBounds_) {
        bounds_ = bounds;
        boundsDirty_ = false;
    }
}

VkImageView GpuScene::baseColorView(uint32_t material) const {
    if (material < scene_.materials.size()) {
        int32_t t = scene_.materials[material].baseColorTexture.texture;
        if (t >= 0 && size_t(t) < textures_.size()) return textures_[t].view();
    }
    return white_.view();
}

}  // namespace voltex
