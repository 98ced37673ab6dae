// Scene description shared by the loaders, the renderer and the CPU reference.
//
// A Scene is plain CPU data: meshes (one per glTF primitive / OBJ shape), materials,
// RGBA8 textures, instances with 4x4 world transforms, a camera and a directional light.
// Everything is in world units of the source file; nothing here touches Vulkan.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_precision.hpp>

namespace voltex {

// A loader or generator failure the user can act on. what() is one sentence that names the
// file and the reason, e.g. "scene.gltf: accessor 3 reads past the end of buffer 0".
class SceneError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Vertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec2 uv;
};
static_assert(sizeof(Vertex) == 32, "Vertex is uploaded as-is to the GPU");

// The per-vertex attributes only surface shading reads (normal mapping, a second UV set,
// vertex colours), kept out of Vertex so that what the acceleration-structure builds, the
// skinning pass and the depth-only passes stream stays 32 bytes. A mesh either has none
// (Mesh::attributes empty: the defaults below for every vertex) or one per vertex.
struct VertexAttributes {
    // xyz: object-space tangent (unit, orthogonal to the normal); w: +1 or -1, the bitangent's
    // sign (bitangent = cross(normal, tangent.xyz) * w), as glTF's TANGENT.
    glm::vec4 tangent{1.0f, 0.0f, 0.0f, 1.0f};
    glm::vec2 uv1{0.0f};                 // TEXCOORD_1
    glm::u16vec4 color{65535};           // COLOR_0: linear RGBA, unorm16
};
static_assert(sizeof(VertexAttributes) == 32, "VertexAttributes is uploaded as-is to the GPU");

// How a mesh deforms (glTF skins and morph targets). Empty = rigid.
struct MeshDeformation {
    std::vector<glm::u16vec4> joints;  // per vertex: indices into the instance's Skin::joints
    std::vector<glm::vec4> weights;    // per vertex, summing to 1
    // Morph targets: per target, per vertex deltas (normals and tangents may be absent: empty).
    // Tangent deltas move VertexAttributes::tangent's xyz (glTF: w is not morphed).
    std::vector<std::vector<glm::vec3>> targetPositions;
    std::vector<std::vector<glm::vec3>> targetNormals;
    std::vector<std::vector<glm::vec3>> targetTangents;
    std::vector<float> defaultWeights;  // the mesh's "weights", one per target
    bool skinned() const { return !joints.empty(); }
    bool morphed() const { return !targetPositions.empty(); }
    bool deforms() const { return skinned() || morphed(); }
};

struct Mesh {
    std::string name;
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;  // triangle list, counter-clockwise front faces
    uint32_t material = 0;          // index into Scene::materials
    MeshDeformation deformation;
    // Empty, or one per vertex. Loaders fill it when the file has tangents, TEXCOORD_1 or
    // COLOR_0, and generate tangents (generateTangents, mesh_util.h) where a normal-mapped
    // material needs them and the file has none.
    std::vector<VertexAttributes> attributes;
    bool hasTangents = false;  // attributes hold real tangents (from the file or generated)
    bool hasColors = false;    // attributes hold COLOR_0 (else every colour is white)
};

// How texels are decoded: colour textures (base colour, emissive) are sRGB-encoded, data
// textures (metallic-roughness, normal, occlusion) are linear. A file image used both ways
// becomes two Textures.
enum class ColorSpace : uint8_t { Srgb, Linear };

struct Texture {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<uint8_t> rgba;  // width*height*4 bytes
    ColorSpace colorSpace = ColorSpace::Srgb;
};

// A glTF sampler. The GPU generates a full mip chain for every texture; `mipmaps` false
// (a minFilter of NEAREST or LINEAR) samples only level 0.
enum class TextureFilter : uint8_t { Nearest, Linear };
enum class TextureWrap : uint8_t { Repeat, ClampToEdge, MirroredRepeat };
struct SamplerDesc {
    TextureFilter magFilter = TextureFilter::Linear;
    TextureFilter minFilter = TextureFilter::Linear;
    TextureFilter mipFilter = TextureFilter::Linear;
    bool mipmaps = true;
    TextureWrap wrapS = TextureWrap::Repeat;
    TextureWrap wrapT = TextureWrap::Repeat;
    bool operator==(const SamplerDesc&) const = default;
};

