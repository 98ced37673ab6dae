#!/usr/bin/env python3
"""Writes the small hand-made glTF files used by tests/unit/test_loaders.cpp.

Each file is a few lines of JSON with its buffer inlined as a base64 data URI, so a test
case is readable on its own. Run from anywhere: python3 tests/data/gltf/make_test_files.py
"""
import base64
import json
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

# One triangle in the z=0 plane: (0,0,0) (1,0,0) (0,1,0), counter-clockwise seen from +Z.
POSITIONS = [0, 0, 0, 1, 0, 0, 0, 1, 0]


def data_uri(blob):
    return "data:application/octet-stream;base64," + base64.b64encode(blob).decode()


def triangle(indices=(0, 1, 2), with_indices=True):
    """Buffer + views + accessors of one triangle (uint16 indices padded to 4 bytes)."""
    pos = struct.pack("<9f", *POSITIONS)
    idx = struct.pack("<%dH" % len(indices), *indices)
    idx += b"\0" * (-len(idx) % 4)
    blob = pos + (idx if with_indices else b"")
    gltf = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(blob), "uri": data_uri(blob)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]}],
        "meshes": [{"name": "triangle", "primitives": [{"attributes": {"POSITION": 0}}]}],
    }
    if with_indices:
        gltf["bufferViews"].append({"buffer": 0, "byteOffset": len(pos),
                                    "byteLength": 2 * len(indices)})
        gltf["accessors"].append({"bufferView": 1, "componentType": 5123,
                                  "count": len(indices), "type": "SCALAR"})
        gltf["meshes"][0]["primitives"][0]["indices"] = 1
    return gltf


def write(name, gltf):
    with open(os.path.join(HERE, name), "w") as f:
        json.dump(gltf, f, indent=1)
        f.write("\n")


