#include "reference/embree_reference.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <embree3/rtcore.h>
#include <glm/gtc/constants.hpp>
#include <nlohmann/json.hpp>

#include "common/json_read.h"
#include "reference/alpha_coverage.h"
#include "reference/parallel_rows.h"
#include "scene/animation.h"
#include "scene/file_io.h"

namespace voltex::reference {

namespace {

// ---------------------------------------------------------------------------------------
// Embree scene
// ---------------------------------------------------------------------------------------

void recordEmbreeError(void* userPtr, RTCError code, const char* message) {
    // Keep the first error: later ones are usually consequences of it.
    auto* text = static_cast<std::string*>(userPtr);
    if (text->empty()) {
        *text = std::string(message ? message : "unknown error") + " (code " +
                std::to_string(int(code)) + ")";
    }
}

bool finite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

glm::dvec3 toWorld(const glm::dmat4& m, const glm::vec3& p) {
    return glm::dvec3(m * glm::dvec4(glm::dvec3(p), 1.0));
}

const voltex::Mesh& instanceMesh(const voltex::Scene& scene, size_t instanceIndex) {
    const voltex::Instance& inst = scene.instances[instanceIndex];
    if (inst.mesh >= scene.meshes.size()) {
        throw std::runtime_error("instance " + std::to_string(instanceIndex) +
                                 " refers to mesh " + std::to_string(inst.mesh) +
                                 " but the scene has only " +
                                 std::to_string(scene.meshes.size()) + " meshes.");
    }
    return scene.meshes[inst.mesh];
}

// The occlusion filter of the alpha-tested geometry: a hit below the material's cutoff is not
// there. Embree passes N rays at once (streams and packets); valid[i] == -1 marks live ones.
void alphaOcclusionFilter(const RTCFilterFunctionNArguments* args) {
    const auto* coverage = static_cast<const AlphaCoverage*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
        const float u = RTCHitN_u(args->hit, args->N, i), v = RTCHitN_v(args->hit, args->N, i);
        if (!coverage->blocks(prim, u, v)) args->valid[i] = 0;
    }
}

}  // namespace

