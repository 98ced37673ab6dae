// GPU struct layouts shared with GLSL: sizes and offsets pinned (the static_asserts in the
// shared headers fail the build; these tests document and double-check them).
#include <cstddef>

#include <gtest/gtest.h>

#include "renderer/rt_accel.h"
#include "shaders/shared/frame.h"
#include "shaders/shared/rt_shadow.h"
#include "shaders/shared/shadow_map.h"

namespace voltex {
namespace {

TEST(Layouts, RtShadowUniformIsTheSpecs32Bytes) {
    EXPECT_EQ(sizeof(gpu::RtShadowUniform), 32u);
    EXPECT_EQ(offsetof(gpu::RtShadowUniform, light_direction), 0u);
    EXPECT_EQ(offsetof(gpu::RtShadowUniform, _pad0), 12u);
    EXPECT_EQ(offsetof(gpu::RtShadowUniform, width), 16u);
    EXPECT_EQ(offsetof(gpu::RtShadowUniform, height), 20u);
    EXPECT_EQ(offsetof(gpu::RtShadowUniform, _pad1), 24u);
}

TEST(Layouts, FrameAndDrawStructs) {
    EXPECT_EQ(sizeof(gpu::FrameUniform), 320u);
    EXPECT_EQ(offsetof(gpu::FrameUniform, viewDirection), 304u);
    EXPECT_EQ(offsetof(gpu::FrameUniform, cameraPos), 128u);
    EXPECT_EQ(offsetof(gpu::FrameUniform, options), 192u);
    EXPECT_LE(sizeof(gpu::DrawPushConstants), 128u);  // the guaranteed push-constant size
    EXPECT_EQ(sizeof(gpu::ShadowUniform), 80u);
    EXPECT_EQ(sizeof(Vertex), 32u);
}

TEST(RtAccel, TransformIsRowMajor3x4) {
    glm::mat4 m(1.0f);
    m[3] = glm::vec4(10, 20, 30, 1);  // translation (column 3)
    m[0][1] = 2.0f;                   // column 0, row 1
    VkTransformMatrixKHR t = toVkTransform(m);
    EXPECT_EQ(t.matrix[0][3], 10.0f);
    EXPECT_EQ(t.matrix[1][3], 20.0f);
    EXPECT_EQ(t.matrix[2][3], 30.0f);
    EXPECT_EQ(t.matrix[1][0], 2.0f);
    EXPECT_EQ(t.matrix[0][1], 0.0f);
}

}  // namespace
}  // namespace voltex
