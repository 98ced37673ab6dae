#include "renderer/rt_accel.h"

#include <algorithm>

#include "gpu/gpu_timer.h"
#include "gpu/vk_check.h"

namespace voltex {

VkTransformMatrixKHR toVkTransform(const glm::mat4& m) {
    VkTransformMatrixKHR t;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) t.matrix[r][c] = m[c][r];
    return t;
}

RtAccel::AccelerationStructure RtAccel::create(VkAccelerationStructureTypeKHR type,
                                               VkDeviceSize size, const char* name) const {
    AccelerationStructure as;
    as.storage = Buffer(ctx_, size,
                        VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR |
                            VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT,
                        VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, name);
    VkAccelerationStructureCreateInfoKHR ci{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_CREATE_INFO_KHR};
    ci.buffer = as.storage;
    ci.size = size;
    ci.type = type;
    VkAccelerationStructureKHR raw;
    VK_CHECK(vkx.createAccelerationStructure(ctx_.device(), &ci, nullptr, &raw));
    as.handle = UniqueAccelerationStructure(ctx_.device(), raw);
    ctx_.setName(raw, VK_OBJECT_TYPE_ACCELERATION_STRUCTURE_KHR, name);
    VkAccelerationStructureDeviceAddressInfoKHR ai{
        VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR};
    ai.accelerationStructure = raw;
    as.address = vkx.getAccelerationStructureDeviceAddress(ctx_.device(), &ai);
    return as;
}