EmbreeScene::EmbreeScene(const voltex::Scene& scene)
    : lastError_(std::make_unique<std::string>()) {
    // Validate and size everything first so that Embree buffers are allocated exactly once.
    size_t vertexCount = 0;
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const voltex::Mesh& mesh = instanceMesh(scene, i);
        if (mesh.indices.size() % 3 != 0) {
            throw std::runtime_error("mesh '" + mesh.name + "' has " +
                                     std::to_string(mesh.indices.size()) +
                                     " indices, which is not a whole number of triangles.");
        }
        for (uint32_t index : mesh.indices) {
            if (index >= mesh.vertices.size()) {
                throw std::runtime_error("mesh '" + mesh.name + "' has index " +
                                         std::to_string(index) + " but only " +
                                         std::to_string(mesh.vertices.size()) + " vertices.");
            }
        }
        vertexCount += mesh.vertices.size();
    }
    if (vertexCount > std::numeric_limits<uint32_t>::max()) {
        throw std::runtime_error("the scene has more than 2^32 instanced vertices.");
    }

    // Pass 1: world bounds in double. The transform is repeated in pass 2 rather than keeping
    // millions of dvec3s around; a 4x4 multiply is far cheaper than the BVH build.
    glm::dvec3 lo(std::numeric_limits<double>::infinity());
    glm::dvec3 hi(-std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const glm::dmat4 m(scene.instances[i].transform);
        for (const voltex::Vertex& v : instanceMesh(scene, i).vertices) {
            const glm::dvec3 w = toWorld(m, v.position);
            if (finite(w)) {
                lo = glm::min(lo, w);
                hi = glm::max(hi, w);
            }
        }
    }
    if (lo.x <= hi.x) {
        boundsMin_ = lo;
        boundsMax_ = hi;
        base_ = (lo + hi) * 0.5;
    }

    // Pass 2: rebased float vertices of every instance, concatenated. Subtract the rebased
    // origin in double and round once to float.
    std::vector<glm::vec3> vertices(vertexCount);
    std::vector<uint8_t> vertexFinite(vertexCount);
    std::vector<uint32_t> firstVertex(scene.instances.size());
    size_t nextVertex = 0;
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const glm::dmat4 m(scene.instances[i].transform);
        firstVertex[i] = uint32_t(nextVertex);
        for (const voltex::Vertex& v : instanceMesh(scene, i).vertices) {
            const glm::dvec3 w = toWorld(m, v.position);
            const glm::vec3 rel(w - base_);
            const bool ok = finite(w) && finite(rel);
            vertexFinite[nextVertex] = ok;
            vertices[nextVertex] = ok ? rel : glm::vec3(0.0f);
            ++nextVertex;
        }
    }
    // Triangles with a non-finite vertex are dropped (Embree would skip them anyway; dropping
    // them here keeps triangleCount() honest).
    // Alpha-tested triangles (by their mesh's material) go to their own list, with the
    // texture coordinates and vertex alpha the filter needs, in the same order.
    std::vector<int32_t> alphaMaterial;
    AlphaCoverage coverage = makeAlphaCoverage(scene, alphaMaterial);
    std::vector<uint32_t> triangles, alphaTriangles;
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const voltex::Mesh& mesh = instanceMesh(scene, i);
        const std::vector<uint32_t>& indices = mesh.indices;
        const int32_t am = mesh.material < alphaMaterial.size() ? alphaMaterial[mesh.material] : -1;
        for (size_t t = 0; t < indices.size(); t += 3) {
            const uint32_t a = firstVertex[i] + indices[t];
            const uint32_t b = firstVertex[i] + indices[t + 1];
            const uint32_t c = firstVertex[i] + indices[t + 2];
            if (vertexFinite[a] && vertexFinite[b] && vertexFinite[c]) {
                if (am >= 0) {
                    alphaTriangles.insert(alphaTriangles.end(), {a, b, c});
                    addAlphaTriangle(coverage, uint32_t(am), mesh, t);
                } else {
                    triangles.insert(triangles.end(), {a, b, c});
                }
            }
        }
    }
    vertexFinite = {};
    triangleCount_ = (triangles.size() + alphaTriangles.size()) / 3;

    device_ = rtcNewDevice(nullptr);
    if (!device_) {
        throw std::runtime_error("Embree could not create a device (error " +
                                 std::to_string(int(rtcGetDeviceError(nullptr))) + ").");
    }
    // From here on the destructor will not run if we throw, so release explicitly.
    try {
        rtcSetDeviceErrorFunction(device_, recordEmbreeError, lastError_.get());
        auto check = [this](const char* what) {
            if (rtcGetDeviceError(device_) != RTC_ERROR_NONE || !lastError_->empty()) {
                throw std::runtime_error("Embree failed to " + std::string(what) + ": " +
                                         (lastError_->empty() ? "unknown error" : *lastError_) +
                                         ".");
            }
        };

        scene_ = rtcNewScene(device_);
        check("create a scene");
        // ROBUST: Embree avoids its faster but less accurate traversal and intersection tricks,
        // so a shadow ray cannot slip through the shared edge of two triangles (a light leak
        // the reference must never produce itself).
        rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
        rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);

        if (!alphaTriangles.empty() &&
            !rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED)) {
            throw std::runtime_error("this Embree was built without filter functions, which the "
                                     "reference needs for alpha-tested materials.");
        }
        // One triangle geometry holds every opaque instance, a second one (with the alpha
        // filter) every alpha-tested one: flattening costs memory only for instanced meshes and
        // gives the builder a well-balanced BVH.
        auto attach = [&](const std::vector<uint32_t>& tris, bool alphaTested) {
            const size_t count = tris.size() / 3;
            if (count == 0) return;
            RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
            check("create a triangle geometry");
            // Released at scope exit (the scene keeps its own reference once attached).
            std::unique_ptr<RTCGeometryTy, void (*)(RTCGeometry)> geomRef(geom,
                                                                         rtcReleaseGeometry);
            rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
            // Embree's own buffers: they carry the padding its SIMD vertex loads need.
            void* vb = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                               RTC_FORMAT_FLOAT3, sizeof(glm::vec3),
                                               vertices.size());
            void* ib = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                               3 * sizeof(uint32_t), count);
            check("allocate the geometry buffers");
            if (!vb || !ib) throw std::runtime_error("Embree failed to allocate geometry buffers.");
            std::memcpy(vb, vertices.data(), vertices.size() * sizeof(glm::vec3));
            std::memcpy(ib, tris.data(), tris.size() * sizeof(uint32_t));
            if (alphaTested) {
                alpha_ = std::make_unique<AlphaCoverage>(std::move(coverage));
                rtcSetGeometryUserData(geom, alpha_.get());
                rtcSetGeometryOccludedFilterFunction(geom, alphaOcclusionFilter);
                rtcSetGeometryIntersectFilterFunction(geom, alphaOcclusionFilter);
            }
            rtcCommitGeometry(geom);
            rtcAttachGeometry(scene_, geom);
            check("build the triangle geometry");
        };
        attach(triangles, false);
        attach(alphaTriangles, true);
        vertices = {};
        triangles = {};
        alphaTriangles = {};
        rtcCommitScene(scene_);
        check("build the BVH");
    } catch (...) {
        release();
        throw;
    }
}

