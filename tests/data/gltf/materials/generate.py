#!/usr/bin/env python3
"""Writes one small glTF per material feature into this folder (issue 11), and an OBJ + MTL pair.

Each file is a few 1x1 quads facing +Z in the XY plane (or a box), a camera on +Z looking at
them and a directional light from the upper right front, so that what a correct render looks
like is obvious (README.md says it per file). Buffers and PNG images are embedded (base64 data
URIs; PNGs written here with zlib), so every file stands alone. The unit tests
(tests/unit/test_materials.cpp) check that the loaders read every field; the golden-image tests
render them. Run from anywhere: python3 tests/data/gltf/materials/generate.py; commit the output.
"""
import base64
import json
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
FLOAT, UBYTE, USHORT, UINT = 5126, 5121, 5123, 5125


def png(width, height, rgba):
    """An 8-bit RGBA PNG; rgba(x, y) gives the texel (0-255 each), y = 0 the top row."""
    raw = b""
    for y in range(height):
        raw += b"\0" + b"".join(bytes(rgba(x, y)) for x in range(width))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def quat_looking(direction):
    """The rotation (x, y, z, w) that turns -Z into `direction` (unit), for lights."""
    d = [c / math.sqrt(sum(v * v for v in direction)) for c in direction]
    # axis = cross(-Z, d), angle = acos(dot(-Z, d))
    axis = (d[1], -d[0], 0.0)  # cross((0,0,-1), d) = (0*dz - (-1)*dy, (-1)*dx - 0*dz, 0)
    dot = -d[2]
    length = math.sqrt(axis[0] ** 2 + axis[1] ** 2)
    if length < 1e-9:
        return [0, 0, 0, 1] if dot > 0 else [1, 0, 0, 0]
    angle = math.acos(max(-1.0, min(1.0, dot)))
    s = math.sin(angle / 2) / length
    return [axis[0] * s, axis[1] * s, 0.0, math.cos(angle / 2)]


