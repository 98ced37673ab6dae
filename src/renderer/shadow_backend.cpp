#include "renderer/shadow_backend.h"

#include "gpu/vk_check.h"

namespace voltex {

const char* backendName(ShadowBackend backend) {
    switch (backend) {
        case ShadowBackend::RayQuery: return "rayquery";
        case ShadowBackend::Pipeline: return "pipeline";
        case ShadowBackend::Pcf: return "pcf";
    }
    return "?";
}

std::string unshadowedLights(ShadowBackend backend, size_t localLights) {
    if (backend != ShadowBackend::Pcf || localLights == 0) return "";
    return "shadows: pcf shadows the sun only; the scene's " +
           (localLights == 1 ? std::string("point or spot light lights") : std::to_string(localLights) + " point and spot lights light") +
           " it unshadowed (ray tracing shadows them)";
}

ShadowMode parseShadowMode(const std::string& t) {
    if (t == "auto") return ShadowMode::Auto;
    if (t == "rayquery") return ShadowMode::RayQuery;
    if (t == "pipeline") return ShadowMode::Pipeline;
    if (t == "pcf") return ShadowMode::Pcf;
    throw UserError("--shadows must be auto, rayquery, pipeline or pcf, not '" + t + "'", 2);
}

BackendChoice chooseShadowBackend(ShadowMode requested, const GpuContext& ctx) {
    const GpuFeatures& f = ctx.features();
    const std::string dev = ctx.deviceName();
    const std::string why = " (" + ctx.featureReport() + ")";
    switch (requested) {
        case ShadowMode::RayQuery:
            if (!f.rayQuery)
                throw UserError("--shadows rayquery: " + dev + " has no usable VK_KHR_ray_query" + why, 2);
            return {ShadowBackend::RayQuery, "forced by --shadows rayquery"};
        case ShadowMode::Pipeline:
            if (!f.rayTracingPipeline)
                throw UserError("--shadows pipeline: " + dev + " has no usable VK_KHR_ray_tracing_pipeline" + why, 2);
            return {ShadowBackend::Pipeline, "forced by --shadows pipeline"};
        case ShadowMode::Pcf:
            return {ShadowBackend::Pcf, "forced by --shadows pcf"};
        case ShadowMode::Auto:
            if (f.rayQuery) return {ShadowBackend::RayQuery, "auto: the device has ray queries" + why};
            if (f.rayTracingPipeline)
                return {ShadowBackend::Pipeline, "auto: no ray queries, but ray-tracing pipelines" + why};
            return {ShadowBackend::Pcf, "auto: no ray tracing on this device, PCF shadow map" + why};
    }
    return {ShadowBackend::Pcf, ""};
}

}  // namespace voltex