EmbreeScene::~EmbreeScene() { release(); }

EmbreeScene::EmbreeScene(EmbreeScene&& other) noexcept { *this = std::move(other); }

EmbreeScene& EmbreeScene::operator=(EmbreeScene&& other) noexcept {
    if (this != &other) {
        release();
        device_ = std::exchange(other.device_, nullptr);
        scene_ = std::exchange(other.scene_, nullptr);
        // The error callback points at the string, not at this object, so it survives a move.
        lastError_ = std::move(other.lastError_);
        boundsMin_ = other.boundsMin_;
        boundsMax_ = other.boundsMax_;
        base_ = other.base_;
        triangleCount_ = std::exchange(other.triangleCount_, 0);
        alpha_ = std::move(other.alpha_);  // Embree holds the pointer, not the object: it survives
    }
    return *this;
}

void EmbreeScene::release() noexcept {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
    scene_ = nullptr;
    device_ = nullptr;
}

size_t EmbreeScene::alphaTestedTriangleCount() const { return alpha_ ? alpha_->triangles.size() : 0; }

double EmbreeScene::radius() const { return glm::length(boundsMax_ - boundsMin_) * 0.5; }

namespace {

// A shadow ray in Embree's frame: origin already rebased, tnear 0, tfar = tmax (float).
RTCRay makeShadowRay(const glm::vec3& o, const glm::dvec3& dir, double tmax) {
    const glm::vec3 d(dir);
    RTCRay ray{};
    ray.org_x = o.x;
    ray.org_y = o.y;
    ray.org_z = o.z;
    ray.tnear = 0.0f;
    ray.dir_x = d.x;
    ray.dir_y = d.y;
    ray.dir_z = d.z;
    ray.time = 0.0f;
    // A tmax beyond float range is an unbounded ray, not an overflow.
    ray.tfar = tmax >= double(std::numeric_limits<float>::max())
                   ? std::numeric_limits<float>::infinity()
                   : float(tmax);
    ray.mask = ~0u;
    ray.id = 0;
    ray.flags = 0;
    return ray;
}

}  // namespace

bool EmbreeScene::occluded(const glm::dvec3& origin, const glm::dvec3& dir, double tmax) const {
    if (!scene_) return false;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray = makeShadowRay(glm::vec3(origin - base_), dir, tmax);
    rtcOccluded1(scene_, &context, &ray);
    // Embree signals a hit by setting tfar to -inf.
    return ray.tfar < 0.0f;
}

size_t EmbreeScene::countOccluded(const glm::dvec3& origin, std::span<const glm::dvec3> dirs,
                                  std::span<const double> tmax) const {
    if (dirs.size() != tmax.size()) {
        throw std::invalid_argument("EmbreeScene::countOccluded: dirs and tmax differ in length.");
    }
    if (!scene_ || dirs.empty()) return 0;
    // One buffer per thread, reused for every pixel that thread traces.
    thread_local std::vector<RTCRay> rays;
    rays.resize(dirs.size());
    const glm::vec3 o(origin - base_);
    for (size_t k = 0; k < dirs.size(); ++k) rays[k] = makeShadowRay(o, dirs[k], tmax[k]);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcOccluded1M(scene_, &context, rays.data(), unsigned(rays.size()), sizeof(RTCRay));
    size_t hits = 0;
    for (const RTCRay& ray : rays) hits += ray.tfar < 0.0f;
    return hits;
}

// -----------------------------------------------------------------------------------------
// Dump files
// -----------------------------------------------------------------------------------------