class Doc:
    """A glTF document under construction with one embedded buffer."""

    def __init__(self, camera_distance=3.2, yfov=0.7, light=(-0.35, -0.45, -1.0)):
        self.blob = b""
        self.g = {"asset": {"version": "2.0", "generator": "tests/data/gltf/materials/generate.py"},
                  "scene": 0, "scenes": [{"nodes": []}], "nodes": [], "meshes": [], "materials": [],
                  "accessors": [], "bufferViews": [], "buffers": []}
        self.g["cameras"] = [{"type": "perspective",
                              "perspective": {"yfov": yfov, "aspectRatio": 16 / 9, "znear": 0.05, "zfar": 100}}]
        self.add_node({"name": "camera", "camera": 0, "translation": [0, 0, camera_distance]})
        self.g["extensionsUsed"] = ["KHR_lights_punctual"]
        self.g["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "directional", "intensity": 100000}]}}
        self.add_node({"name": "sun", "rotation": quat_looking(light),
                       "extensions": {"KHR_lights_punctual": {"light": 0}}})

    def use(self, extension):
        if extension not in self.g["extensionsUsed"]:
            self.g["extensionsUsed"].append(extension)

    def add_node(self, node):
        self.g["nodes"].append(node)
        self.g["scenes"][0]["nodes"].append(len(self.g["nodes"]) - 1)

    def view(self, data):
        self.blob += b"\0" * (-len(self.blob) % 4)
        self.g["bufferViews"].append({"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data)})
        self.blob += data
        return len(self.g["bufferViews"]) - 1

    def accessor(self, values, component, type_, normalized=False, minmax=False):
        n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[type_]
        fmt = {FLOAT: "f", UBYTE: "B", USHORT: "H", UINT: "I"}[component]
        flat = [v for e in values for v in (e if isinstance(e, (list, tuple)) else [e])]
        acc = {"bufferView": self.view(struct.pack("<%d%s" % (len(flat), fmt), *flat)),
               "componentType": component, "count": len(flat) // n, "type": type_}
        if normalized:
            acc["normalized"] = True
        if minmax:
            acc["min"] = [min(flat[i::n]) for i in range(n)]
            acc["max"] = [max(flat[i::n]) for i in range(n)]
        self.g["accessors"].append(acc)
        return len(self.g["accessors"]) - 1

    def image(self, data, as_uri=False):
        self.g.setdefault("images", [])
        if as_uri:
            self.g["images"].append({"uri": "data:image/png;base64," + base64.b64encode(data).decode()})
        else:
            self.g["images"].append({"bufferView": self.view(data), "mimeType": "image/png"})
        return len(self.g["images"]) - 1

    def texture(self, image, sampler=None):
        self.g.setdefault("textures", [])
        t = {"source": image}
        if sampler is not None:
            self.g.setdefault("samplers", []).append(sampler)
            t["sampler"] = len(self.g["samplers"]) - 1
        self.g["textures"].append(t)
        return len(self.g["textures"]) - 1

    def material(self, m):
        self.g["materials"].append(m)
        return len(self.g["materials"]) - 1

    def quad(self, name, material, center=(0, 0, 0), size=1.0, uv=None, uv1=None, colors=None,
             tangents=None, facing_away=False, extra=None):
        """A quad at `center` facing +Z (or -Z when facing_away: wound the other way, normal -Z).
        Corners: top-left, top-right, bottom-right, bottom-left; uv per corner (default glTF's
        (0,0) at the top-left)."""
        cx, cy, cz = center
        h = size / 2
        pos = [(cx - h, cy + h, cz), (cx + h, cy + h, cz), (cx + h, cy - h, cz), (cx - h, cy - h, cz)]
        nz = -1.0 if facing_away else 1.0
        attributes = {"POSITION": self.accessor(pos, FLOAT, "VEC3", minmax=True),
                      "NORMAL": self.accessor([(0, 0, nz)] * 4, FLOAT, "VEC3")}
        uv = [(0, 0), (1, 0), (1, 1), (0, 1)] if uv is None else uv
        if uv is not False:
            attributes["TEXCOORD_0"] = self.accessor(uv, FLOAT, "VEC2")
        if uv1 is not None:
            attributes["TEXCOORD_1"] = self.accessor(uv1, FLOAT, "VEC2")
        if tangents is not None:
            attributes["TANGENT"] = self.accessor(tangents, FLOAT, "VEC4")
        if colors is not None:
            attributes[colors[0]] = self.accessor(*colors[1:])
        if extra:
            attributes.update(extra)
        # Counter-clockwise seen from +Z: TL, BL, BR and TL, BR, TR.
        tris = [0, 3, 2, 0, 2, 1]
        if facing_away:
            tris = [0, 2, 3, 0, 1, 2]
        prim = {"attributes": attributes, "indices": self.accessor(tris, USHORT, "SCALAR"), "material": material}
        self.g["meshes"].append({"name": name, "primitives": [prim]})
        self.add_node({"name": name, "mesh": len(self.g["meshes"]) - 1})
        return prim

    def write(self, name):
        self.g["buffers"] = [{"byteLength": len(self.blob),
                              "uri": "data:application/octet-stream;base64," + base64.b64encode(self.blob).decode()}]
        if not self.g.get("materials"):
            del self.g["materials"]
        with open(os.path.join(HERE, name), "w") as f:
            json.dump(self.g, f, indent=1)
            f.write("\n")
        print("wrote", name)


def grid(columns, rows, spacing=1.25):
    """Quad centres of a columns x rows grid, left to right, top to bottom."""
    return [((c - (columns - 1) / 2) * spacing, ((rows - 1) / 2 - r) * spacing, 0)
            for r in range(rows) for c in range(columns)]


# ---- images ------------------------------------------------------------------------------------

def quadrants(size=4):
    """Top-left red, top-right green, bottom-left blue, bottom-right white."""
    def texel(x, y):
        left, top = x < size // 2, y < size // 2
        return {(True, True): (255, 0, 0, 255), (False, True): (0, 255, 0, 255),
                (True, False): (0, 0, 255, 255), (False, False): (255, 255, 255, 255)}[(left, top)]
    return png(size, size, texel)


def dome_normals(size=32, cells=2):
    """cells x cells round bumps (domes), as a tangent-space normal map (+X right, +Y up)."""
    cell = size / cells

    def texel(x, y):
        u = ((x + 0.5) % cell) / cell * 2 - 1          # -1 .. 1 across a cell, to the right
        v = 1 - ((y + 0.5) % cell) / cell * 2          # -1 .. 1, up
        r2 = u * u + v * v
        n = (0.0, 0.0, 1.0)
        if r2 < 0.8 * 0.8:
            # a sphere cap: the normal leans away from the dome's centre
            k = 0.9
            n = (u * k, v * k, math.sqrt(max(0.0, 1 - (u * k) ** 2 - (v * k) ** 2)))
        return tuple(int(round((c * 0.5 + 0.5) * 255)) for c in n) + (255,)
    return png(size, size, texel)


# ---- the files ---------------------------------------------------------------------------------

def normal_maps():
    tangent = [(1, 0, 0, 1)] * 4
    for name, tangents in (("normal_map_tangents.gltf", tangent), ("normal_map_generated.gltf", None)):
        d = Doc()
        tex = d.texture(d.image(dome_normals()))
        mat = d.material({"name": "domes", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1],
                                                                    "metallicFactor": 0, "roughnessFactor": 0.5},
                          "normalTexture": {"index": tex, "scale": 1.0}})
        d.quad("domes", mat, size=2.0, tangents=tangents)
        d.write(name)
    # Mirrored UVs: the right half's u runs right to left, so its tangents have w = -1 and the
    # middle column of vertices, shared by both halves, must be split.
    d = Doc()
    tex = d.texture(d.image(dome_normals(32, 2)))
    mat = d.material({"name": "mirrored domes", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1],
                                                                         "metallicFactor": 0},
                      "normalTexture": {"index": tex}})
    pos = [(-1, 0.5, 0), (0, 0.5, 0), (1, 0.5, 0), (-1, -0.5, 0), (0, -0.5, 0), (1, -0.5, 0)]
    uv = [(0, 0), (1, 0), (0, 0), (0, 1), (1, 1), (0, 1)]
    prim = {"attributes": {"POSITION": d.accessor(pos, FLOAT, "VEC3", minmax=True),
                           "NORMAL": d.accessor([(0, 0, 1)] * 6, FLOAT, "VEC3"),
                           "TEXCOORD_0": d.accessor(uv, FLOAT, "VEC2")},
            "indices": d.accessor([0, 3, 4, 0, 4, 1, 1, 4, 5, 1, 5, 2], USHORT, "SCALAR"), "material": mat}
    d.g["meshes"].append({"name": "mirrored", "primitives": [prim]})
    d.add_node({"name": "mirrored", "mesh": 0})
    d.write("normal_map_mirrored.gltf")