// KHR_texture_transform: uv' = T * R * S * uv (scale, then rotation, then offset), as the
// extension defines it. A positive rotation turns the UVs counter-clockwise as seen in UV space
// with v pointing down (the image rotates clockwise on the surface); see matrix().
struct TextureTransform {
    glm::vec2 offset{0.0f};
    float rotation = 0.0f;
    glm::vec2 scale{1.0f};
    bool identity() const { return offset == glm::vec2(0.0f) && rotation == 0.0f && scale == glm::vec2(1.0f); }
    // The 3x3 affine matrix (column-major, as GLSL) that takes (u, v, 1) to the sampled uv.
    glm::mat3 matrix() const;
};

// One texture slot of a material.
struct TextureRef {
    int32_t texture = -1;  // index into Scene::textures, -1 = none
    uint32_t texCoord = 0;  // 0 (Vertex::uv) or 1 (VertexAttributes::uv1)
    TextureTransform transform;
    SamplerDesc sampler;
    bool valid() const { return texture >= 0; }
};

enum class AlphaMode : uint8_t { Opaque, Mask, Blend };

// glTF 2.0 metallic-roughness, complete. Factors multiply their textures, as in glTF.
struct Material {
    std::string name;
    glm::vec4 baseColorFactor{1.0f};  // linear RGBA
    TextureRef baseColorTexture;      // sRGB; rgb colour, a alpha
    float metallic = 0.0f;
    float roughness = 0.5f;
    TextureRef metallicRoughnessTexture;  // linear; g roughness, b metallic
    TextureRef normalTexture;             // linear; tangent-space normal
    float normalScale = 1.0f;
    TextureRef occlusionTexture;          // linear; r
    float occlusionStrength = 1.0f;
    glm::vec3 emissiveFactor{0.0f};       // linear
    TextureRef emissiveTexture;           // sRGB
    float emissiveStrength = 1.0f;        // KHR_materials_emissive_strength
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;             // Mask: alpha below it is not there (surface or shadow)
    // Back faces are drawn (their normals flipped). glTF's default is single-sided, so its
    // loader sets this from the file; OBJ and built-in content is drawn from both sides.
    bool doubleSided = true;
    // Whether shadow rays must test this material's alpha (any-hit / candidate loop): Mask,
    // and Blend (shadows by thresholded coverage, alpha < 0.5 lets light through).
    bool alphaTested() const { return alphaMode != AlphaMode::Opaque; }
    // The alpha below which a shadow ray passes: alphaCutoff for Mask, 0.5 for Blend.
    float shadowAlphaCutoff() const { return alphaMode == AlphaMode::Mask ? alphaCutoff : 0.5f; }
};

struct Instance {
    uint32_t mesh = 0;               // index into Scene::meshes
    glm::mat4 transform{1.0f};       // object -> world
    int32_t node = -1;               // index into Scene::nodes (animated scenes), -1 = fixed
    int32_t skin = -1;               // index into Scene::skins: vertices are skinned to world space
    // Where the instance sits within its node (EXT_mesh_gpu_instancing: one of the node's
    // instances), applied after the node's world transform when a Pose moves it.
    glm::mat4 nodeOffset{1.0f};
};

// The node hierarchy, kept where a file animates (glTF). Parents come before their children,
// so one pass in order computes every world transform. A node the file lists under two parents
// appears once per place (the hierarchy is expanded like the instances).
struct Node {
    int32_t parent = -1;     // index into Scene::nodes
    uint32_t source = 0;     // the file's node index (what animation channels and skins name)
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 scale{1.0f};
    std::optional<glm::mat4> matrix;  // a node given as a matrix (not animatable in glTF)
    glm::mat4 local() const;
};