namespace {

std::string sizeText(uint32_t w, uint32_t h) { return std::to_string(w) + "x" + std::to_string(h); }

// A grey 8-bit dump image (shadow.png, visibility_<i>.png) as one channel, checked against
// the size of position.pfm.
voltex::Image8 readGreyImage(const std::filesystem::path& path, uint32_t width,
                             uint32_t height) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        throw std::runtime_error(path.string() + ": the file is missing from the dump.");
    }
    voltex::Image8 image = voltex::readPng(path);  // throws "PATH: reason"
    if (image.width != width || image.height != height) {
        throw std::runtime_error(path.string() + ": the image is " +
                                 sizeText(image.width, image.height) + " but position.pfm is " +
                                 sizeText(width, height) + ".");
    }
    if (image.channels == 0 ||
        image.pixels.size() != size_t(image.width) * image.height * image.channels) {
        throw std::runtime_error(path.string() + ": the pixel data does not match the image size.");
    }
    if (image.channels == 1) return image;
    // A grey PNG saved as RGB(A) carries the value in every colour channel.
    voltex::Image8 grey;
    grey.width = image.width;
    grey.height = image.height;
    grey.channels = 1;
    grey.pixels.resize(size_t(image.width) * image.height);
    for (size_t i = 0; i < grey.pixels.size(); ++i) {
        grey.pixels[i] = image.pixels[i * image.channels];
    }
    return grey;
}

}  // namespace

constexpr float kMaxDumpCoordinate = 1e15f;

DumpData readDump(const std::filesystem::path& dir) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) {
        throw std::runtime_error(dir.string() + ": the dump directory does not exist.");
    }
    const auto positionPath = dir / "position.pfm";
    const auto normalPath = dir / "normal.pfm";
    const auto shadowPath = dir / "shadow.png";
    for (const auto& p : {positionPath, normalPath, shadowPath}) {
        // Missing, or there but not a file (a directory, a device): the readers below say which.
        if (!std::filesystem::exists(p, ec)) {
            throw std::runtime_error(p.string() + ": the file is missing from the dump.");
        }
    }
    // readPfm/readPng already throw "PATH: reason".
    const voltex::ImageRgb32f position = voltex::readPfm(positionPath);
    const voltex::ImageRgb32f normal = voltex::readPfm(normalPath);
    if (position.width == 0 || position.height == 0) {
        throw std::runtime_error(positionPath.string() + ": the image is empty.");
    }
    if (position.pixels.size() != size_t(position.width) * position.height ||
        normal.pixels.size() != size_t(normal.width) * normal.height) {
        throw std::runtime_error(dir.string() + ": a PFM's pixel count does not match its size.");
    }
    if (normal.width != position.width || normal.height != position.height) {
        throw std::runtime_error(normalPath.string() + ": the image is " +
                                 sizeText(normal.width, normal.height) +
                                 " but position.pfm is " +
                                 sizeText(position.width, position.height) + ".");
    }
    // A ray from beyond ~1.8e18 is outside what Embree traces (it asserts); no float scene
    // Voltex renders has surfaces out there, so such a value is a corrupt or foreign file.
    for (size_t i = 0; i < position.pixels.size(); ++i) {
        const glm::vec3 p = position.pixels[i];
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
            std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) > kMaxDumpCoordinate)
            throw std::runtime_error(positionPath.string() + ": pixel (" + std::to_string(i % position.width) + ", " +
                                     std::to_string(i / position.width) + ") lies farther than 1e15 from the origin; " +
                                     "not a position Voltex writes.");
    }
    voltex::Image8 shadow = readGreyImage(shadowPath, position.width, position.height);

    DumpData dump;
    dump.width = position.width;
    dump.height = position.height;
    dump.position = position.pixels;
    dump.normal = normal.pixels;
    dump.shadow = std::move(shadow);
    return dump;
}

voltex::Image8 readVisibility(const std::filesystem::path& dir, size_t light, uint32_t width,
                              uint32_t height) {
    return readGreyImage(dir / ("visibility_" + std::to_string(light) + ".png"), width, height);
}

// -----------------------------------------------------------------------------------------
// info.json
// -----------------------------------------------------------------------------------------

