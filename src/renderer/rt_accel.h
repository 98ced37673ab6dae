// RtAccel: the spec's BLAS/TLAS management (rt_accel.rs).
//
// One BLAS per mesh (opaque triangles, PREFER_FAST_TRACE, built on the GPU from the packed,
// spatially sorted scene buffers, then compacted) and one TLAS with an instance per scene
// instance (3x4 row-major transform, mask 0xFF, custom index = instance id). Static geometry
// only, as the spec: built once at load, never refit.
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
    double blasBuildMs = 0, blasCompactMs = 0, tlasBuildMs = 0;  // GPU timestamps
};

class RtAccel {
public:
    RtAccel(const GpuContext& ctx, const GpuScene& scene);

    VkAccelerationStructureKHR tlas() const { return tlas_.handle; }
    const RtAccelStats& stats() const { return stats_; }

private:
    struct AccelerationStructure {
        Buffer storage;
        UniqueAccelerationStructure handle;
        VkDeviceAddress address = 0;
    };
    AccelerationStructure create(VkAccelerationStructureTypeKHR type, VkDeviceSize size,
                                 const char* name) const;

    const GpuContext& ctx_;
    std::vector<AccelerationStructure> blasList_;  // indexed like GpuScene::meshes()
    AccelerationStructure tlas_;
    Buffer instances_;
    RtAccelStats stats_;
};

// Row-major 3x4 of an affine glm (column-major) matrix, as VkTransformMatrixKHR wants.
VkTransformMatrixKHR toVkTransform(const glm::mat4& m);

}  // namespace voltex
