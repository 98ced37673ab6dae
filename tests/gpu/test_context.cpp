// GpuContext: device choice, optional RT features, feature masking, backend fallback chain.
#include "gpu/vk_check.h"
#include "gpu_test_support.h"
#include "renderer/shadow_backend.h"

namespace voltex {
namespace {

TEST(GpuContext, CreatesWithValidationAndReportsRayTracing) {
    auto ctx = test::makeContext();
    EXPECT_TRUE(ctx->validationEnabled());
    EXPECT_FALSE(ctx->deviceName().empty());
    test::requireRayTracing(*ctx);
    EXPECT_TRUE(ctx->features().accelerationStructure);
    EXPECT_TRUE(ctx->features().bufferDeviceAddress);
    EXPECT_GT(ctx->rtPipelineProperties().shaderGroupHandleSize, 0u);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(GpuContext, NoDeviceMatchingFilterIsAUserError) {
    GpuContextOptions o;
    o.gpuFilter = "no-such-gpu-anywhere";
    try {
        GpuContext ctx(o);
        FAIL() << "expected UserError";
    } catch (const UserError& e) {
        EXPECT_NE(std::string(e.what()).find("no-such-gpu-anywhere"), std::string::npos) << e.what();
    }
}

TEST(ShadowBackend, AutoPrefersRayQuery) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    EXPECT_EQ(chooseShadowBackend(ShadowMode::Auto, *ctx).backend, ShadowBackend::RayQuery);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(ShadowBackend, AutoFallsBackToPipelineWithoutRayQuery) {
    auto ctx = test::makeContext(kFeatureRayQuery);
    EXPECT_FALSE(ctx->features().rayQuery);
    ASSERT_TRUE(ctx->features().rayTracingPipeline) << ctx->featureReport();
    BackendChoice c = chooseShadowBackend(ShadowMode::Auto, *ctx);
    EXPECT_EQ(c.backend, ShadowBackend::Pipeline);
    EXPECT_NE(c.reason.find("rayquery=masked"), std::string::npos) << c.reason;
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(ShadowBackend, AutoFallsBackToPcfWithoutRayTracing) {
    auto ctx = test::makeContext(kFeatureRayQuery | kFeatureRayTracingPipeline);
    EXPECT_FALSE(ctx->features().accelerationStructure);
    EXPECT_EQ(chooseShadowBackend(ShadowMode::Auto, *ctx).backend, ShadowBackend::Pcf);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(ShadowBackend, ForcingAMissingFeatureIsExitCode2) {
    auto ctx = test::makeContext(kFeatureAccelerationStructure);
    for (ShadowMode m : {ShadowMode::RayQuery, ShadowMode::Pipeline}) {
        try {
            chooseShadowBackend(m, *ctx);
            FAIL() << "expected UserError";
        } catch (const UserError& e) {
            EXPECT_EQ(e.exitCode, 2);
            EXPECT_NE(std::string(e.what()).find(ctx->deviceName()), std::string::npos);
        }
    }
    EXPECT_EQ(chooseShadowBackend(ShadowMode::Pcf, *ctx).backend, ShadowBackend::Pcf);
}

TEST(ShadowBackend, EnvironmentVariableMasksFeatures) {
    setenv("VOLTEX_MASK_FEATURES", "rayquery", 1);
    auto ctx = test::makeContext();
    unsetenv("VOLTEX_MASK_FEATURES");
    EXPECT_FALSE(ctx->features().rayQuery);
    EXPECT_TRUE(ctx->features().rayTracingPipeline);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

}  // namespace
}  // namespace voltex