namespace {

using Json = nlohmann::ordered_json;

[[noreturn]] void badField(const std::string& source, const std::string& key,
                           const char* expected) {
    throw std::runtime_error(source + ": \"" + key + "\" is not " + expected + ".");
}

// The field, or nullptr where it is absent or null.
const Json* field(const Json& root, const char* key) {
    const auto it = root.find(key);
    return it == root.end() || it->is_null() ? nullptr : &*it;
}

// `name` is the key as error messages spell it ("lights[2].position" for a nested one).
std::optional<glm::dvec3> readVec3(const Json& root, const char* key, const std::string& source,
                                   const std::string& name) {
    const Json* f = field(root, key);
    if (!f) return std::nullopt;
    if (!f->is_array() || f->size() != 3) badField(source, name, "an array of 3 numbers");
    glm::dvec3 out;
    for (int i = 0; i < 3; ++i) {
        if (!(*f)[size_t(i)].is_number()) badField(source, name, "an array of 3 numbers");
        out[i] = (*f)[size_t(i)].get<double>();
    }
    return out;
}

std::optional<glm::dvec3> readVec3(const Json& root, const char* key, const std::string& source) {
    return readVec3(root, key, source, key);
}

// A number >= 0 (a size, a range or an angle), or nullopt where absent.
std::optional<double> readNonNegative(const Json& root, const char* key, const std::string& source,
                                      const std::string& name) {
    const Json* f = field(root, key);
    if (!f) return std::nullopt;
    if (!f->is_number() || !(f->get<double>() >= 0.0)) {
        badField(source, name, "a non-negative number");
    }
    return f->get<double>();
}

DumpLight parseLight(const Json& entry, size_t index, const std::string& source) {
    const std::string prefix = "lights[" + std::to_string(index) + "]";
    if (!entry.is_object()) badField(source, prefix, "an object");
    auto name = [&](const char* key) { return prefix + "." + key; };
    auto required = [&](const char* key) -> glm::dvec3 {
        const auto v = readVec3(entry, key, source, name(key));
        if (!v) throw std::runtime_error(source + ": \"" + name(key) + "\" is missing.");
        return *v;
    };
    DumpLight light;
    const Json* type = field(entry, "type");
    if (!type) throw std::runtime_error(source + ": \"" + name("type") + "\" is missing.");
    if (!type->is_string()) badField(source, name("type"), "a string");
    const std::string t = type->get<std::string>();
    if (t == "directional") light.type = DumpLightType::Directional;
    else if (t == "point") light.type = DumpLightType::Point;
    else if (t == "spot") light.type = DumpLightType::Spot;
    else badField(source, name("type"), "\"directional\", \"point\" or \"spot\"");

    if (light.type != DumpLightType::Point) {
        light.direction = required("direction");
        if (!(glm::length(light.direction) > 0.0)) {
            badField(source, name("direction"), "a non-zero vector");
        }
    }
    if (light.type != DumpLightType::Directional) light.position = required("position");
    if (auto c = readVec3(entry, "color", source, name("color"))) light.color = *c;
    if (const Json* f = field(entry, "intensity")) {
        if (!f->is_number()) badField(source, name("intensity"), "a number");
        light.intensity = f->get<double>();
    }
    auto readOptional = [&](const char* key, double& out) {
        if (auto v = readNonNegative(entry, key, source, name(key))) out = *v;
    };
    readOptional("range", light.range);
    readOptional("radius", light.radius);
    if (const Json* f = field(entry, "shadowed")) {
        if (!f->is_boolean()) badField(source, name("shadowed"), "true or false");
        light.shadowed = f->get<bool>();
    }
    double degrees = light.angularDiameter * 180.0 / glm::pi<double>();
    readOptional("angular_diameter_degrees", degrees);
    // A cone of directions wider than a hemisphere is not a sun.
    if (degrees >= 180.0) badField(source, name("angular_diameter_degrees"), "below 180");
    light.angularDiameter = degrees * glm::pi<double>() / 180.0;
    readOptional("inner_cone_angle", light.innerConeAngle);
    readOptional("outer_cone_angle", light.outerConeAngle);
    if (light.outerConeAngle > glm::half_pi<double>()) {
        badField(source, name("outer_cone_angle"), "at most pi/2");
    }
    if (light.innerConeAngle > light.outerConeAngle) {
        badField(source, name("inner_cone_angle"), "at most the outer cone angle");
    }
    return light;
}

}  // namespace

