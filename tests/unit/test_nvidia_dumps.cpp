// Dumps rendered on the NVIDIA H100 (ray-tracing-pipeline backend, see docs/gpu_machine.md)
// and committed under tests/data/nvidia/: they must pass the same Embree reference as
// lavapipe's. CPU only: this checks the real GPU's output on every CI run.
#include <gtest/gtest.h>

#include "reference/embree_reference.h"

namespace voltex {
namespace {

struct NvidiaDump {
    const char* dir;
    const char* scene;  // the scene as found on this machine (the dump names the GPU machine's path)
};

class NvidiaDumps : public ::testing::TestWithParam<NvidiaDump> {};

TEST_P(NvidiaDumps, PassTheEmbreeReference) {
    std::filesystem::path dir = std::filesystem::path(VOLTEX_TEST_DATA_DIR) / "nvidia" / GetParam().dir;
    reference::DumpInfo info = reference::readDumpInfo(dir);
    EXPECT_EQ(info.backend.value_or(""), "pipeline") << "the H100 has no ray queries: auto must pick pipeline";
    reference::DumpData dump = reference::readDump(dir);
    Scene scene = loadScene(GetParam().scene);
    transformScene(scene, float(info.scale.value_or(1.0)), glm::vec3(info.translate.value_or(glm::dvec3(0.0))));
    reference::EmbreeScene embree(scene);
    reference::ReferenceMask mask = reference::traceReference(embree, dump, *info.lightDirection, embree.radius());
    reference::Agreement a = reference::compareMasks(dump.shadow, mask);
    EXPECT_GT(a.refLit, 1000u);
    EXPECT_GT(a.refOccluded, 500u);
    EXPECT_GE(a.fraction(), 0.999) << a.agreeing << " of " << a.compared << " (leaks " << a.lightLeaks
                                   << ", acne " << a.acne << ")";
}

INSTANTIATE_TEST_SUITE_P(
    H100, NvidiaDumps,
    ::testing::Values(NvidiaDump{"default_small", "builtin:default"},
                      // x100, 20 km out: caught per-component ray offsets failing on the H100
                      NvidiaDump{"city", "builtin:default"},
                      NvidiaDump{"engine_small",
                                 "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"}),
    [](const auto& info) { return std::string(info.param.dir); });

}  // namespace
}  // namespace voltex