RtAccel::RtAccel(const GpuContext& ctx, const GpuScene& scene) : ctx_(ctx) {
    if (!ctx.features().accelerationStructure)
        throw UserError(ctx.deviceName() + " has no acceleration structures; RT shadows are unavailable");
    VkDevice dev = ctx.device();
    const VkDeviceSize scratchAlign = ctx.accelProperties().minAccelerationStructureScratchOffsetAlignment;
    const std::vector<GpuMeshRange>& meshes = scene.meshes();

    // ---- BLAS per mesh: sizes first, then one scratch buffer reused with a barrier between builds.
    std::vector<VkAccelerationStructureGeometryKHR> geometries(meshes.size());
    std::vector<VkAccelerationStructureBuildGeometryInfoKHR> builds(meshes.size());
    std::vector<VkAccelerationStructureBuildRangeInfoKHR> ranges(meshes.size());
    std::vector<VkDeviceSize> sizes(meshes.size());
    VkDeviceSize scratchSize = 0;
    for (size_t i = 0; i < meshes.size(); ++i) {
        const GpuMeshRange& m = meshes[i];
        VkAccelerationStructureGeometryKHR& g = geometries[i];
        g = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
        g.geometryType = VK_GEOMETRY_TYPE_TRIANGLES_KHR;
        g.flags = VK_GEOMETRY_OPAQUE_BIT_KHR;  // no any-hit: shadow rays end at the first hit
        auto& tri = g.geometry.triangles;
        tri = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_TRIANGLES_DATA_KHR};
        tri.vertexFormat = VK_FORMAT_R32G32B32_SFLOAT;
        tri.vertexData.deviceAddress = scene.vertexBuffer().address() + VkDeviceSize(m.vertexOffset) * sizeof(Vertex);
        tri.vertexStride = sizeof(Vertex);
        tri.maxVertex = std::max(m.vertexCount, 1u) - 1;
        tri.indexType = VK_INDEX_TYPE_UINT32;
        tri.indexData.deviceAddress = scene.indexBuffer().address() + VkDeviceSize(m.firstIndex) * 4;
        ranges[i] = {m.indexCount / 3, 0, 0, 0};

        VkAccelerationStructureBuildGeometryInfoKHR& b = builds[i];
        b = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR};
        b.type = VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR;
        b.flags = VK_BUILD_ACCELERATION_STRUCTURE_PREFER_FAST_TRACE_BIT_KHR |
                  VK_BUILD_ACCELERATION_STRUCTURE_ALLOW_COMPACTION_BIT_KHR;
        b.mode = VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
        b.geometryCount = 1;
        b.pGeometries = &g;
        VkAccelerationStructureBuildSizesInfoKHR si{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR};
        vkx.getAccelerationStructureBuildSizes(dev, VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR, &b,
                                               &ranges[i].primitiveCount, &si);
        sizes[i] = si.accelerationStructureSize;
        scratchSize = std::max(scratchSize, si.buildScratchSize);
        blasList_.push_back(create(VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR, sizes[i], "blas"));
        b.dstAccelerationStructure = blasList_.back().handle;
        stats_.blasBytes += sizes[i];
    }
    stats_.blasCount = uint32_t(meshes.size());

    // TLAS sizes, so one scratch buffer serves both levels.
    const Scene& s = scene.scene();
    std::vector<VkAccelerationStructureInstanceKHR> instances;
    for (size_t i = 0; i < s.instances.size(); ++i) {
        const Instance& inst = s.instances[i];
        if (meshes[inst.mesh].indexCount == 0) continue;
        VkAccelerationStructureInstanceKHR vi{};
        vi.transform = toVkTransform(inst.transform);
        vi.instanceCustomIndex = uint32_t(i) & 0xFFFFFF;
        vi.mask = 0xFF;
        vi.instanceShaderBindingTableRecordOffset = 0;
        // Shadows must not depend on winding: glTF and OBJ content is often single-sided.
        vi.flags = VK_GEOMETRY_INSTANCE_TRIANGLE_FACING_CULL_DISABLE_BIT_KHR;
        // accelerationStructureReference is filled in once the BLASes are compacted.
        instances.push_back(vi);
    }
    stats_.instanceCount = uint32_t(instances.size());
    instances_ = Buffer(ctx, std::max<size_t>(instances.size(), 1) * sizeof(VkAccelerationStructureInstanceKHR),
                        VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR |
                            VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT,
                        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                        "tlas instances");

    VkAccelerationStructureGeometryKHR tlasGeometry{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
    tlasGeometry.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
    tlasGeometry.geometry.instances = {VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR};
    tlasGeometry.geometry.instances.data.deviceAddress = instances_.address();
    VkAccelerationStructureBuildGeometryInfoKHR tlasBuild{
        VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR};
    tlasBuild.type = VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR;
    tlasBuild.flags = VK_BUILD_ACCELERATION_STRUCTURE_PREFER_FAST_TRACE_BIT_KHR;
    tlasBuild.mode = VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
    tlasBuild.geometryCount = 1;
    tlasBuild.pGeometries = &tlasGeometry;
    uint32_t instanceCount = uint32_t(instances.size());
    VkAccelerationStructureBuildSizesInfoKHR tlasSizes{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR};
    vkx.getAccelerationStructureBuildSizes(dev, VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR, &tlasBuild,
                                           &instanceCount, &tlasSizes);
    scratchSize = std::max(scratchSize, tlasSizes.buildScratchSize);
    stats_.scratchBytes = scratchSize;

    Buffer scratch(ctx, scratchSize + scratchAlign,
                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT,
                   VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "accel scratch");
    VkDeviceAddress scratchAddress = alignUp(scratch.address(), scratchAlign);

    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_ACCELERATION_STRUCTURE_COMPACTED_SIZE_KHR;
    qi.queryCount = std::max<uint32_t>(uint32_t(meshes.size()), 1);
    VkQueryPool rawPool;
    VK_CHECK(vkCreateQueryPool(dev, &qi, nullptr, &rawPool));
    UniqueQueryPool compactPool(dev, rawPool);

    const VkAccessFlags2 asRW = VK_ACCESS_2_ACCELERATION_STRUCTURE_WRITE_BIT_KHR |
                                VK_ACCESS_2_ACCELERATION_STRUCTURE_READ_BIT_KHR;
    const VkPipelineStageFlags2 asStage = VK_PIPELINE_STAGE_2_ACCELERATION_STRUCTURE_BUILD_BIT_KHR;
    std::vector<VkAccelerationStructureKHR> handles;
    for (auto& b : blasList_) handles.push_back(b.handle);

    GpuTimer buildTimer(ctx, 4);
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        buildTimer.begin(cmd);
        vkCmdResetQueryPool(cmd, compactPool, 0, qi.queryCount);
        buildTimer.scope(cmd, "blas build");
        for (size_t i = 0; i < builds.size(); ++i) {
            builds[i].scratchData.deviceAddress = scratchAddress;
            const VkAccelerationStructureBuildRangeInfoKHR* range = &ranges[i];
            vkx.cmdBuildAccelerationStructures(cmd, 1, &builds[i], &range);
            // The scratch buffer is reused by the next build.
            memoryBarrier(cmd, asStage, asRW, asStage, asRW);
        }
        buildTimer.end(cmd);
        if (!handles.empty())
            vkx.cmdWriteAccelerationStructuresProperties(
                cmd, uint32_t(handles.size()), handles.data(),
                VK_QUERY_TYPE_ACCELERATION_STRUCTURE_COMPACTED_SIZE_KHR, compactPool, 0);
    });
    stats_.blasBuildMs = buildTimer.results()[0].second;

    // ---- compaction: copy every BLAS into a buffer of its compacted size.
    std::vector<VkDeviceSize> compacted(handles.size());
    if (!handles.empty())
        VK_CHECK(vkGetQueryPoolResults(dev, compactPool, 0, uint32_t(handles.size()),
                                       compacted.size() * sizeof(VkDeviceSize), compacted.data(),
                                       sizeof(VkDeviceSize),
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    std::vector<AccelerationStructure> compactList;
    for (size_t i = 0; i < handles.size(); ++i) {
        compactList.push_back(create(VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR, compacted[i], "blas compacted"));
        stats_.blasCompactedBytes += compacted[i];
    }
    GpuTimer compactTimer(ctx, 2);
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        compactTimer.begin(cmd);
        compactTimer.scope(cmd, "blas compact");
        for (size_t i = 0; i < handles.size(); ++i) {
            VkCopyAccelerationStructureInfoKHR copy{VK_STRUCTURE_TYPE_COPY_ACCELERATION_STRUCTURE_INFO_KHR};
            copy.src = handles[i];
            copy.dst = compactList[i].handle;
            copy.mode = VK_COPY_ACCELERATION_STRUCTURE_MODE_COMPACT_KHR;
            vkx.cmdCopyAccelerationStructure(cmd, &copy);
        }
        compactTimer.end(cmd);
    });
    stats_.blasCompactMs = compactTimer.results()[0].second;
    blasList_ = std::move(compactList);  // the uncompacted BLASes are freed here

    // ---- TLAS over the compacted BLASes: point the instances at their new addresses.
    for (size_t i = 0, k = 0; i < s.instances.size(); ++i)
        if (meshes[s.instances[i].mesh].indexCount != 0)
            instances[k++].accelerationStructureReference = blasList_[s.instances[i].mesh].address;
    if (!instances.empty())
        memcpy(instances_.data(), instances.data(), instances.size() * sizeof(instances[0]));
    tlas_ = create(VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR, tlasSizes.accelerationStructureSize, "tlas");
    stats_.tlasBytes = tlasSizes.accelerationStructureSize;
    tlasBuild.dstAccelerationStructure = tlas_.handle;
    tlasBuild.scratchData.deviceAddress = scratchAddress;
    VkAccelerationStructureBuildRangeInfoKHR tlasRange{instanceCount, 0, 0, 0};
    const VkAccelerationStructureBuildRangeInfoKHR* tlasRangePtr = &tlasRange;
    GpuTimer tlasTimer(ctx, 2);
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        tlasTimer.begin(cmd);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_HOST_BIT | asStage, VK_ACCESS_2_HOST_WRITE_BIT | asRW,
                      asStage, asRW);
        tlasTimer.scope(cmd, "tlas build");
        vkx.cmdBuildAccelerationStructures(cmd, 1, &tlasBuild, &tlasRangePtr);
        tlasTimer.end(cmd);
        memoryBarrier(cmd, asStage, VK_ACCESS_2_ACCELERATION_STRUCTURE_WRITE_BIT_KHR,
                      VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_ACCELERATION_STRUCTURE_READ_BIT_KHR);
    });
    stats_.tlasBuildMs = tlasTimer.results()[0].second;
}

}  // namespace voltex