DumpInfo parseDumpInfo(const std::string& jsonText, const std::string& source) {
    const Json root = parseJsonDocument(jsonText, source);
    if (!root.is_object()) throw std::runtime_error(source + ": the top level is not a JSON object.");
    DumpInfo info;
    if (auto light = readVec3(root, "light_direction", source)) info.lightDirection = glm::vec3(*light);
    info.translate = readVec3(root, "translate", source);
    auto readString = [&](const char* key) -> std::optional<std::string> {
        const Json* f = field(root, key);
        if (!f) return std::nullopt;
        if (!f->is_string()) badField(source, key, "a string");
        return f->get<std::string>();
    };
    info.backend = readString("backend");
    info.scene = readString("scene");
    if (const Json* f = field(root, "animation"); f && f->is_number()) {
        if (!f->is_number_unsigned() || f->get<uint64_t>() > 0xFFFFFFFFu) badField(source, "animation", "an animation's index or name");
        info.animationIndex = f->get<uint32_t>();
    } else {
        info.animation = readString("animation");
    }
    info.up = readString("up");
    if (info.up && *info.up != "y" && *info.up != "z") badField(source, "up", "\"y\" or \"z\"");
    if (const Json* f = field(root, "ignore_required")) {
        if (!f->is_boolean()) badField(source, "ignore_required", "true or false");
        info.ignoreRequired = f->get<bool>();
    }
    if (const Json* f = field(root, "ground"); f && !f->is_null()) {
        if (!f->is_object()) badField(source, "ground", "an object or null");
        const auto center = readVec3(*f, "center", source, "ground.center");
        const Json* half = field(*f, "half_size");
        if (!center) badField(source, "ground.center", "[x, y, z]");
        if (!half || !half->is_number() || !(half->get<double>() > 0.0) || !std::isfinite(half->get<double>()))
            badField(source, "ground.half_size", "a positive number");
        info.ground = voltex::GroundPlane{glm::vec3(*center), float(half->get<double>())};
    }
    if (const Json* f = field(root, "time")) {
        if (!f->is_number() || !(f->get<double>() >= 0.0 && f->get<double>() <= voltex::kMaxAnimationTime))
            badField(source, "time", "a number of seconds from 0 to 1e9");
        info.time = f->get<double>();
    }
    if (const Json* f = field(root, "scale")) {
        if (!f->is_number() || !(f->get<double>() >= voltex::kMinSceneScale && f->get<double>() <= voltex::kMaxSceneScale))
            badField(source, "scale", "a number from 0.0001 to 10000");
        info.scale = f->get<double>();
    }
    if (info.translate)
        for (int i = 0; i < 3; ++i)
            if (!(std::abs((*info.translate)[i]) <= voltex::kMaxSceneCoordinate))
                badField(source, "translate", "3 numbers within 1e7 of the origin");
    if (const Json* f = field(root, "lights")) {
        if (!f->is_array()) badField(source, "lights", "an array");
        info.lights.emplace();
        for (size_t i = 0; i < f->size(); ++i) info.lights->push_back(parseLight((*f)[i], i, source));
    }
    if (const Json* f = field(root, "shadow_rays")) {
        if (!f->is_number_unsigned() || f->get<uint64_t>() < 1 ||
            f->get<uint64_t>() > std::numeric_limits<uint32_t>::max()) {
            badField(source, "shadow_rays", "a positive integer");
        }
        info.shadowRays = uint32_t(f->get<uint64_t>());
    }
    return info;
}

DumpInfo readDumpInfo(const std::filesystem::path& dir) {
    const auto path = dir / "info.json";
    // A directory or device there is named as such, not read as an empty document.
    voltex::FileContents file = voltex::readRegularFile(path, 64u << 20);
    if (!file.ok()) throw std::runtime_error(path.string() + ": " + file.problem + ".");
    return parseDumpInfo(std::string(file.bytes.begin(), file.bytes.end()), path.string());
}

voltex::Scene posedForDump(const voltex::Scene& scene, const DumpInfo& info) {
    const float time = float(info.time.value_or(0.0));
    if (!info.animationIndex) return voltex::sceneAtTime(scene, info.animation.value_or(""), time);
    if (*info.animationIndex >= scene.animations.size())
        throw voltex::SceneError(scene.name + ": the dump's animation " + std::to_string(*info.animationIndex) +
                                 " is not one of its " + std::to_string(scene.animations.size()) + " animations");
    return voltex::posedScene(scene, voltex::evaluatePose(scene, int(*info.animationIndex), time));
}

// -----------------------------------------------------------------------------------------
// Tracing
// -----------------------------------------------------------------------------------------

