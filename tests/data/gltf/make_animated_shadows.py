#!/usr/bin/env python3
"""Writes animated_shadows.gltf: a scene whose RT shadows move in every way issue 12 names.

  ground   a 12 m quad at y = 0 (static)
  box      a 1 m cube sliding along x and turning about y (node TRS, LINEAR)
  tower    a 0.5 x 3 x 0.5 column skinned to two joints; the upper joint bends it 45 degrees
           about z and back (skin, LINEAR rotation)
  sun      a directional light (KHR_lights_punctual) whose node turns: the sun moves
  cube2    a second cube on a STEP translation and a CUBICSPLINE scale
One animation, "move", 2 s. Run: python3 make_animated_shadows.py (writes next to itself).
"""
import base64, json, math, os, struct

buf = bytearray()
views, accessors = [], []

def add(data, fmt, count, type_, comp=5126, target=None, minmax=None):
    while len(buf) % 4: buf.append(0)
    off = len(buf)
    buf.extend(struct.pack('<' + fmt * count if len(fmt) == 1 else fmt, *data) if False else b'')
    return off

def blob(values, fmt):
    while len(buf) % 4: buf.append(0)
    off = len(buf)
    for v in values: buf.extend(struct.pack('<' + fmt, *v) if isinstance(v, tuple) else struct.pack('<' + fmt, v))
    return off, len(buf) - off

def accessor(values, fmt, type_, comp, with_minmax=False):
    off, length = blob(values, fmt)
    views.append({"buffer": 0, "byteOffset": off, "byteLength": length})
    a = {"bufferView": len(views) - 1, "componentType": comp, "count": len(values), "type": type_}
    if with_minmax:
        n = len(values[0])
        a["min"] = [min(v[i] for v in values) for i in range(n)]
        a["max"] = [max(v[i] for v in values) for i in range(n)]
    accessors.append(a)
    return len(accessors) - 1

def box(sx, sy, sz, y0=0.0, segments=1):
    """Positions, normals, indices of an axis-aligned box from y0 to y0+sy, split in y."""
    pos, nor, idx = [], [], []
    hx, hz = sx / 2, sz / 2
    def quad(a, b, c, d, n):
        base = len(pos)
        pos.extend([a, b, c, d]); nor.extend([n] * 4)
        idx.extend([base, base + 1, base + 2, base, base + 2, base + 3])
    for s in range(segments):
        ya, yb = y0 + sy * s / segments, y0 + sy * (s + 1) / segments
        quad((-hx, ya, hz), (hx, ya, hz), (hx, yb, hz), (-hx, yb, hz), (0, 0, 1))
        quad((hx, ya, -hz), (-hx, ya, -hz), (-hx, yb, -hz), (hx, yb, -hz), (0, 0, -1))
        quad((hx, ya, hz), (hx, ya, -hz), (hx, yb, -hz), (hx, yb, hz), (1, 0, 0))
        quad((-hx, ya, -hz), (-hx, ya, hz), (-hx, yb, hz), (-hx, yb, -hz), (-1, 0, 0))
    yt, yb_ = y0 + sy, y0
    quad((-hx, yt, hz), (hx, yt, hz), (hx, yt, -hz), (-hx, yt, -hz), (0, 1, 0))
    quad((-hx, yb_, -hz), (hx, yb_, -hz), (hx, yb_, hz), (-hx, yb_, hz), (0, -1, 0))
    return pos, nor, idx

def mesh(pos, nor, idx, extra=None):
    attrs = {"POSITION": accessor(pos, 'fff', "VEC3", 5126, True), "NORMAL": accessor(nor, 'fff', "VEC3", 5126)}
    if extra: attrs.update(extra)
    return {"primitives": [{"attributes": attrs, "indices": accessor(idx, 'I', "SCALAR", 5125)}]}

def quat_axis(axis, deg):
    h = math.radians(deg) / 2
    s = math.sin(h)
    return (axis[0] * s, axis[1] * s, axis[2] * s, math.cos(h))

def quat_from_to(a, b):
    ax = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    d = sum(x * y for x, y in zip(a, b))
    q = (ax[0], ax[1], ax[2], 1 + d)
    n = math.sqrt(sum(x * x for x in q))
    return tuple(x / n for x in q)

def norm(v):
    n = math.sqrt(sum(x * x for x in v)); return tuple(x / n for x in v)

meshes = []
g = 6.0
meshes.append(mesh([(-g, 0, -g), (g, 0, -g), (g, 0, g), (-g, 0, g)], [(0, 1, 0)] * 4, [0, 2, 1, 0, 3, 2]))
meshes.append(mesh(*box(1, 1, 1, -0.5)))
tp, tn, ti = box(0.5, 3.0, 0.5, 0.0, segments=6)
joints = [(0, 1, 0, 0)] * len(tp)
weights = [(max(0.0, min(1.0, 1.0 - (p[1] - 1.0) / 1.0)), 1.0 - max(0.0, min(1.0, 1.0 - (p[1] - 1.0) / 1.0)), 0.0, 0.0) for p in tp]
meshes.append(mesh(tp, tn, ti, {"JOINTS_0": accessor(joints, 'HHHH', "VEC4", 5123),
                                "WEIGHTS_0": accessor(weights, 'ffff', "VEC4", 5126)}))