struct Skin {
    std::vector<uint32_t> joints;         // indices into Scene::nodes
    std::vector<glm::mat4> inverseBind;   // one per joint
};

enum class AnimationPath { Translation, Rotation, Scale, Weights };
enum class Interpolation { Linear, Step, CubicSpline };

struct AnimationSampler {
    std::vector<float> times;   // seconds, strictly increasing
    std::vector<float> values;  // per key: components floats (x3 with CUBICSPLINE tangents)
    uint32_t components = 0;    // 3 (T, S), 4 (R), or the target count (weights)
    Interpolation interpolation = Interpolation::Linear;
};

struct AnimationChannel {
    uint32_t sourceNode = 0;  // the file's node index (every Scene::Node with that source)
    AnimationPath path = AnimationPath::Translation;
    uint32_t sampler = 0;
};

struct Animation {
    std::string name;
    std::vector<AnimationSampler> samplers;
    std::vector<AnimationChannel> channels;
    float duration = 0.0f;  // the last key time
};

enum class Projection { Perspective, Orthographic };

struct Camera {
    glm::vec3 eye{0.0f, 2.0f, 5.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};  // a hint: any vector, even one parallel to the view (view())
    Projection projection = Projection::Perspective;
    float yfov = glm::radians(50.0f);  // perspective: vertical field of view, radians
    // Orthographic: half the view's width and height in world units (glTF's xmag, ymag). The
    // height is kept and the width follows the image's aspect, as yfov does for perspective.
    float xmag = 1.0f, ymag = 1.0f;
    // The file's own clip planes (glTF znear / zfar), 0 where it gives none: the depth range is
    // fitted to the scene (clipRange()) and then kept inside these, so geometry the file's
    // camera clips is clipped here too.
    float znear = 0.0f, zfar = 0.0f;
    // The file's aspect ratio (glTF aspectRatio, or an orthographic xmag / ymag), 0 where it
    // gives none. The image's own aspect frames the view (the height is kept); the demo warns
    // where the two differ (cameraWarnings()).
    float aspectRatio = 0.0f;

    // World -> view (right-handed, looking down -Z). When `up` is parallel to the view
    // direction (a camera looking straight down or up) another up is chosen, so the view is
    // never degenerate: the one the camera would have had just short of vertical.
    glm::mat4 view() const;
    // View -> Vulkan clip space (depth 0..1, y down) for an image of `aspect` = width / height.
    glm::mat4 projectionMatrix(float aspect, float znear, float zfar) const;
    // This camera turned by `degrees` about the vertical (world +Y) through its target: the
    // demo's and the soft bench's --orbit.
    Camera orbited(float degrees) const;
};


// The sun. intensity is its illuminance in lux on a surface facing it, as KHR_lights_punctual
// specifies (docs/images.md: photometric units and exposure); intensity 0 means the scene has
// no sun (a glTF that brings only point and spot lights).
struct DirectionalLight {
    // The direction light TRAVELS (sun -> scene). The default sun (files without one) stands
    // about 50 degrees high to the left of fitCameraToBounds' camera, so a model's shadow
    // falls to its right onto the ground in view (docs/images.md).
    glm::vec3 direction{1.0f, -1.3f, -0.35f};
    glm::vec3 color{1.0f};
    // A clear-sky noon sun is about 100 000 lux; with the default sky (shaders/sky.glsl, about
    // 17 000 lux on the ground) a white surface's shadow is about 1/6 of its sunlit value.
    static constexpr float kDefaultIlluminanceLux = 100000.0f;
    float intensity = kDefaultIlluminanceLux;
    // Full apex angle of the sun's cone of directions, radians (the real sun: 0.53 degrees).
    // 0 = a point at infinity: hard shadows, traced by the spec's one-ray mask.
    float angularDiameter = kSunAngularDiameter;
    bool enabled() const { return intensity > 0.0f; }
    static constexpr float kSunAngularDiameter = 0.53f * 3.14159265358979f / 180.0f;
    // The widest sun a file's extras or --sun-angle may ask for, in degrees: far past the real
    // sun's, yet a cone narrow enough that one sun still reads as a direction.
    static constexpr float kMaxAngularDiameterDegrees = 20.0f;
};