// Why this offset. The shadow ray starts at p + n * eps with tnear = 0, so eps alone must
// carry the origin clear of the surface p lies on, whatever errors p carries:
//
//  * p went through float arithmetic on the GPU (interpolation, the instance transform or a
//    depth reconstruction) and was then stored as float32. Each float operation on world
//    coordinates can be off by about one ulp of the largest coordinate, 2^-23 * |p|_inf,
//    and the storage adds half an ulp. 2e-6 * |p|_inf is about 16 such ulps. This term is
//    what keeps a scene 20 km from the origin free of acne: there the float grid is 2 mm
//    coarse and no offset expressed relative to the scene size alone could cover it.
//  * The reference's own triangles are float offsets from the rebased origin, good to about
//    2^-24 * radius, and errors of a reconstruction that scale with the view (camera distance
//    is of the order of the scene radius when the scene is framed). 1e-4 * radius is about
//    1000 times the former and still a tenth of a pixel footprint when the whole scene spans
//    1000 pixels, so it only blurs contact shadows below pixel size, which compareMasks
//    excludes as edges anyway.
//
// Both terms scale linearly under a uniform scale of the scene about the origin, so the
// classification is scale-invariant; under translation the radius term is unchanged and the
// |p| term grows exactly as the float resolution does. Offsetting along the (geometric)
// normal rather than along the light direction keeps the origin on the lit side of the
// surface's own plane even at grazing light, and it uses nothing from the GPU's bias code.
double shadowRayOffset(const glm::dvec3& p, double sceneRadius) {
    const double maxAbs = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    return 1e-4 * sceneRadius + 2e-6 * maxAbs;
}

ReferenceMask traceReference(const EmbreeScene& scene, const DumpData& dump,
                             glm::vec3 lightDirection, double sceneRadius) {
    const size_t count = size_t(dump.width) * dump.height;
    if (dump.position.size() != count || dump.normal.size() != count) {
        throw std::invalid_argument("traceReference: the dump's position and normal arrays do "
                                    "not hold width * height entries.");
    }
    if (!(sceneRadius >= 0.0) || !std::isfinite(sceneRadius)) {
        throw std::invalid_argument("traceReference: the scene radius must be finite and >= 0.");
    }
    const glm::dvec3 l(lightDirection);
    const double lightLength = glm::length(l);
    if (!(lightLength > 0.0) || !std::isfinite(lightLength)) {
        throw std::invalid_argument("traceReference: the light direction must be a finite, "
                                    "non-zero vector.");
    }
    const glm::dvec3 toLight = -l / lightLength;

    ReferenceMask mask;
    mask.width = dump.width;
    mask.height = dump.height;
    mask.values.assign(count, kRefBackground);

    auto shade = [&](size_t i) -> uint8_t {
        const glm::vec3 pf = dump.position[i];
        const glm::vec3 nf = dump.normal[i];
        if (!finite(pf) || !finite(nf)) return kRefBackground;
        const glm::dvec3 p(pf);
        glm::dvec3 n(nf);
        const double nLength = glm::length(n);
        if (!(nLength > 0.0)) return kRefBackground;
        n /= nLength;
        // Facing away from the sun (or exactly edge-on): unlit, no ray needed.
        if (glm::dot(n, toLight) <= 0.0) return kRefOccluded;
        const glm::dvec3 origin = p + n * shadowRayOffset(p, sceneRadius);
        return scene.occluded(origin, toLight) ? kRefOccluded : kRefLit;
    };

    parallelRows(dump.height, [&](uint32_t y0, uint32_t y1) {
        for (size_t i = size_t(y0) * dump.width; i < size_t(y1) * dump.width; ++i) {
            mask.values[i] = shade(i);
        }
    });
    return mask;
}

// -----------------------------------------------------------------------------------------
// Comparison
// -----------------------------------------------------------------------------------------

