// RtAccel: the spec's BLAS/TLAS management (rt_accel.rs).
//
// One BLAS per mesh (PREFER_FAST_TRACE, built on the GPU from the packed, spatially sorted
// scene buffers, then compacted) and one TLAS with an instance per scene instance (3x4
// row-major transform, mask 0xFF, custom index = scene instance id = InstanceGpu's index).
// Geometry is OPAQUE (and its instances FORCE_OPAQUE) unless the mesh's material is
// alpha-tested (Material::alphaTested(): MASK or BLEND): only those triangles run the any-hit
// shader / ray-query candidate loop that tests alpha (docs/rt_shadows.md); rigid or deforming.
//
// Rigid meshes' BLASes are built once at load and compacted. Deforming meshes (skinned,
// morphed: GpuScene::deforms) are built ALLOW_UPDATE and kept uncompacted; after the skinning
// pass, recordBlasRefit() updates them in place (MODE_UPDATE) or rebuilds them (every
// `rebuildInterval` refits: refits keep the tree's topology, so its quality decays as the
// mesh moves away from the pose it was built in). Instances may move between frames
// (DeferredPipeline::update): recordTlasBuild() then rebuilds the TLAS inside the frame's
// command buffer from that frame's slice of a host-visible instance buffer. Scratch buffers
// are kept from load. The barriers around all of this (after the previous frame's trace,
// before this frame's) come from the declared uses, like every other pass.
#pragma once

#include <vector>

#include "gpu/resources.h"
#include "renderer/gpu_scene.h"

namespace voltex {

struct RtAccelStats {
    uint32_t blasCount = 0;
    uint32_t instanceCount = 0;
    VkDeviceSize blasBytes = 0;           // before compaction
    VkDeviceSize blasCompactedBytes = 0;  // after
    VkDeviceSize tlasBytes = 0;
    VkDeviceSize scratchBytes = 0;        // largest scratch buffer used
    double blasBuildMs = 0, blasCompactMs = 0, tlasBuildMs = 0;  // GPU timestamps, at load
    uint32_t tlasRebuilds = 0;            // per-frame rebuilds (or updates) since load
    uint32_t deformingBlases = 0;         // built ALLOW_UPDATE, not compacted
    uint32_t blasRefits = 0, blasRebuilds = 0;  // per-frame, since load
    uint32_t alphaTestedBlases = 0;       // built without VK_GEOMETRY_OPAQUE_BIT (alpha-tested material)
};

class RtAccel {
public:
    // `tlasUpdates`: build the TLAS with ALLOW_UPDATE so that moved instances refit it in place
    // (MODE_UPDATE) instead of rebuilding it: cheaper per frame, at some cost in trace speed
    // as instances move far from where it was built.
    RtAccel(const GpuContext& ctx, const GpuScene& scene, bool tlasUpdates = false);

    VkAccelerationStructureKHR tlas() const { return tlas_.handle; }
    const GpuScene& scene() const { return scene_; }
    // The TLAS's storage: what its readers declare (access::accelRead) and its build writes.
    const Buffer& tlasBuffer() const { return tlas_.storage; }
    const RtAccelStats& stats() const { return stats_; }
    // Whether mesh `mesh`'s geometry is non-opaque (its material is alpha-tested).
    bool alphaTested(uint32_t mesh) const { return mesh < alphaTested_.size() && alphaTested_[mesh]; }
    bool anyAlphaTested() const { return stats_.alphaTestedBlases > 0; }

    // Rebuilds the TLAS from the scene's current instance transforms, in `rec`'s frame.
    void recordTlasBuild(CommandRecorder& rec);
    bool tlasUpdates() const { return tlasUpdates_; }
    // Refits (or, when `rebuild`, rebuilds) the deforming meshes' BLASes from the deformed
    // vertex buffer.
    void recordBlasRefit(CommandRecorder& rec, bool rebuild);

private:
    struct AccelerationStructure {
        Buffer storage;
        UniqueAccelerationStructure handle;
        VkDeviceAddress address = 0;
    };
    AccelerationStructure create(VkAccelerationStructureTypeKHR type, VkDeviceSize size,
                                 const char* name) const;
    void buildBlases();
    // Writes the instance records of frame slot `frame` from the scene's transforms.
    void writeInstances(uint32_t frame);
    void recordTlas(CommandRecorder& rec, uint32_t frame, bool update);

    const GpuContext& ctx_;
    const GpuScene& scene_;
    std::vector<AccelerationStructure> blasList_;  // indexed like GpuScene::meshes()
    struct Deforming {
        uint32_t mesh;
        VkAccelerationStructureGeometryKHR geometry;
        VkAccelerationStructureBuildRangeInfoKHR range;
    };
    std::vector<Deforming> deforming_;
    Buffer refitScratch_;
    VkDeviceAddress refitScratchAddress_ = 0;
    std::vector<uint32_t> instanceOf_;             // TLAS instance -> scene instance
    std::vector<bool> alphaTested_;                // per mesh: built non-opaque
    AccelerationStructure tlas_;
    Buffer instances_;  // kFramesInFlight slices of instanceOf_.size() records
    Buffer scratch_;
    VkDeviceAddress scratchAddress_ = 0;
    bool tlasUpdates_ = false;
    RtAccelStats stats_;
};

// Row-major 3x4 of an affine glm (column-major) matrix, as VkTransformMatrixKHR wants.
VkTransformMatrixKHR toVkTransform(const glm::mat4& m);

}  // namespace voltex