// A KHR_lights_punctual point or spot light, given a size (glTF has none: the light's
// extras "radius", or --light-radius) so that it casts soft shadows: a sphere of `radius`
// metres; 0 = a point, hard shadows.
enum class LocalLightType { Point, Spot };
struct LocalLight {
    LocalLightType type = LocalLightType::Point;
    glm::vec3 position{0.0f};            // world
    glm::vec3 direction{0.0f, -1.0f, 0.0f};  // spot: the axis, the direction light travels (unit)
    glm::vec3 color{1.0f};               // linear
    float intensity = 1.0f;              // candela (lm/sr), as the extension specifies
    float range = 0.0f;                  // 0 = infinite (inverse square only)
    float radius = 0.0f;                 // sphere light radius, world units
    float innerConeAngle = 0.0f;         // spot, radians, 0 <= inner < outer <= pi/2
    float outerConeAngle = 3.14159265358979f / 4.0f;
    int32_t node = -1;                   // Scene::nodes index it hangs on (animated), -1 = fixed
    std::string name;
};

struct Bounds {
    glm::vec3 min{std::numeric_limits<float>::max()};
    glm::vec3 max{-std::numeric_limits<float>::max()};
    bool empty() const { return min.x > max.x; }
    glm::vec3 center() const { return (min + max) * 0.5f; }
    glm::vec3 extent() const { return max - min; }
    float radius() const { return glm::length(max - min) * 0.5f; }
    void grow(const glm::vec3& p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
};

// The depth range of a view of a scene within `sceneBounds`: fitted to them, so that depth
// precision goes where the scene is, then narrowed to the camera's own clip planes where it
// has them (never empty: a range the planes leave empty clips everything).
struct ClipRange {
    float znear, zfar;
};
ClipRange clipRange(const Camera& camera, const Bounds& sceneBounds);
// What an image of width x height through the file's camera does not show as the file would:
// an aspect ratio other than the image's (the view keeps its height), and the file's far plane
// cutting into the scene's bounds (it clips, as the file asks). Warnings for the demo.
std::vector<std::string> cameraWarnings(const Camera& camera, const Bounds& sceneBounds, uint32_t width,
                                        uint32_t height);

// The box of `vertices` (object space).
Bounds vertexBounds(const std::vector<Vertex>& vertices);
// Grows `b` by `vertices` under `transform`, as Scene::bounds() does for an instance: from
// the corners of their box `local` (vertexBounds) when the transform only scales and
// translates, else vertex by vertex.
void growTransformed(Bounds& b, const std::vector<Vertex>& vertices, const Bounds& local, const glm::mat4& transform);

struct Scene {
    std::string name;
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Instance> instances;
    Camera camera;
    DirectionalLight light;
    // Point and spot lights, shadowed like the sun. A light on a node moves with it (Pose).
    std::vector<LocalLight> localLights;
    bool hasCamera = false;  // the file provided a camera (else one is fitted to the bounds)
    // The file provided its lights (a directional light, or point/spot lights only, in which
    // case light.intensity is 0: no sun); otherwise the default sun is used.
    bool hasLight = false;
    // Animation (empty for static scenes): see scene/animation.h.
    std::vector<Node> nodes;
    std::vector<Skin> skins;
    std::vector<Animation> animations;
    int32_t lightNode = -1;   // node the directional light hangs on (its -Z is the direction)
    glm::mat4 rootTransform{1.0f};  // applied above the root nodes (transformScene's --scale)