def main():
    # Node hierarchy: parent translated by (10,0,0), child scaled by 2 holding the mesh; a
    # second root with a column-major matrix translating by (0,0,5) instances the same mesh.
    g = triangle()
    g["nodes"] = [
        {"name": "parent", "translation": [10, 0, 0], "children": [1]},
        {"name": "child", "scale": [2, 2, 2], "mesh": 0},
        {"name": "matrix", "mesh": 0,
         "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1]},
    ]
    g["scenes"] = [{"nodes": [0, 2]}]
    g["scene"] = 0
    write("hierarchy.gltf", g)

    # Camera on a child of a translated parent, and lights: a point light first (a local
    # light, not the sun), then a directional light on a node rotated -90 degrees about X, so
    # its -Z points straight down.
    g = triangle()
    s = 0.7071067811865476
    g["extensionsUsed"] = ["KHR_lights_punctual"]
    g["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "point", "intensity": 50},
        {"type": "directional", "color": [1.0, 0.9, 0.8], "intensity": 2.5},
    ]}}
    g["cameras"] = [{"type": "perspective",
                     "perspective": {"yfov": 0.8, "znear": 0.1, "aspectRatio": 1.5}}]
    g["nodes"] = [
        {"name": "mesh", "mesh": 0},
        {"name": "rig", "translation": [0, 1, 0], "children": [2]},
        {"name": "camera", "translation": [0, 0, 5], "camera": 0},
        {"name": "bulb", "translation": [0, 3, 0],
         "extensions": {"KHR_lights_punctual": {"light": 0}}},
        {"name": "sun", "rotation": [-s, 0, 0, s],
         "extensions": {"KHR_lights_punctual": {"light": 1}}},
    ]
    g["scenes"] = [{"nodes": [0, 1, 3, 4]}]
    write("camera_light.gltf", g)

    # An orthographic camera 5 above the triangle laid flat (facing +Y), looking straight down:
    # node rotations of -90 degrees about X turn the mesh's +Z and the camera's -Z to -Y and +Y.
    g = triangle()
    g["cameras"] = [{"type": "orthographic",
                     "orthographic": {"xmag": 1.5, "ymag": 1.0, "znear": 0.01, "zfar": 20}}]
    g["nodes"] = [
        {"name": "flat", "mesh": 0, "rotation": [-s, 0, 0, s]},
        {"name": "camera", "camera": 0, "translation": [0.3, 5, -0.3], "rotation": [-s, 0, 0, s]},
    ]
    g["scenes"] = [{"nodes": [0, 1]}]
    write("ortho_camera.gltf", g)

    # A sun given in lux, as physically based exporters write it.
    g = triangle()
    g["extensionsUsed"] = ["KHR_lights_punctual"]
    g["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "directional", "intensity": 50000}]}}
    g["nodes"] = [{"mesh": 0}, {"extensions": {"KHR_lights_punctual": {"light": 0}}}]
    g["scenes"] = [{"nodes": [0, 1]}]
    write("light_lux.gltf", g)

    # Every KHR_lights_punctual type with sizes in extras: a point light referenced by two
    # nodes (two local lights), a spot on a node rotated +90 degrees about X (its -Z points
    # up, +Y), then two directional lights, of which only the first is the sun.
    g = triangle()
    g["extensionsUsed"] = ["KHR_lights_punctual"]
    g["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "point", "name": "bulb", "color": [1.0, 0.5, 0.25], "intensity": 40,
         "range": 12, "extras": {"radius": 0.1}},
        {"type": "spot", "intensity": 80, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6},
         "extras": {"radius": 0.05}},
        {"type": "directional", "intensity": 2.0, "extras": {"angularDiameter": 5}},
        {"type": "directional", "intensity": 1.0},
    ]}}
    g["nodes"] = [
        {"mesh": 0},
        {"translation": [1, 2, 3], "extensions": {"KHR_lights_punctual": {"light": 0}}},
        {"translation": [-1, 2, 0], "extensions": {"KHR_lights_punctual": {"light": 0}}},
        {"translation": [0, 0, 4], "rotation": [s, 0, 0, s],
         "extensions": {"KHR_lights_punctual": {"light": 1}}},
        {"rotation": [-s, 0, 0, s], "extensions": {"KHR_lights_punctual": {"light": 2}}},
        {"extensions": {"KHR_lights_punctual": {"light": 3}}},
    ]
    g["scenes"] = [{"nodes": [0, 1, 2, 3, 4, 5]}]
    write("local_lights.gltf", g)

    # Lights with values outside the extension's rules or Voltex's: a negative range, a
    # non-numeric and a negative radius, crossed cone angles, a 45-degree sun.
    g = triangle()
    g["extensionsUsed"] = ["KHR_lights_punctual"]
    g["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "point", "intensity": 5, "range": -2, "extras": {"radius": "large"}},
        {"type": "spot", "intensity": 5, "spot": {"innerConeAngle": 1.0, "outerConeAngle": 0.5},
         "extras": {"radius": -0.5}},
        {"type": "directional", "extras": {"angularDiameter": 45}},
    ]}}
    g["nodes"] = [
        {"mesh": 0},
        {"translation": [0, 2, 0], "extensions": {"KHR_lights_punctual": {"light": 0}}},
        {"translation": [0, 3, 0], "extensions": {"KHR_lights_punctual": {"light": 1}}},
        {"extensions": {"KHR_lights_punctual": {"light": 2}}},
    ]
    g["scenes"] = [{"nodes": [0, 1, 2, 3]}]
    write("bad_lights.gltf", g)

    # One point light and no directional light: the scene has no sun.
    g = triangle()
    g["extensionsUsed"] = ["KHR_lights_punctual"]
    g["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 20}]}}
    g["nodes"] = [{"mesh": 0},
                  {"translation": [0, 1, 1], "extensions": {"KHR_lights_punctual": {"light": 0}}}]
    g["scenes"] = [{"nodes": [0, 1]}]
    write("point_light_only.gltf", g)

    # A spot light on a node that an animation moves from (0,2,0) to (4,2,0) over 1 s: the
    # local light hangs on its node and follows the pose.
    g = triangle()
    blob = base64.b64decode(g["buffers"][0]["uri"].split(",", 1)[1])
    keys = struct.pack("<2f", 0, 1) + struct.pack("<6f", 0, 2, 0, 4, 2, 0)
    g["buffers"][0] = {"byteLength": len(blob) + len(keys), "uri": data_uri(blob + keys)}
    g["bufferViews"].append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(keys)})
    g["accessors"] += [
        {"bufferView": 2, "componentType": 5126, "count": 2, "type": "SCALAR",
         "min": [0], "max": [1]},
        {"bufferView": 2, "byteOffset": 8, "componentType": 5126, "count": 2, "type": "VEC3"}]
    g["animations"] = [{"samplers": [{"input": 2, "output": 3}],
                        "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}]}]
    g["extensionsUsed"] = ["KHR_lights_punctual"]
    g["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "spot", "intensity": 30, "spot": {}}]}}
    g["nodes"] = [{"mesh": 0},
                  {"translation": [0, 2, 0], "extensions": {"KHR_lights_punctual": {"light": 0}}}]
    g["scenes"] = [{"nodes": [0, 1]}]
    write("animated_spot.gltf", g)

    # No indices and no normals: indices are generated and normals come out as +Z.
    g = triangle(with_indices=False)
    g["nodes"] = [{"mesh": 0}]
    g["scenes"] = [{"nodes": [0]}]
    write("no_indices_no_normals.gltf", g)

    # Interleaved positions (stride 24, the second vec3 is padding) plus a sparse accessor
    # that moves vertex 2 to (0,3,0).
    inter = struct.pack("<18f", 0, 0, 0, 9, 9, 9, 1, 0, 0, 9, 9, 9, 0, 1, 0, 9, 9, 9)
    sparse_idx = struct.pack("<H", 2) + b"\0\0"
    sparse_val = struct.pack("<3f", 0, 3, 0)
    blob = inter + sparse_idx + sparse_val
    g = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(blob), "uri": data_uri(blob)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(inter), "byteStride": 24},
            {"buffer": 0, "byteOffset": len(inter), "byteLength": 2},
            {"buffer": 0, "byteOffset": len(inter) + 4, "byteLength": 12},
        ],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "sparse": {"count": 1,
                                  "indices": {"bufferView": 1, "componentType": 5123},
                                  "values": {"bufferView": 2}}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
    }
    write("strided_sparse.gltf", g)

    # Malformed: the POSITION accessor claims 100 vertices in a 36-byte buffer view.
    g = triangle()
    g["accessors"][0]["count"] = 100
    g["nodes"] = [{"mesh": 0}]
    g["scenes"] = [{"nodes": [0]}]
    write("accessor_out_of_bounds.gltf", g)

    # Malformed: a buffer view that extends past the end of its buffer.
    g = triangle()
    g["bufferViews"][0]["byteLength"] = 400
    g["accessors"][0]["count"] = 30
    g["nodes"] = [{"mesh": 0}]
    g["scenes"] = [{"nodes": [0]}]
    write("view_out_of_bounds.gltf", g)

    # Malformed: index 7 with only 3 vertices.
    g = triangle(indices=(0, 1, 7))
    g["nodes"] = [{"mesh": 0}]
    g["scenes"] = [{"nodes": [0]}]
    write("index_out_of_range.gltf", g)

    # Malformed: the buffer is an external file that does not exist.
    g = triangle()
    g["buffers"][0]["uri"] = "missing_buffer.bin"
    g["nodes"] = [{"mesh": 0}]
    g["scenes"] = [{"nodes": [0]}]
    write("missing_bin.gltf", g)

    # Malformed: node 0 is its own grandchild.
    g = triangle()
    g["nodes"] = [{"mesh": 0, "children": [1]}, {"children": [0]}]
    g["scenes"] = [{"nodes": [0]}]
    write("node_cycle.gltf", g)

    # Malformed: a NaN position (the bytes of a quiet NaN in a valid float accessor).
    g = triangle()
    blob = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, float("nan"), 0) + struct.pack("<3H", 0, 1, 2)
    blob += b"\0\0"
    g["buffers"][0] = {"byteLength": len(blob), "uri": data_uri(blob)}
    del g["accessors"][0]["min"], g["accessors"][0]["max"]
    g["nodes"] = [{"mesh": 0}]
    g["scenes"] = [{"nodes": [0]}]
    write("nan_position.gltf", g)

    # Malformed: only points, so nothing to draw.
    g = triangle()
    g["meshes"][0]["primitives"][0]["mode"] = 0
    g["nodes"] = [{"mesh": 0}]
    g["scenes"] = [{"nodes": [0]}]
    write("points_only.gltf", g)

    # Malformed: JSON cut off in the middle.
    text = json.dumps(triangle(), indent=1)
    with open(os.path.join(HERE, "truncated.gltf"), "w") as f:
        f.write(text[: len(text) // 2])


if __name__ == "__main__":
    main()
