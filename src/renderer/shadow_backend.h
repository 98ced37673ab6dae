// Which pass produces the lighting's shadow factor, chosen once from the device's features.
#pragma once

#include <string>

#include "gpu/gpu_context.h"

namespace voltex {

enum class ShadowMode { Auto, RayQuery, Pipeline, Pcf };  // what the user asked for
enum class ShadowBackend { RayQuery, Pipeline, Pcf };     // what runs

struct BackendChoice {
    ShadowBackend backend;
    std::string reason;  // one line, printed by the apps
};

// auto = rayquery, else pipeline, else pcf. A forced mode the device lacks throws
// UserError (exit code 2) naming the device and the missing extension.
BackendChoice chooseShadowBackend(ShadowMode requested, const GpuContext& ctx);

// What `backend` leaves unshadowed of a scene with `localLights` point and spot lights, as one
// line for the apps' "warning: " ("" when nothing): the PCF fallback shadows the sun only.
std::string unshadowedLights(ShadowBackend backend, size_t localLights);

const char* backendName(ShadowBackend backend);
ShadowMode parseShadowMode(const std::string& text);  // throws UserError (exit 2)

}  // namespace voltex