    // World-space bounds of all instanced geometry.
    Bounds bounds() const;
    size_t triangleCount() const;  // over instances
    // The longest side of any texture (0 when there is none). Loaders cap it at
    // kMaxImageDimension (image_io.h); the renderer must compare it against the device's
    // VkPhysicalDeviceLimits::maxImageDimension2D, which the CPU side cannot know.
    uint32_t maxTextureDimension() const;
};

// What a scene file may make the loaders build. A file states its sizes in headers and counts
// long before the data that backs them, so every count is checked against these before it is
// allocated or expanded; a refusal is a SceneError naming the file and the limit. The defaults
// are far above real assets yet keep the CPU copy of a scene within a few GiB.
struct LoadLimits {
    uint64_t maxTriangles = uint64_t(1) << 28;     // over all instances (what is drawn)
    uint64_t maxVertices = uint64_t(1) << 26;      // over all meshes (32 bytes each: 2 GiB)
    uint64_t maxInstances = uint64_t(1) << 20;     // after the node hierarchy is expanded
    uint64_t maxTextureBytes = uint64_t(2) << 30;  // decoded RGBA8 over all textures
    uint32_t maxTextureDimension = 16384;          // texels per side (kMaxImageDimension)
    // Point and spot lights after the hierarchy is expanded (one per node visit that names one).
    uint64_t maxLocalLights = uint64_t(1) << 16;
    // A glTF extension in extensionsRequired that Voltex ignores (one that changes how the
    // file looks) refuses the file unless this is set; then it is drawn without it, warned.
    bool ignoreRequiredExtensions = false;
};

// Loads .gltf, .glb or .obj by extension. Throws SceneError with one clear sentence.
// Warnings (the file is usable but not as written) go to std::cerr as
// "warning: PATH: message", one line each.
Scene loadSceneFile(const std::filesystem::path& path, const LoadLimits& limits = {});
Scene loadGltf(const std::filesystem::path& path, const LoadLimits& limits = {});
Scene loadObj(const std::filesystem::path& path, const LoadLimits& limits = {});

// Built-in scenes generated in code (no files). Names: "default", "instances", "terrain",
// "thin", "contact" (a box on a floor: contact hardening), "room" (10 point and spot lights,
// no sun), "room32" (the room under 32 local lights). Throws SceneError for an unknown name.
Scene makeBuiltinScene(const std::string& name);
std::vector<std::string> builtinSceneNames();

// "builtin:NAME" or a file path.
Scene loadScene(const std::string& spec, const LoadLimits& limits = {});

// Applies world = T * world to every instance, the camera and the root of the node hierarchy
// (light direction is unchanged because a uniform scale plus translation keeps directions).
void transformScene(Scene& scene, float scale, const glm::vec3& translate);
// What --scale, --translate and --camera accept (and a dump's info.json): the suite's
// extremes (a 1:100 diorama, a city 100 times over 20 km out) with room to spare. Beyond them
// a float scene renders as noise (a scale of 1e30 drew one colour) or not at all.
inline constexpr float kMinSceneScale = 1e-4f, kMaxSceneScale = 1e4f;
inline constexpr float kMaxSceneCoordinate = 1e7f;  // any component of a translation or camera
// What --time accepts, to its last frame, and a dump's "time": seconds into an animation.
inline constexpr double kMaxAnimationTime = 1e9;

// Rotates a Z-up scene (CAD, 3D scans, Blender exports without +Y up) so that its +Z becomes
// the renderer's +Y: instances, the node hierarchy's root, the file's camera and the file's
// lights. What the file did not provide (the default sun, a fitted camera) stays as it is.
void rotateZUpToYUp(Scene& scene);

// When the scene has no camera, places one that frames the bounds from the front-above. It is
// a perspective camera with the scene camera's yfov. An animated scene is framed over the
// whole of `animation` (the one that will play: a file's first unless --animation picks
// another; -1 frames the rest pose).
void fitCameraToBounds(Scene& scene, int animation = 0);

}  // namespace voltex