namespace {

enum class PixelClass : uint8_t { Background, Excluded, Compared };

void checkComparable(const voltex::Image8& gpu, const ReferenceMask& ref, int edgeRadius) {
    if (edgeRadius < 0) throw std::invalid_argument("compareMasks: edgeRadius must be >= 0.");
    if (gpu.width != ref.width || gpu.height != ref.height) {
        throw std::invalid_argument("compareMasks: the GPU shadow image is " +
                                    std::to_string(gpu.width) + "x" +
                                    std::to_string(gpu.height) + " but the reference is " +
                                    std::to_string(ref.width) + "x" +
                                    std::to_string(ref.height) + ".");
    }
    const size_t count = size_t(ref.width) * ref.height;
    if (ref.values.size() != count || gpu.channels == 0 ||
        gpu.pixels.size() != count * gpu.channels) {
        throw std::invalid_argument("compareMasks: an image's pixel data does not match its "
                                    "size.");
    }
}

PixelClass classify(const ReferenceMask& ref, uint32_t x, uint32_t y, int r) {
    const uint8_t v = ref.at(x, y);
    if (v == kRefBackground) return PixelClass::Background;
    const uint32_t x0 = x >= uint32_t(r) ? x - uint32_t(r) : 0;
    const uint32_t y0 = y >= uint32_t(r) ? y - uint32_t(r) : 0;
    const uint32_t x1 = std::min<uint64_t>(ref.width - 1, uint64_t(x) + uint32_t(r));
    const uint32_t y1 = std::min<uint64_t>(ref.height - 1, uint64_t(y) + uint32_t(r));
    for (uint32_t yy = y0; yy <= y1; ++yy) {
        const uint8_t* row = ref.values.data() + size_t(yy) * ref.width;
        for (uint32_t xx = x0; xx <= x1; ++xx) {
            // A background neighbour differs from v too, so this also catches silhouettes.
            if (row[xx] != v) return PixelClass::Excluded;
        }
    }
    return PixelClass::Compared;
}

bool gpuLit(const voltex::Image8& gpu, size_t i) { return gpu.pixels[i * gpu.channels] >= 128; }

}  // namespace

Agreement compareMasks(const voltex::Image8& gpuShadow, const ReferenceMask& ref,
                       int edgeRadius) {
    checkComparable(gpuShadow, ref, edgeRadius);
    Agreement a;
    a.total = size_t(ref.width) * ref.height;
    for (uint32_t y = 0; y < ref.height; ++y) {
        for (uint32_t x = 0; x < ref.width; ++x) {
            switch (classify(ref, x, y, edgeRadius)) {
            case PixelClass::Background: ++a.background; continue;
            case PixelClass::Excluded: ++a.edgeExcluded; continue;
            case PixelClass::Compared: break;
            }
            const size_t i = size_t(y) * ref.width + x;
            const bool refLit = ref.values[i] == kRefLit;
            const bool lit = gpuLit(gpuShadow, i);
            ++a.compared;
            ++(refLit ? a.refLit : a.refOccluded);
            if (lit == refLit) ++a.agreeing;
            else if (lit) ++a.lightLeaks;
            else ++a.acne;
        }
    }
    return a;
}

voltex::Image8 makeDiffImage(const voltex::Image8& gpuShadow, const ReferenceMask& ref,
                             int edgeRadius) {
    checkComparable(gpuShadow, ref, edgeRadius);
    voltex::Image8 out;
    out.width = ref.width;
    out.height = ref.height;
    out.channels = 3;
    out.pixels.resize(size_t(ref.width) * ref.height * 3);
    for (uint32_t y = 0; y < ref.height; ++y) {
        for (uint32_t x = 0; x < ref.width; ++x) {
            const size_t i = size_t(y) * ref.width + x;
            const PixelClass c = classify(ref, x, y, edgeRadius);
            const bool refLit = ref.values[i] == kRefLit;
            const bool lit = gpuLit(gpuShadow, i);
            glm::u8vec3 colour(0);
            if (c == PixelClass::Compared) {
                colour = lit == refLit ? (lit ? glm::u8vec3(0, 200, 0) : glm::u8vec3(0, 64, 0))
                         : lit          ? glm::u8vec3(255, 0, 0)
                                        : glm::u8vec3(0, 64, 255);
            } else if (c == PixelClass::Excluded) {
                colour = lit == refLit ? glm::u8vec3(110)
                         : lit          ? glm::u8vec3(170, 110, 110)
                                        : glm::u8vec3(110, 110, 170);
            }
            out.pixels[3 * i + 0] = colour.r;
            out.pixels[3 * i + 1] = colour.g;
            out.pixels[3 * i + 2] = colour.b;
        }
    }
    return out;
}

void writeDiffImage(const std::filesystem::path& path, const voltex::Image8& gpuShadow,
                    const ReferenceMask& ref, int edgeRadius) {
    voltex::writePng(path, makeDiffImage(gpuShadow, ref, edgeRadius));
}

}  // namespace voltex::reference