def normal_maps_transformed():
    """Normal maps whose tangent frame is not the file's uv: a rotated normal texture, and a
    morph target that turns the tangents."""
    # KHR_texture_transform rotation pi/2 on the domes' normal map: left plate with TANGENT
    # (1, 0, 0, 1) from the file (re-expressed for the rotation on load), right plate without
    # (generated in the rotated uv). Both must look like normal_map_tangents.gltf's domes.
    d = Doc(camera_distance=4.2)
    d.use("KHR_texture_transform")
    tex = d.texture(d.image(dome_normals()))
    mat = d.material({"name": "rotated domes", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1],
                                                                        "metallicFactor": 0, "roughnessFactor": 0.5},
                      "normalTexture": {"index": tex,
                                        "extensions": {"KHR_texture_transform": {"rotation": math.pi / 2}}}})
    d.quad("file tangents", mat, center=(-1.15, 0, 0), size=2.0, tangents=[(1, 0, 0, 1)] * 4)
    d.quad("generated tangents", mat, center=(1.15, 0, 0), size=2.0)
    d.write("normal_map_rotated.gltf")
    # TANGENT (0, -1, 0, 1) (wrong for this uv) and one morph target, weight 1, whose TANGENT
    # deltas (1, 1, 0) turn it into (1, 0, 0): right only where the deltas are applied.
    d = Doc()
    tex = d.texture(d.image(dome_normals()))
    mat = d.material({"name": "morphed domes", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1],
                                                                        "metallicFactor": 0, "roughnessFactor": 0.5},
                      "normalTexture": {"index": tex}})
    prim = d.quad("morphed tangents", mat, size=2.0, tangents=[(0, -1, 0, 1)] * 4)
    prim["targets"] = [{"POSITION": d.accessor([(0, 0, 0)] * 4, FLOAT, "VEC3", minmax=True),
                        "TANGENT": d.accessor([(1, 1, 0)] * 4, FLOAT, "VEC3")}]
    d.g["meshes"][-1]["weights"] = [1.0]
    d.write("normal_map_morphed.gltf")


