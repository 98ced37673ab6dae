#include "reference/embree_reference.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include <embree3/rtcore.h>
#include <nlohmann/json.hpp>

#include "common/json_read.h"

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
    std::vector<uint32_t> triangles;
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const std::vector<uint32_t>& indices = instanceMesh(scene, i).indices;
        for (size_t t = 0; t < indices.size(); t += 3) {
            const uint32_t a = firstVertex[i] + indices[t];
            const uint32_t b = firstVertex[i] + indices[t + 1];
            const uint32_t c = firstVertex[i] + indices[t + 2];
            if (vertexFinite[a] && vertexFinite[b] && vertexFinite[c]) {
                triangles.insert(triangles.end(), {a, b, c});
            }
        }
    }
    vertexFinite = {};
    triangleCount_ = triangles.size() / 3;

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

        if (triangleCount_ > 0) {
            // One triangle geometry holds every instance: flattening costs memory only for
            // instanced meshes and gives the builder a single, well-balanced BVH.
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
                                               3 * sizeof(uint32_t), triangleCount_);
            check("allocate the geometry buffers");
            if (!vb || !ib) throw std::runtime_error("Embree failed to allocate geometry buffers.");
            std::memcpy(vb, vertices.data(), vertices.size() * sizeof(glm::vec3));
            std::memcpy(ib, triangles.data(), triangles.size() * sizeof(uint32_t));
            vertices = {};
            triangles = {};
            rtcCommitGeometry(geom);
            rtcAttachGeometry(scene_, geom);
            check("build the triangle geometry");
        }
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
    }
    return *this;
}

void EmbreeScene::release() noexcept {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
    scene_ = nullptr;
    device_ = nullptr;
}

double EmbreeScene::radius() const { return glm::length(boundsMax_ - boundsMin_) * 0.5; }

bool EmbreeScene::occluded(const glm::dvec3& origin, const glm::dvec3& dir) const {
    if (!scene_) return false;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    const glm::vec3 o(origin - base_);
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
    ray.tfar = std::numeric_limits<float>::infinity();
    ray.mask = ~0u;
    ray.id = 0;
    ray.flags = 0;
    rtcOccluded1(scene_, &context, &ray);
    // Embree signals a hit by setting tfar to -inf.
    return ray.tfar < 0.0f;
}

// -----------------------------------------------------------------------------------------
// Dump files
// -----------------------------------------------------------------------------------------

DumpData readDump(const std::filesystem::path& dir) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) {
        throw std::runtime_error(dir.string() + ": the dump directory does not exist.");
    }
    const auto positionPath = dir / "position.pfm";
    const auto normalPath = dir / "normal.pfm";
    const auto shadowPath = dir / "shadow.png";
    for (const auto& p : {positionPath, normalPath, shadowPath}) {
        if (!std::filesystem::is_regular_file(p, ec)) {
            throw std::runtime_error(p.string() + ": the file is missing from the dump.");
        }
    }
    // readPfm/readPng already throw "PATH: reason".
    const voltex::ImageRgb32f position = voltex::readPfm(positionPath);
    const voltex::ImageRgb32f normal = voltex::readPfm(normalPath);
    voltex::Image8 shadow = voltex::readPng(shadowPath);

    auto size = [](uint32_t w, uint32_t h) {
        return std::to_string(w) + "x" + std::to_string(h);
    };
    if (position.width == 0 || position.height == 0) {
        throw std::runtime_error(positionPath.string() + ": the image is empty.");
    }
    if (position.pixels.size() != size_t(position.width) * position.height ||
        normal.pixels.size() != size_t(normal.width) * normal.height) {
        throw std::runtime_error(dir.string() + ": a PFM's pixel count does not match its size.");
    }
    if (normal.width != position.width || normal.height != position.height) {
        throw std::runtime_error(normalPath.string() + ": the image is " +
                                 size(normal.width, normal.height) + " but position.pfm is " +
                                 size(position.width, position.height) + ".");
    }
    if (shadow.width != position.width || shadow.height != position.height) {
        throw std::runtime_error(shadowPath.string() + ": the image is " +
                                 size(shadow.width, shadow.height) + " but position.pfm is " +
                                 size(position.width, position.height) + ".");
    }
    if (shadow.channels == 0 ||
        shadow.pixels.size() != size_t(shadow.width) * shadow.height * shadow.channels) {
        throw std::runtime_error(shadowPath.string() +
                                 ": the pixel data does not match the image size.");
    }
    if (shadow.channels != 1) {
        // A grey PNG saved as RGB(A) carries the value in every colour channel.
        voltex::Image8 grey;
        grey.width = shadow.width;
        grey.height = shadow.height;
        grey.channels = 1;
        grey.pixels.resize(size_t(shadow.width) * shadow.height);
        for (size_t i = 0; i < grey.pixels.size(); ++i) {
            grey.pixels[i] = shadow.pixels[i * shadow.channels];
        }
        shadow = std::move(grey);
    }

    DumpData dump;
    dump.width = position.width;
    dump.height = position.height;
    dump.position = position.pixels;
    dump.normal = normal.pixels;
    dump.shadow = std::move(shadow);
    return dump;
}