inv_bind = accessor([(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1),
                     (1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1.5, 0, 1)], 'f' * 16, "MAT4", 5126)

times = [0.0, 0.5, 1.0, 1.5, 2.0]
t_acc = accessor(times, 'f', "SCALAR", 5126, False)
accessors[t_acc]["min"] = [0.0]; accessors[t_acc]["max"] = [2.0]
box_t = accessor([(-2.5 + 2.5 * k, 0.5, 1.5) for k in range(5)], 'fff', "VEC3", 5126)
box_r = accessor([quat_axis((0, 1, 0), 30 * k) for k in range(5)], 'ffff', "VEC4", 5126)
bend = accessor([quat_axis((0, 0, 1), a) for a in (0, 25, 45, 25, 0)], 'ffff', "VEC4", 5126)
# A low sun sweeping from the left-back to the right: long shadows that move across the ground.
sun_dirs = [norm((-1.4 + 0.6 * k, -0.55, -0.8 + 0.3 * k)) for k in range(5)]
sun_r = accessor([quat_from_to((0, 0, -1), d) for d in sun_dirs], 'ffff', "VEC4", 5126)
step_times = accessor([0.0, 1.0], 'f', "SCALAR", 5126)
accessors[step_times]["min"] = [0.0]; accessors[step_times]["max"] = [1.0]
step_t = accessor([(3.0, 0.5, -2.0), (3.0, 0.5, -3.0)], 'fff', "VEC3", 5126)
cubic_s = accessor([(0, 0, 0), (1, 1, 1), (0, 0, 0), (0, 0, 0), (1.6, 1.6, 1.6), (0, 0, 0)], 'fff', "VEC3", 5126)

nodes = [
    {"name": "ground", "mesh": 0},
    {"name": "box", "mesh": 1, "translation": [-2.5, 0.5, 1.5]},
    {"name": "tower", "mesh": 2, "skin": 0},
    {"name": "joint0", "translation": [0.0, 0.0, -1.0], "children": [4]},
    {"name": "joint1", "translation": [0.0, 1.5, 0.0]},
    {"name": "sun", "rotation": list(quat_from_to((0, 0, -1), sun_dirs[0])), "extensions": {"KHR_lights_punctual": {"light": 0}}},
    {"name": "cube2", "mesh": 1, "translation": [3.0, 0.5, -2.0]},
    # Looking at the origin from (0, 6, 10): rotation about x by -atan(6/10).
    {"name": "camera", "camera": 0, "translation": [0.0, 6.0, 10.0],
     "rotation": list(quat_axis((1, 0, 0), -math.degrees(math.atan2(6.0, 10.0))))},
]
doc = {
    "asset": {"version": "2.0", "generator": "tests/data/gltf/make_animated_shadows.py"},
    "extensionsUsed": ["KHR_lights_punctual"],
    "extensions": {"KHR_lights_punctual": {"lights": [{"type": "directional", "intensity": 3.0}]}},
    "scene": 0, "scenes": [{"nodes": [0, 1, 2, 3, 5, 6, 7]}],
    "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "aspectRatio": 1.78}}],
    "nodes": nodes, "meshes": meshes,
    "skins": [{"joints": [3, 4], "inverseBindMatrices": inv_bind}],
    "animations": [{"name": "move", "samplers": [
        {"input": t_acc, "output": box_t, "interpolation": "LINEAR"},
        {"input": t_acc, "output": box_r, "interpolation": "LINEAR"},
        {"input": t_acc, "output": bend, "interpolation": "LINEAR"},
        {"input": t_acc, "output": sun_r, "interpolation": "LINEAR"},
        {"input": step_times, "output": step_t, "interpolation": "STEP"},
        {"input": step_times, "output": cubic_s, "interpolation": "CUBICSPLINE"}],
        "channels": [
        {"sampler": 0, "target": {"node": 1, "path": "translation"}},
        {"sampler": 1, "target": {"node": 1, "path": "rotation"}},
        {"sampler": 2, "target": {"node": 4, "path": "rotation"}},
        {"sampler": 3, "target": {"node": 5, "path": "rotation"}},
        {"sampler": 4, "target": {"node": 6, "path": "translation"}},
        {"sampler": 5, "target": {"node": 6, "path": "scale"}}]}],
    "accessors": accessors, "bufferViews": views,
    "buffers": [{"byteLength": len(buf), "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(buf)).decode()}],
}
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "animated_shadows.gltf")
with open(out, "w") as f:
    json.dump(doc, f, indent=1)
print(out)