def occlusion():
    d = Doc()
    # Left half dark (0.2), right half white, in the red channel (glTF reads r).
    tex = d.texture(d.image(png(8, 8, lambda x, y: (51 if x < 4 else 255, 0, 0, 255))))
    strong = d.material({"name": "occlusion 1", "pbrMetallicRoughness": {"metallicFactor": 0},
                         "occlusionTexture": {"index": tex, "strength": 1.0}})
    half = d.material({"name": "occlusion 0.5", "pbrMetallicRoughness": {"metallicFactor": 0},
                       "occlusionTexture": {"index": tex, "strength": 0.5}})
    a, b = grid(2, 1)
    d.quad("strength 1", strong, a)
    d.quad("strength 0.5", half, b)
    d.write("occlusion.gltf")


def emissive():
    d = Doc()
    d.use("KHR_materials_emissive_strength")
    stripes = d.texture(d.image(png(8, 8, lambda x, y: (255, 255, 255, 255) if (x // 2) % 2 == 0 else (0, 0, 0, 255))))
    factor = d.material({"name": "orange glow", "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1],
                                                                         "metallicFactor": 0},
                         "emissiveFactor": [1.0, 0.5, 0.0]})
    strong = d.material({"name": "stripes x4", "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1],
                                                                        "metallicFactor": 0},
                         "emissiveFactor": [0.25, 0.5, 1.0], "emissiveTexture": {"index": stripes},
                         "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4.0}}})
    a, b = grid(2, 1)
    d.quad("emissive factor", factor, a)
    d.quad("emissive texture, strength 4", strong, b)
    d.write("emissive.gltf")


def metallic_roughness():
    d = Doc()
    # g = roughness, b = metallic: top-left smooth dielectric, top-right smooth metal,
    # bottom-left rough dielectric, bottom-right rough metal.
    def texel(x, y):
        rough = 255 if y >= 4 else 20
        metal = 255 if x >= 4 else 0
        return (0, rough, metal, 255)
    tex = d.texture(d.image(png(8, 8, texel)), {"magFilter": 9728, "minFilter": 9728})
    mat = d.material({"name": "metal-rough quadrants",
                      "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.6, 0.2, 1], "metallicFactor": 1.0,
                                               "roughnessFactor": 1.0,
                                               "metallicRoughnessTexture": {"index": tex}}})
    d.quad("metallic-roughness", mat, size=2.0)
    d.write("metallic_roughness.gltf")


def texture_transform():
    d = Doc(camera_distance=4.2)
    d.use("KHR_texture_transform")
    nearest_repeat = {"magFilter": 9728, "minFilter": 9728}
    tex = d.texture(d.image(quadrants()), nearest_repeat)

    def mat(name, transform=None, tex_coord=0):
        info = {"index": tex}
        if tex_coord:
            info["texCoord"] = tex_coord
        if transform is not None:
            info["extensions"] = {"KHR_texture_transform": transform}
        return d.material({"name": name, "pbrMetallicRoughness": {"baseColorTexture": info, "metallicFactor": 0}})

    cells = grid(3, 2)
    d.quad("identity", mat("identity"), cells[0])
    d.quad("offset (0.5, 0)", mat("offset", {"offset": [0.5, 0]}), cells[1])
    d.quad("rotation pi/2", mat("rotation", {"rotation": math.pi / 2}), cells[2])
    d.quad("scale 2", mat("scale", {"scale": [2, 2]}), cells[3])
    # The textureInfo says TEXCOORD_0, the extension overrides it with TEXCOORD_1 (flipped
    # vertically); an engine without the override draws the quadrants upright.
    d.quad("texCoord override", mat("texCoord override", {"texCoord": 1}), cells[4],
           uv1=[(0, 1), (1, 1), (1, 0), (0, 0)])
    # All three: offset (0.5, 0.5), rotation pi, scale 0.5: one quadrant, rotated.
    d.quad("all three", mat("all", {"offset": [0.5, 0.5], "rotation": math.pi, "scale": [0.5, 0.5]}), cells[5])
    d.write("texture_transform.gltf")


def texcoord1_only():
    d = Doc()
    tex = d.texture(d.image(quadrants(), as_uri=True), {"magFilter": 9728, "minFilter": 9728})
    mat = d.material({"name": "TEXCOORD_1", "pbrMetallicRoughness": {"baseColorTexture": {"index": tex, "texCoord": 1},
                                                                     "metallicFactor": 0}})
    d.quad("uv1 only", mat, size=2.0, uv=False, uv1=[(0, 0), (1, 0), (1, 1), (0, 1)])
    d.write("texcoord1_only.gltf")


def vertex_colors():
    d = Doc(camera_distance=3.5)
    mat = d.material({"name": "white", "pbrMetallicRoughness": {"metallicFactor": 0}})
    # Corners TL red, TR green, BR blue, BL white.
    rgb = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)]
    a, b, c = grid(3, 1)
    d.quad("float VEC3", mat, a, colors=("COLOR_0", rgb, FLOAT, "VEC3"))
    d.quad("unorm8 VEC4", mat, b, colors=("COLOR_0", [tuple(int(v * 255) for v in col) + (255,) for col in rgb],
                                          UBYTE, "VEC4", True))
    d.quad("unorm16 VEC3", mat, c, colors=("COLOR_0", [tuple(int(v * 65535) for v in col) for col in rgb],
                                           USHORT, "VEC3", True))
    d.write("vertex_colors.gltf")


def samplers():
    d = Doc(camera_distance=3.6)
    # 4x4: a red texel top-left, the rest a grey/white checker: orientation and filtering show.
    def texel(x, y):
        if x == 0 and y == 0:
            return (255, 0, 0, 255)
        return (230, 230, 230, 255) if (x + y) % 2 == 0 else (60, 60, 60, 255)
    image = d.image(png(4, 4, texel))
    wide = [(-0.5, -0.5), (1.5, -0.5), (1.5, 1.5), (-0.5, 1.5)]  # uv -0.5 .. 1.5: twice the texture
    specs = [("repeat linear", {"wrapS": 10497, "wrapT": 10497}, wide),
             ("clamp", {"wrapS": 33071, "wrapT": 33071, "magFilter": 9728, "minFilter": 9728}, wide),
             ("mirrored repeat", {"wrapS": 33648, "wrapT": 33648, "magFilter": 9728, "minFilter": 9728}, wide),
             ("nearest", {"magFilter": 9728, "minFilter": 9984}, None)]
    for (name, sampler, uv), centre in zip(specs, grid(4, 1, 1.2)):
        tex = d.texture(image, sampler)
        m = d.material({"name": name, "pbrMetallicRoughness": {"baseColorTexture": {"index": tex},
                                                               "metallicFactor": 0}})
        d.quad(name, m, centre, uv=uv)
    d.write("samplers.gltf")


def double_sided():
    d = Doc()
    single = d.material({"name": "single-sided", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.2, 0.2, 1],
                                                                          "metallicFactor": 0}})
    double = d.material({"name": "double-sided", "doubleSided": True,
                         "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.9, 0.2, 1], "metallicFactor": 0}})
    a, b = grid(2, 1)
    d.quad("single-sided, back to the camera", single, a, facing_away=True)
    d.quad("double-sided, back to the camera", double, b, facing_away=True)
    d.write("double_sided.gltf")


def alpha(mode):
    d = Doc(light=(-0.5, -0.5, -1.0))
    # Alpha rises left to right, 0 to 1; rgb a warm orange.
    tex = d.texture(d.image(png(16, 4, lambda x, y: (240, 140, 40, int(round(x / 15 * 255))))))
    m = {"name": mode.lower(), "alphaMode": mode,
         "pbrMetallicRoughness": {"baseColorTexture": {"index": tex}, "metallicFactor": 0}}
    if mode == "MASK":
        m["alphaCutoff"] = 0.6
    card = d.material(m)
    wall = d.material({"name": "wall", "pbrMetallicRoughness": {"baseColorFactor": [0.7, 0.7, 0.75, 1],
                                                                "metallicFactor": 0}})
    d.quad("wall", wall, (0, 0, -0.6), size=3.0)
    d.quad("card", card, (0, 0, 0), size=1.6)
    d.write("alpha_%s.gltf" % mode.lower())


def stacked_blend():
    """Ten blended cards one behind another: two more than the transparent pass composites."""
    d = Doc()
    wall = d.material({"name": "wall", "pbrMetallicRoughness": {"baseColorFactor": [0.7, 0.7, 0.75, 1],
                                                                "metallicFactor": 0}})
    d.quad("wall", wall, (0, 0, -0.6), size=3.0)
    for i in range(10):
        card = d.material({"name": "card %d" % i, "alphaMode": "BLEND", "doubleSided": True,
                           "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.5 + 0.04 * i, 0.2, 0.12],
                                                    "metallicFactor": 0}})
        d.quad("card %d" % i, card, (0, 0, 0.05 * i), size=1.2)
    d.write("stacked_blend.gltf")


def obj_pair():
    """cube.obj + cube.mtl: vertex colours, d, map_d, a height-map bump, Ke and map_Ke."""
    # 8x8 images: a grey checker (map_Kd), a circle alpha (map_d, grey), a height ramp (bump)
    # and a yellow square (map_Ke).
    files = {
        "kd.png": png(8, 8, lambda x, y: (200, 200, 200, 255) if (x + y) % 2 == 0 else (120, 120, 120, 255)),
        "alpha.png": png(8, 8, lambda x, y: (255,) * 3 + (255,) if (x - 3.5) ** 2 + (y - 3.5) ** 2 < 9 else (0, 0, 0, 255)),
        "height.png": png(8, 8, lambda x, y: (x * 32,) * 3 + (255,)),
        "ke.png": png(8, 8, lambda x, y: (255, 220, 0, 255) if 2 <= x < 6 and 2 <= y < 6 else (0, 0, 0, 255)),
    }
    for name, data in files.items():
        with open(os.path.join(HERE, name), "wb") as f:
            f.write(data)
    mtl = """# written by generate.py: one material per OBJ feature of issue 11
newmtl glass
Kd 0.6 0.8 1.0
d 0.4

newmtl cutout
Kd 1 1 1
map_Kd kd.png
map_d alpha.png

newmtl bumpy
Kd 0.8 0.8 0.8
map_Bump -bm 10 height.png

newmtl glowing
Kd 0 0 0
Ke 1 0.5 0
map_Ke ke.png

newmtl tr
Kd 1 1 1
Tr 0.25

newmtl colours
Kd 1 1 1
"""
    with open(os.path.join(HERE, "features.mtl"), "w") as f:
        f.write(mtl)
    lines = ["# written by generate.py: six quads in a row, one per material; vertex colours on every v",
             "mtllib features.mtl"]
    names = ["glass", "cutout", "bumpy", "glowing", "tr", "colours"]
    colours = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)]
    for i, _ in enumerate(names):
        x = (i - 2.5) * 1.2
        for (px, py), c in zip([(-0.5, 0.5), (0.5, 0.5), (0.5, -0.5), (-0.5, -0.5)], colours):
            lines.append("v %g %g 0 %g %g %g" % (x + px, py, c[0], c[1], c[2]))
    lines += ["vt 0 1", "vt 1 1", "vt 1 0", "vt 0 0", "vn 0 0 1"]
    for i, name in enumerate(names):
        b = i * 4
        lines += ["o %s" % name, "usemtl %s" % name,
                  "f %d/1/1 %d/4/1 %d/3/1 %d/2/1" % (b + 1, b + 4, b + 3, b + 2)]
    with open(os.path.join(HERE, "features.obj"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("wrote features.obj, features.mtl and", ", ".join(files))


if __name__ == "__main__":
    normal_maps()
    normal_maps_transformed()
    occlusion()
    emissive()
    metallic_roughness()
    texture_transform()
    texcoord1_only()
    vertex_colors()
    samplers()
    double_sided()
    alpha("MASK")
    alpha("BLEND")
    stacked_blend()
    obj_pair()