// -----------------------------------------------------------------------------------------
// info.json
// -----------------------------------------------------------------------------------------

namespace {

using Json = nlohmann::ordered_json;

[[noreturn]] void badField(const std::string& source, const char* key, const char* expected) {
    throw std::runtime_error(source + ": \"" + key + "\" is not " + expected + ".");
}

// The field, or nullptr where it is absent or null.
const Json* field(const Json& root, const char* key) {
    const auto it = root.find(key);
    return it == root.end() || it->is_null() ? nullptr : &*it;
}

std::optional<glm::dvec3> readVec3(const Json& root, const char* key, const std::string& source) {
    const Json* f = field(root, key);
    if (!f) return std::nullopt;
    if (!f->is_array() || f->size() != 3) badField(source, key, "an array of 3 numbers");
    glm::dvec3 out;
    for (int i = 0; i < 3; ++i) {
        if (!(*f)[size_t(i)].is_number()) badField(source, key, "an array of 3 numbers");
        out[i] = (*f)[size_t(i)].get<double>();
    }
    return out;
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
    info.animation = readString("animation");
    info.up = readString("up");
    if (info.up && *info.up != "y" && *info.up != "z") badField(source, "up", "\"y\" or \"z\"");
    if (const Json* f = field(root, "ignore_required")) {
        if (!f->is_boolean()) badField(source, "ignore_required", "true or false");
        info.ignoreRequired = f->get<bool>();
    }
    if (const Json* f = field(root, "time")) {
        if (!f->is_number()) badField(source, "time", "a number");
        info.time = f->get<double>();
    }
    if (const Json* f = field(root, "scale")) {
        if (!f->is_number()) badField(source, "scale", "a number");
        info.scale = f->get<double>();
    }
    return info;
}

DumpInfo readDumpInfo(const std::filesystem::path& dir) {
    const auto path = dir / "info.json";
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path.string() + ": the file cannot be opened.");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw std::runtime_error(path.string() + ": the file cannot be read.");
    return parseDumpInfo(text.str(), path.string());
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

    // Rows are handed out in small chunks from an atomic counter so the threads stay busy
    // however unevenly the geometry is spread over the image.
    const unsigned threadCount = std::max(1u, std::thread::hardware_concurrency());
    constexpr uint32_t kRowsPerChunk = 8;
    std::atomic<uint32_t> nextRow{0};
    auto worker = [&] {
        for (;;) {
            const uint32_t y0 = nextRow.fetch_add(kRowsPerChunk);
            if (y0 >= dump.height) return;
            const uint32_t y1 = std::min(dump.height, y0 + kRowsPerChunk);
            for (size_t i = size_t(y0) * dump.width; i < size_t(y1) * dump.width; ++i) {
                mask.values[i] = shade(i);
            }
        }
    };
    {
        std::vector<std::jthread> threads;
        threads.reserve(threadCount - 1);
        for (unsigned t = 1; t < threadCount; ++t) threads.emplace_back(worker);
        worker();
    }  // join every worker before mask can be moved out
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
