// GpuScene: the scene's geometry and textures on the GPU, uploaded once at load.
//
// All meshes share one vertex and one index buffer (ranges per mesh), which keeps the
// allocation count tiny and lets the G-buffer fetch triangles by index for geometric
// normals. Triangles are spatially sorted (meshoptimizer) before upload: lavapipe's BVH
// builder is ~100x slower to trace on file-order triangles, and locality helps rasterisers.
#pragma once

#include <vector>

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "scene/scene.h"

namespace voltex {

struct GpuMeshRange {
    uint32_t firstIndex = 0;
    uint32_t indexCount = 0;
    uint32_t vertexOffset = 0;
    uint32_t vertexCount = 0;
    uint32_t material = 0;
};

// The scene's Vertex as vertex input binding 0: position (location 0), then normal and uv
// (1, 2) unless `positionOnly` (depth-only passes). `withAttributes`: binding 1 too, the
// VertexAttributes stream (GpuScene::attributeBuffer): tangent (3), uv1 (4), colour (5).
void setSceneVertexInput(GraphicsPipelineDesc& desc, bool positionOnly = false, bool withAttributes = false);

class GpuScene {
public:
    GpuScene(const GpuContext& ctx, const Scene& scene);

    const Scene& scene() const { return scene_; }
    // The vertices every pass draws and every BLAS is built from: the deformed copy when the
    // scene has skinned or morphed meshes (SkinningPass rewrites their ranges), else the base.
    const Buffer& vertexBuffer() const { return deforms_ ? deformed_ : vertices_; }
    const Buffer& baseVertexBuffer() const { return vertices_; }
    bool deforms() const { return deforms_; }

    // Last frame's state, for motion vectors: its vertices (a copy of the deformed buffer made
    // before this frame deforms it; the base vertices when nothing deforms) and its instance
    // transforms (one host-written slice per frame in flight).
    const Buffer& previousVertexBuffer() const { return deforms_ ? previousDeformed_ : vertices_; }
    const Buffer& previousTransformBuffer() const { return previousTransforms_; }
    // Writes frame `frame`'s slice with the transforms the instances had at the last call,
    // then remembers the current ones. Once per frame, before recording.
    void latchPreviousTransforms(uint32_t frame);
    // Copies the deformed vertices (still last frame's) into the previous-vertex buffer.
    void recordPreviousVertices(CommandRecorder& rec) const;
    const Buffer& indexBuffer() const { return indices_; }
    const std::vector<GpuMeshRange>& meshes() const { return meshes_; }
    // Per vertex, parallel to vertexBuffer(): VertexAttributes (defaults where a mesh has none).
    // The deformed copy when a deforming mesh has tangents (SkinningPass rewrites their
    // tangents, the rest of each attribute keeps its load-time value), else the base.
    const Buffer& attributeBuffer() const { return deformsTangents_ ? deformedAttributes_ : attributes_; }
    const Buffer& baseAttributeBuffer() const { return attributes_; }
    bool deformsTangents() const { return deformsTangents_; }

    // The scene set (shaders/shared/material.h): materials, per-instance geometry, vertices,
    // indices, attributes and the bindless textures (mipmapped, each with its own sampler).
    // Written once at load; bound by the G-buffer and by the RT passes that test alpha.
    VkDescriptorSetLayout sceneSetLayout() const { return sceneSetLayout_; }
    VkDescriptorSet sceneSet() const { return sceneSet_; }
    // The reads a pass that binds the scene set from `stages` declares (CommandRecorder).
    void declareSceneSetReads(std::vector<ResourceUse>& uses, VkPipelineStageFlags2 stages) const;
    // Every texture image (the white one included).
    std::vector<const Image*> textures() const;
    // Whether a mesh's material is alpha-tested (Mask or Blend): its BLAS geometry is then
    // built non-opaque, so shadow rays run the alpha test on it. Any mesh at all?
    bool meshAlphaTested(uint32_t mesh) const;
    bool anyAlphaTested() const { return anyAlphaTested_; }
    // Whether a mesh's material is alpha-blended (the transparent pass draws it where rays are
    // traced; the G-buffer does otherwise). Any instance of one at all?
    bool meshBlended(uint32_t mesh) const;
    bool anyBlended() const { return anyBlended_; }
    // Recomputed on first use after instances moved (once per frame, not once per instance).
    Bounds bounds() const;
    size_t triangleCount() const { return triangles_; }

    // Moves an instance (between frames; DeferredPipeline::update). The bounds are then
    // recomputed exactly, as at load, so the shadow-map fit and depth range follow -- unless
    // fixed bounds were set (an animation's, which cover every pose).
    void setInstanceTransform(uint32_t instance, const glm::mat4& transform);
    void setFixedBounds(const Bounds& bounds);

private:
    Scene scene_;  // CPU copy: instances and materials are read per frame
    Buffer vertices_;
    Buffer deformed_, previousDeformed_;
    Buffer previousTransforms_;
    std::vector<glm::mat4> lastTransforms_;
    bool deforms_ = false;
    bool fixedBounds_ = false;
    Buffer indices_;
    Buffer attributes_;
    Buffer deformedAttributes_;
    bool deformsTangents_ = false;
    std::vector<GpuMeshRange> meshes_;
    std::vector<Image> textures_;
    Image white_;
    std::vector<std::pair<SamplerDesc, UniqueSampler>> samplers_;  // one per distinct glTF sampler
    Buffer materials_;   // MaterialGpu[]
    Buffer instances_;   // InstanceGpu[]
    bool anyAlphaTested_ = false;
    bool anyBlended_ = false;
    UniqueDescriptorSetLayout sceneSetLayout_;
    DescriptorPool pool_;
    VkDescriptorSet sceneSet_ = VK_NULL_HANDLE;
    mutable Bounds bounds_;
    mutable bool boundsDirty_ = false;
    size_t triangles_ = 0;
};

}  // namespace voltex
