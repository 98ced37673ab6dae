#!/usr/bin/env python3
"""Writes the hostile-file corpus in this folder and its manifest.tsv.

Every file is small: sizes that would exhaust memory come from headers and counts, never from
bytes. Each manifest row is: file, mode, expected exit code, a fragment the output must contain.
  mode "scene": voltex_loadcheck FILE        (glTF / GLB / OBJ through loadScene)
  mode "png" / "pfm": voltex_loadcheck --png|--pfm FILE
  a file "fifo:NAME" is a FIFO that run_corpus.sh creates (git cannot store one).
Exit 0 rows load with a warning (the fragment is in the warning) or load as they should.
Run from anywhere: python3 tests/data/bad/generate.py; then commit the files it wrote.
"""
import base64
import copy
import json
import os
import shutil
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
GLTF1 = "is a glTF 1.0 file; Voltex reads glTF 2.0 (convert it, e.g. with gltf-pipeline or Blender)"
rows = []


def out(name):
    return os.path.join(HERE, name)


def expect(name, code, fragment, mode="scene"):
    rows.append((name, mode, str(code), fragment))


def data_uri(blob, mime="application/octet-stream"):
    return "data:%s;base64,%s" % (mime, base64.b64encode(blob).decode())


def triangle(positions=(0, 0, 0, 1, 0, 0, 0, 1, 0)):
    """One indexed triangle with its buffer inlined."""
    pos = struct.pack("<9f", *positions)
    idx = struct.pack("<3H", 0, 1, 2) + b"\0\0"
    blob = pos + idx
    return {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(blob), "uri": data_uri(blob)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                      {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0,
    }


def gltf(name, doc, code, fragment):
    with open(out(name), "w") as f:
        json.dump(doc, f, separators=(",", ":"))
    expect(name, code, fragment)


def raw(name, data, code, fragment, mode="scene"):
    with open(out(name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())
    expect(name, code, fragment, mode)


def glb(doc, bin_chunk=b"", version=2, length=None, json_type=b"JSON", json_len=None):
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    body = struct.pack("<I", len(js) if json_len is None else json_len) + json_type + js
    if bin_chunk:
        bin_chunk += b"\0" * (-len(bin_chunk) % 4)
        body += struct.pack("<I", len(bin_chunk)) + b"BIN\0" + bin_chunk
    total = 12 + len(body)
    return b"glTF" + struct.pack("<II", version, total if length is None else length) + body


def png(width, height, color_type=2, bit_depth=8, rows_data=None, plte=None, trns=None):
    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(
            ">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}.get(color_type, 3)
    if rows_data is None:
        row = b"\0" + b"\x80" * ((width * channels * bit_depth + 7) // 8)
        rows_data = row * height
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height,
                                                              bit_depth, color_type, 0, 0, 0))
    if plte is not None:
        data += chunk(b"PLTE", plte)
    if trns is not None:
        data += chunk(b"tRNS", trns)
    return data + chunk(b"IDAT", zlib.compress(rows_data, 9)) + chunk(b"IEND", b"")


def textured(image_uri):
    g = triangle()
    g["images"] = [{"uri": image_uri}]
    g["textures"] = [{"source": 0}]
    g["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    g["meshes"][0]["primitives"][0]["material"] = 0
    return g


def with_attribute(g, semantic, blob, component_type, type_, count, normalized=False):
    """Appends `blob` to buffer 0 of `g` and makes it the primitive's attribute `semantic`."""
    uri = g["buffers"][0]["uri"]
    data = base64.b64decode(uri.split(",", 1)[1])
    data += b"\0" * (-len(data) % 4)
    offset = len(data)
    data += blob
    g["buffers"][0] = {"byteLength": len(data), "uri": data_uri(data)}
    g["bufferViews"].append({"buffer": 0, "byteOffset": offset, "byteLength": len(blob)})
    acc = {"bufferView": len(g["bufferViews"]) - 1, "componentType": component_type, "count": count,
           "type": type_}
    if normalized:
        acc["normalized"] = True
    g["accessors"].append(acc)
    g["meshes"][0]["primitives"][0]["attributes"][semantic] = len(g["accessors"]) - 1
    return g


def textured_transform(transform_json):
    """A textured triangle (a valid 1x1 PNG) whose base colour texture carries `transform_json`
    (text spliced in as the KHR_texture_transform object, so it may hold what JSON cannot)."""
    g = textured(data_uri(png(1, 1), "image/png"))
    g["extensionsUsed"] = ["KHR_texture_transform"]
    g["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {"KHR_texture_transform": "@T@"}
    return json.dumps(g, separators=(",", ":")).replace('"@T@"', transform_json)


def symlink(name, target, code, fragment):
    path = out(name)
    if os.path.lexists(path):
        os.remove(path)
    os.symlink(target, path)
    expect(name, code, fragment)


def write_obj(name, text, code, fragment):
    raw(name, text, code, fragment)


def main():
    for entry in os.listdir(HERE):  # start clean: everything here but the scripts is generated
        if entry in ("generate.py", "run_corpus.sh"):
            continue
        path = out(entry)
        if os.path.isdir(path) and not os.path.islink(path):
            shutil.rmtree(path)
        else:
            os.remove(path)

    # ---- baseline: the corpus's own template loads --------------------------------------
    gltf("ok_triangle.gltf", triangle(), 0, "1 meshes, 1 instances, 1 triangles")

    # ---- 1. bounds before allocation ----------------------------------------------------
    g = triangle(); g["accessors"][0]["count"] = 2**30
    gltf("count_2e30_in_view.gltf", g, 1, "above the limit of 67108864 vertices")
    g = triangle(); g["accessors"][0]["count"] = 1000
    gltf("count_past_view.gltf", g, 1, "accessor 0 reads past the end of buffer view 0")
    g = triangle(); del g["accessors"][0]["bufferView"]; g["accessors"][0]["count"] = 2**30
    gltf("count_2e30_no_view.gltf", g, 1, "above the limit of 67108864 vertices")
    g = triangle(); g["accessors"][1]["count"] = 2**31
    gltf("index_count_2e31.gltf", g, 1, "above what the limit of 268435456 triangles can use")
    g = triangle(); del g["accessors"][1]["bufferView"]; g["accessors"][1]["count"] = 2**30 * 3
    gltf("index_count_no_view.gltf", g, 1, "accessor[1] invalid bufferView")
    g = triangle(); g["accessors"][0]["byteOffset"] = 2**40
    gltf("accessor_offset_2e40.gltf", g, 1, "reads past the end of buffer view 0")
    g = triangle(); g["accessors"][0]["byteOffset"] = 4
    gltf("accessor_offset_past.gltf", g, 1, "reads past the end of buffer view 0")
    g = triangle(); g["bufferViews"][0]["byteLength"] = 10**9
    gltf("view_length_1e9.gltf", g, 1, "buffer view 0 reads past the end of buffer 0")
    g = triangle(); g["bufferViews"][0]["byteOffset"] = 2**50
    gltf("view_offset_2e50.gltf", g, 1, "reads past the end of buffer 0")
    g = triangle(); g["bufferViews"][0]["byteStride"] = 4
    gltf("stride_below_element.gltf", g, 1, "")  # tinygltf or we refuse; either names it
    rows[-1] = (rows[-1][0], "scene", "1", "byteStride")
    g = triangle(); g["bufferViews"][0]["byteStride"] = 252; g["accessors"][0]["count"] = 2**20
    gltf("stride_252_count_1m.gltf", g, 1, "reads past the end of buffer view 0")
    g = triangle(); g["buffers"][0]["byteLength"] = 2**40
    gltf("buffer_length_2e40.gltf", g, 1, "")
    rows[-1] = (rows[-1][0], "scene", "1", "buffer")
    g = triangle(); g["accessors"][0]["componentType"] = 5130
    gltf("component_double.gltf", g, 1, "")
    rows[-1] = (rows[-1][0], "scene", "1", "ccessor")
    g = triangle(); g["accessors"][0]["type"] = "MAT4"
    gltf("position_mat4.gltf", g, 1, "components per element, expected 3")
    # sparse
    def sparse(count, index_view=1, value_view=0, index_type=5123, acc_count=3):
        g = triangle()
        g["accessors"][0]["count"] = acc_count
        g["accessors"][0]["sparse"] = {
            "count": count,
            "indices": {"bufferView": index_view, "componentType": index_type},
            "values": {"bufferView": value_view}}
        return g
    gltf("sparse_count_above_count.gltf", sparse(4), 1, "")
    rows[-1] = (rows[-1][0], "scene", "1", "sparse")
    gltf("sparse_count_1e9.gltf", sparse(10**9, acc_count=10**9), 1, "above the limit of 67108864")
    g = sparse(3 * 1000, acc_count=3000); del g["accessors"][0]["bufferView"]
    gltf("sparse_count_past_views.gltf", g, 1,
         "sparse indices reads past the end of buffer view 1")
    gltf("sparse_index_float.gltf", sparse(1, index_type=5126), 1, "sparse")
    g = sparse(3); g["accessors"][0]["sparse"]["indices"]["bufferView"] = 7
    gltf("sparse_missing_view.gltf", g, 1, "")
    rows[-1] = (rows[-1][0], "scene", "1", "buffer")
    g = sparse(3); del g["accessors"][0]["bufferView"]
    blob = struct.pack("<3I", 0, 1, 9) + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    g["buffers"].append({"byteLength": len(blob), "uri": data_uri(blob)})
    g["bufferViews"] += [{"buffer": 1, "byteOffset": 0, "byteLength": 12},
                         {"buffer": 1, "byteOffset": 12, "byteLength": 36}]
    g["accessors"][0]["sparse"] = {"count": 3, "indices": {"bufferView": 2, "componentType": 5125},
                                   "values": {"bufferView": 3}}
    gltf("sparse_index_out_of_range.gltf", g, 1, "has sparse index 9 out of range (3 elements)")
    # per-vertex attributes vs positions
    for attr in ("NORMAL", "TEXCOORD_0"):
        g = triangle()
        g["accessors"].append({"componentType": 5126, "count": 2**30,
                               "type": "VEC3" if attr == "NORMAL" else "VEC2"})
        g["meshes"][0]["primitives"][0]["attributes"][attr] = 2
        gltf("%s_count_2e30.gltf" % attr.lower(), g, 1, "above its 3 positions")
    # hierarchy expansion (DAG)
    g = triangle(); n = 23
    g["nodes"] = [{"children": [i + 1, i + 1]} for i in range(n)] + [{"mesh": 0}]
    gltf("dag_8m_instances.gltf", g, 1, "expands to 8388608 mesh instances, above the limit of 1048576")
    g = triangle(); n = 40
    g["nodes"] = [{"children": [i + 1, i + 1]} for i in range(n)] + [{}] + [{"mesh": 0}]
    g["scenes"][0]["nodes"] = [0, n + 1]
    gltf("dag_2e40_empty_nodes.gltf", g, 1, "nodes, above the limit of 10000000")
    g = triangle(); n = 70
    g["nodes"] = [{"children": [i + 1, i + 1, i + 1]} for i in range(n)] + [{"mesh": 0}]
    gltf("dag_saturating.gltf", g, 1, "more than 2^62")
    g = triangle(); g["meshes"][0]["primitives"] *= 1100
    g["nodes"] = [{"mesh": 0, "children": [1] * 1000}, {"mesh": 0}]
    gltf("primitives_times_children.gltf", g, 1, "above the limit of 1048576")
    g = triangle(); g["scenes"][0]["nodes"] = [0] * 20000
    g["meshes"][0]["primitives"] *= 60
    gltf("scene_lists_node_20000_times.gltf", g, 1, "above the limit of 1048576")
    # textures: dimensions and the paletted PNGs that stb refuses without a reason
    g = textured(data_uri(png(20000, 1), "image/png"))
    gltf("texture_20000x1.gltf", g, 0, "above the limit of 16384 texels per side")
    g = textured(data_uri(png(1, 20000), "image/png"))
    gltf("texture_1x20000.gltf", g, 0, "above the limit of 16384 texels per side")
    g = textured(data_uri(png(16385, 16385, rows_data=b""), "image/png"))
    gltf("texture_16385_header.gltf", g, 0, "drawn untextured")
    g = textured(data_uri(png(2**31 - 1, 2**31 - 1, rows_data=b""), "image/png"))
    gltf("texture_2e31_header.gltf", g, 0, "drawn untextured")
    for i, (plte, trns, data) in enumerate([
            (b"", None, None), (b"\0" * 5, None, None), (b"\0" * 3 * 300, None, None),
            (b"\0\0\0", b"\0" * 10, None), (None, None, None),
            (b"\xff\0\0", None, b"\0\x05" * 2)]):
        g = textured(data_uri(png(2, 2 if data is None else 2, color_type=3, plte=plte,
                                  trns=trns, rows_data=data), "image/png"))
        gltf("texture_paletted_%d.gltf" % i, g, 0, "")
        rows[-1] = (rows[-1][0], "scene", "0", "1 triangles")
    g = textured(data_uri(b"\x89PNG\r\n\x1a\n" + b"\0" * 30, "image/png"))
    gltf("texture_garbage_png.gltf", g, 0, "cannot decode image")
    # a texture in a GLB buffer view with a view past the buffer
    g = textured("unused"); del g["images"][0]["uri"]
    g["images"][0].update({"bufferView": 1, "mimeType": "image/png"})
    g["bufferViews"][1]["byteLength"] = 10**6
    gltf("texture_view_past_buffer.gltf", g, 1, "reads past the end of buffer 0")

    # ---- 2. depth -----------------------------------------------------------------------
    g = triangle(); txt = json.dumps(g)[:-1] + ',"extras":' + "[" * 100000 + "]" * 100000 + "}"
    raw("extras_100k_deep.gltf", txt, 1, "deeper than 512 levels")
    txt = json.dumps(g)[:-1] + ',"extensions":{"X":' + '{"a":' * 100000 + "1" + "}" * 100001 + "}"
    raw("extensions_100k_deep_objects.gltf", txt, 1, "deeper than 512 levels")
    txt = json.dumps(g)[:-1] + ',"extras":' + "[" * 513 + "]" * 513 + "}"
    raw("extras_513_deep.gltf", txt, 1, "deeper than 512 levels")
    txt = json.dumps(g)[:-1] + ',"extras":' + "[" * 500 + "]" * 500 + "}"
    raw("extras_500_deep_ok.gltf", txt, 0, "1 triangles")
    txt = json.dumps(g)[:-1] + ',"extras":"' + "[" * 100000 + '\\"{{{"}'
    raw("brackets_in_string_ok.gltf", txt, 0, "1 triangles")
    txt = json.dumps(g)[:-1] + ',"extras":' + "[" * 100000 + "}"
    raw("unbalanced_100k_open.gltf", txt, 1, "deeper than 512 levels")
    raw("glb_deep_json.glb", glb(g)[:12] + b"", 1, "")  # placeholder replaced below
    rows.pop()
    deep = json.dumps(g)[:-1] + ',"extras":' + "[" * 50000 + "]" * 50000 + "}"
    js = deep.encode() + b" " * (-len(deep) % 4)
    data = b"glTF" + struct.pack("<II", 2, 20 + len(js)) + struct.pack("<I", len(js)) + b"JSON" + js
    raw("glb_deep_json.glb", data, 1, "deeper than 512 levels")
    for depth in (4096, 20000):
        g = triangle()
        g["nodes"] = [{"children": [i + 1]} for i in range(depth)] + [{"mesh": 0}]
        gltf("node_chain_%d.gltf" % depth, g, 0, "1 instances")
    g = triangle(); g["nodes"] = [{"mesh": 0, "children": [0]}]
    gltf("node_self_child.gltf", g, 1, "node 0 is its own ancestor")
    g = triangle(); g["nodes"] = [{"mesh": 0, "children": [1]}, {"children": [0]}]
    gltf("node_cycle_2.gltf", g, 1, "is its own ancestor")
    g = triangle(); g["nodes"] = [{"children": [i + 1]} for i in range(999)] + [{"children": [500]}]
    gltf("node_cycle_deep.gltf", g, 1, "node 500 is its own ancestor")
    g = triangle(); g["nodes"] = [{"mesh": 0, "children": [5]}]
    gltf("node_missing_child.gltf", g, 1, "refers to missing node 5")
    g = triangle(); g["scenes"][0]["nodes"] = [3]
    gltf("scene_missing_node.gltf", g, 1, "refers to missing node 3")
    g = triangle(); del g["scenes"]; del g["scene"]; g["nodes"] = [{"children": [1]}, {"children": [0]}, {"mesh": 0}]
    gltf("no_scene_cycle.gltf", g, 1, "")
    rows[-1] = (rows[-1][0], "scene", "0", "1 instances")  # nodes 0,1 are nobody's roots

    # ---- 3. only regular files ----------------------------------------------------------
    symlink("link_dev_zero.gltf", "/dev/zero", 1, "link_dev_zero.gltf: is a character device")
    symlink("link_dev_urandom.obj", "/dev/urandom", 1, "is a character device, not a regular file")
    symlink("link_dev_null.glb", "/dev/null", 1, "is a character device")
    symlink("link_dir.gltf", ".", 1, "is a directory")
    symlink("link_dangling.gltf", "no_such_target.gltf", 1, "file not found")
    os.mkdir(out("directory.gltf"))
    with open(out("directory.gltf/README"), "w") as f:
        f.write("A directory named like a scene file (tests/data/bad/generate.py).\n")
    expect("directory.gltf", 1, "is a directory")
    os.mkdir(out("directory.png"))
    with open(out("directory.png/README"), "w") as f:
        f.write("A directory named like an image (tests/data/bad/generate.py).\n")
    expect("directory.png", 1, "is a directory, not a file", "png")
    expect("fifo:pipe.gltf", 1, "is a FIFO (named pipe)")
    expect("fifo:pipe.obj", 1, "is a FIFO (named pipe)")
    expect("fifo:pipe.png", 1, "is a FIFO (named pipe)", "png")
    expect("fifo:pipe.pfm", 1, "is a FIFO (named pipe)", "pfm")
    expect("/dev/zero", 1, "/dev/zero: is a character device", "png")
    expect("/dev/urandom", 1, "/dev/urandom: is a character device", "pfm")
    symlink("link_zero.pfm", "/dev/zero", 1, "is a character device")
    rows[-1] = (rows[-1][0], "pfm", "1", "is a character device")
    raw("empty.gltf", "", 1, "is empty")
    raw("empty.glb", "", 1, "is empty")
    raw("empty.png", "", 1, "cannot decode image", "png")
    raw("empty.pfm", "", 1, "not a PFM file", "pfm")
    raw("whitespace.gltf", "   \n", 1, "empty.gltf" if False else "whitespace.gltf: ")
    quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
    for name, lib in [("mtllib_dev_zero.obj", "/dev/zero"), ("mtllib_dev_urandom.obj", "/dev/urandom"),
                      ("mtllib_directory.obj", "directory.gltf"), ("mtllib_fifo_link.obj", "link_dev_zero.gltf")]:
        write_obj(name, "mtllib %s\n%susemtl m\nf 1 2 3\n" % (lib, quad), 0, "is a ")
    for name, tex in [("map_kd_dev_zero", "/dev/zero"), ("map_kd_dev_urandom", "/dev/urandom"),
                      ("map_kd_directory", "directory.gltf"), ("map_kd_link", "link_dev_urandom.obj"),
                      ("map_kd_missing", "no_such.png")]:
        raw(name + ".mtl", "newmtl m\nKd 1 1 1\nmap_Kd %s\n" % tex, 0, "")
        rows.pop()
        frag = "file not found" if "missing" in name else "is a "
        write_obj(name + ".obj", "mtllib %s.mtl\n%susemtl m\nf 1/1 2/2 3/3\n" % (name, quad), 0,
                  "drawn untextured" if "missing" in name else frag)
    for name, uri in [("buffer_uri_dev_zero.gltf", "/dev/zero"), ("buffer_uri_directory.gltf", "directory.gltf"),
                      ("buffer_uri_link.gltf", "link_dev_urandom.obj"), ("buffer_uri_missing.gltf", "none.bin")]:
        g = triangle(); g["buffers"][0]["uri"] = uri
        gltf(name, g, 1, "none.bin" if "missing" in name else "is a ")
    for name, uri in [("image_uri_dev_zero.gltf", "/dev/zero"), ("image_uri_directory.gltf", "directory.gltf")]:
        gltf(name, textured(uri), 0, "")
        rows[-1] = (rows[-1][0], "scene", "0", "1 triangles")
    # ---- 4. invalid per glTF 2.0 --------------------------------------------------------
    # Required, and carrying data Voltex cannot decode: refused even with --ignore-required.
    # KHR_draco_mesh_compression is decoded since 2026-12-24 (scene/gltf_draco.h): required is
    # fine; a Draco primitive whose view holds no Draco data is one sentence.
    g = triangle(); g["extensionsUsed"] = g["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    gltf("required_KHR_draco_mesh_compression.gltf", g, 0, "1 triangles")
    g = triangle(); g["extensionsUsed"] = g["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    g["meshes"][0]["primitives"][0]["extensions"] = {"KHR_draco_mesh_compression": {
        "bufferView": 0, "attributes": {"POSITION": 0}}}
    gltf("draco_not_compressed.gltf", g, 1, "mesh 0 primitive 0's KHR_draco_mesh_compression holds data Draco "
         "cannot decode")
    for ext in ("KHR_texture_basisu",):
        g = triangle(); g["extensionsUsed"] = [ext]; g["extensionsRequired"] = [ext]
        gltf("required_%s.gltf" % ext, g, 1, "requires extension %s, which Voltex does not support" % ext)
    # Decoded since 2026-12-24 (scene/gltf_meshopt.h): required is fine; a compressed view whose
    # bytes are not the codec's is one sentence.
    g = triangle(); g["extensionsUsed"] = g["extensionsRequired"] = ["EXT_meshopt_compression"]
    gltf("required_EXT_meshopt_compression.gltf", g, 0, "1 triangles")
    g = triangle(); g["extensionsUsed"] = g["extensionsRequired"] = ["EXT_meshopt_compression"]
    g["bufferViews"][0]["extensions"] = {"EXT_meshopt_compression": {
        "buffer": 0, "byteOffset": 0, "byteLength": 36, "byteStride": 12, "count": 3, "mode": "ATTRIBUTES"}}
    gltf("meshopt_not_compressed.gltf", g, 1, "bufferView 0's EXT_meshopt_compression holds data meshoptimizer "
         "cannot decode (ATTRIBUTES, code -1)")
    # Decoded since 2026-12-24 (libwebp, scene/image_io.h): required is fine; a WebP that cannot
    # be decoded is a warning (drawn untextured, as a broken PNG); an EXT_texture_webp source
    # past the images is one sentence.
    g = triangle(); g["extensionsUsed"] = g["extensionsRequired"] = ["EXT_texture_webp"]
    gltf("required_EXT_texture_webp.gltf", g, 0, "1 triangles")
    def webp_textured(image_bytes, source=0):
        g = textured(data_uri(image_bytes, "image/webp"))
        g["extensionsUsed"] = g["extensionsRequired"] = ["EXT_texture_webp"]
        g["textures"] = [{"extensions": {"EXT_texture_webp": {"source": source}}}]
        return g
    gltf("webp_magic_only.gltf", webp_textured(b"RIFF\x04\0\0\0WEBP"), 0,
         "image 0: cannot decode image (the WebP")
    # A VP8L header claiming 16383x16383 over no pixel data.
    gltf("webp_vp8l_16383_no_data.gltf",
         webp_textured(b"RIFF\x12\0\0\0WEBPVP8L\x05\0\0\0\x2f\xfe\xbf\xff\x0f\0"), 0,
         "image 0: cannot decode image (the WebP")
    gltf("webp_source_missing.gltf", webp_textured(b"RIFF\x04\0\0\0WEBP", 5), 1,
         "texture 0's EXT_texture_webp refers to missing image 5")
    g = triangle(); g["extensionsUsed"] = g["extensionsRequired"] = ["EXT_unknown_thing"]
    gltf("required_EXT_unknown_thing.gltf", g, 1, "requires extension EXT_unknown_thing, which Voltex does not know")
    g = triangle(); g["extensionsUsed"] = g["extensionsRequired"] = ["KHR_mesh_quantization"]
    gltf("required_known_ok.gltf", g, 0, "1 triangles")
    # Read since issue 11: required is fine.
    g = triangle(); g["extensionsUsed"] = g["extensionsRequired"] = ["KHR_texture_transform",
                                                                     "KHR_materials_emissive_strength"]
    gltf("required_read_texture_transform_ok.gltf", g, 0, "1 triangles")
    # Required, ignored, and visible: refused unless --ignore-required (a deferred_demo flag).
    # EXT_mesh_gpu_instancing is read since 2026-12-24: required is fine.
    g = triangle(); g["extensionsUsed"] = g["extensionsRequired"] = ["EXT_mesh_gpu_instancing"]
    gltf("required_EXT_mesh_gpu_instancing.gltf", g, 0, "1 triangles")
    for ext in ("KHR_technique_webgl", "KHR_materials_pbrSpecularGlossiness"):
        g = triangle(); g["extensionsUsed"] = g["extensionsRequired"] = [ext]
        gltf("required_ignored_%s.gltf" % ext, g, 1,
             "requires extension %s, which Voltex ignores: " % ext)
    # Used, not required: drawn without it, one warning line each.
    g = triangle(); g["extensionsUsed"] = ["KHR_materials_clearcoat", "KHR_lights_punctual"]
    gltf("used_ignored_warns.gltf", g, 0, "uses extension KHR_materials_clearcoat, which Voltex ignores: ")
    # Used on a material, its texture slot and a sampler, but never declared in extensionsUsed
    # (exporters do this): each still one warning line, naming where; inside extras nothing is
    # an extension.
    g = textured(data_uri(png(1, 1), "image/png"))
    g["materials"][0]["extensions"] = {"KHR_materials_transmission": {"transmissionFactor": 1}}
    g["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {"EXT_vendor_uv": {}}
    g["materials"][0]["extras"] = {"extensions": {"EXT_in_extras": {}}}
    g["samplers"] = [{"extensions": {"EXT_sampler_thing": {}}}]
    g["textures"][0]["sampler"] = 0
    gltf("undeclared_extensions.gltf", g, 0,
         "uses extension KHR_materials_transmission (at materials[0]) without listing it in extensionsUsed; "
         "Voltex ignores it: transmission")
    expect("undeclared_extensions.gltf", 0,
           "uses extension EXT_vendor_uv (at materials[0].pbrMetallicRoughness.baseColorTexture) without listing it")
    expect("undeclared_extensions.gltf", 0,
           "uses extension EXT_sampler_thing (at samplers[0]) without listing it in extensionsUsed")
    # Declared and used: the warning names the first object and counts the rest.
    g = textured(data_uri(png(1, 1), "image/png"))
    g["extensionsUsed"] = ["KHR_materials_sheen"]
    g["materials"].append({"extensions": {"KHR_materials_sheen": {}}})
    g["materials"][0]["extensions"] = {"KHR_materials_sheen": {"sheenColorFactor": [1, 1, 1]}}
    gltf("used_ignored_places.gltf", g, 0,
         "uses extension KHR_materials_sheen, which Voltex ignores: the sheen layer (at materials[0], "
         "and 1 more place)")
    # Morph-target TANGENT deltas on a normal-mapped primitive without TANGENT: tangents are
    # generated, the deltas cannot apply to them.
    g = textured(data_uri(png(1, 1), "image/png"))
    g["materials"][0]["normalTexture"] = {"index": 0}
    g = with_attribute(g, "TEXCOORD_0", struct.pack("<6f", 0, 0, 1, 0, 0, 1), 5126, "VEC2", 3)
    g = with_attribute(g, "TANGENT_DELTA", struct.pack("<9f", 0, 1, 0, 0, 1, 0, 0, 1, 0), 5126, "VEC3", 3)
    prim = g["meshes"][0]["primitives"][0]
    prim["targets"] = [{"TANGENT": prim["attributes"].pop("TANGENT_DELTA")}]
    gltf("morph_tangent_without_tangent.gltf", g, 0,
         "has morph-target TANGENT deltas but no TANGENT; its tangents are generated, and the deltas are ignored")
    g = triangle(); g["extensionsRequired"] = "KHR_texture_transform"
    gltf("required_not_array.gltf", g, 1, "extensionsRequired is not an array")
    g = triangle(); g["extensionsRequired"] = [5]
    gltf("required_not_string.gltf", g, 1, "non-string")
    # JSON types of the schema (gltf_schema.h): tinygltf skipped these without a word.
    R = ", but glTF 2.0 requires "
    for name, edit, frag in [
            ("pbr_array", lambda g: g["materials"][0].update(pbrMetallicRoughness=["not an object"]),
             "materials[0].pbrMetallicRoughness is an array" + R + "an object"),
            ("primitives_object", lambda g: g["meshes"][0].update(primitives={"attributes": {"POSITION": 0}}),
             "meshes[0].primitives is an object" + R + "an array"),
            ("translation_2", lambda g: g["nodes"][0].update(translation=[1, 2]),
             "nodes[0].translation has 2 elements" + R + "3"),
            ("matrix_string", lambda g: g["nodes"][0].update(matrix="identity"),
             "nodes[0].matrix is a string" + R + "an array"),
            ("scale_null", lambda g: g["nodes"][0].update(scale=[1, None, 1]),
             "nodes[0].scale[1] is null" + R + "a number"),
            ("double_sided_string", lambda g: g["materials"][0].update(doubleSided="true"),
             "materials[0].doubleSided is a string" + R + "a boolean"),
            ("name_number", lambda g: g["scenes"][0].update(name=42), "scenes[0].name is a number" + R + "a string"),
            ("extension_string", lambda g: g["nodes"][0].update(extensions={"KHR_lights_punctual": 0}),
             "nodes[0].extensions.KHR_lights_punctual is a number" + R + "an object"),
            ("light_color_4", lambda g: g.update(extensions={"KHR_lights_punctual": {"lights": [
                {"type": "point", "color": [1, 1, 1, 1]}]}}, extensionsUsed=["KHR_lights_punctual"]),
             "extensions.KHR_lights_punctual.lights[0].color has 4 elements" + R + "3"),
            ("scene_string", lambda g: g.update(scene="0"), "scene is a string" + R + "an integer"),
            ("matrix_and_translation", lambda g: g["nodes"][0].update(matrix=[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],
                                                                      translation=[5, 0, 0]),
             "nodes[0] has both a matrix and a translation; glTF 2.0 allows one or the other")]:
        g = triangle(); g["materials"] = [{}]; g["meshes"][0]["primitives"][0]["material"] = 0
        edit(g)
        gltf("schema_%s.gltf" % name, g, 1, frag)
    for version, frag in [("1.0", GLTF1), ("1.1", GLTF1),
                          ("3.0", 'asset.version "3.0"'), ("2", 'asset.version "2"'),
                          ("", 'asset.version ""'), ("2.0beta", '"2.0beta"'), ("two", '"two"')]:
        g = triangle(); g["asset"]["version"] = version
        gltf("version_%s.gltf" % (version or "empty"), g, 1, frag)
    g = triangle(); g["asset"]["version"] = "2.1"
    gltf("version_2.1_ok.gltf", g, 0, "1 triangles")
    g = triangle(); g["asset"]["version"] = 2.0
    gltf("version_number.gltf", g, 1, "has no asset.version")
    g = triangle(); del g["asset"]
    gltf("no_asset.gltf", g, 1, 'has no "asset" object')
    # glTF 1.0 files have objects where 2.0 has arrays
    raw("gltf1_style.gltf", json.dumps({"asset": {"version": "1.0"}, "accessors": {"a": {}}}), 1, GLTF1)
    raw("gltf1_no_asset.gltf", json.dumps({"accessors": {"a": {}}, "nodes": {"n": {}}}), 1, GLTF1)
    negatives = [
        ("accessors", 0, "bufferView"), ("accessors", 0, "byteOffset"), ("accessors", 0, "count"),
        ("bufferViews", 0, "buffer"), ("bufferViews", 0, "byteOffset"), ("bufferViews", 0, "byteLength"),
        ("bufferViews", 0, "byteStride"), ("buffers", 0, "byteLength"), ("nodes", 0, "mesh"),
        ("nodes", 0, "camera"), ("nodes", 0, "skin"), ("", None, "scene")]
    for section, i, key in negatives:
        for value, frag in [(-1, "must not be negative"), (-5, "must not be negative"),
                            (2**40, "above the largest")]:
            if key in ("byteOffset", "byteLength", "byteStride", "count") and value == 2**40:
                continue  # sizes may be that large; covered by the bounds cases
            g = triangle()
            (g if not section else g[section][i])[key] = value
            where = "%s[%d].%s" % (section, i, key) if section else key
            gltf("index_%s_%s_%s.gltf" % (section or "root", key, str(value).replace("-", "neg")),
                 g, 1, "%s is %d" % (where, value))
    for where, setter in [
            ("meshes[0].primitives[0].indices", lambda g, v: g["meshes"][0]["primitives"][0].__setitem__("indices", v)),
            ("meshes[0].primitives[0].material", lambda g, v: g["meshes"][0]["primitives"][0].__setitem__("material", v)),
            ("meshes[0].primitives[0].attributes.POSITION", lambda g, v: g["meshes"][0]["primitives"][0]["attributes"].__setitem__("POSITION", v)),
            ("nodes[0].children[0]", lambda g, v: g["nodes"][0].__setitem__("children", [v])),
            ("scenes[0].nodes[0]", lambda g, v: g["scenes"][0].__setitem__("nodes", [v]))]:
        for value, frag in [(-1, "must not be negative"), (-7, "must not be negative"),
                            (2**40, "above the largest index"), (1.5, "must be an integer")]:
            g = triangle(); setter(g, value)
            tag = where.replace("[", "_").replace("]", "").replace(".", "_")
            gltf("index_%s_%s.gltf" % (tag, str(value).replace("-", "neg").replace(".", "p")),
                 g, 1, "%s is %s, " % (where, json.dumps(value)) if value != 1.5 else frag)
    # Floats beyond int64_t's range (the glTF fuzzer's 7.77778e+26 once reached an undefined
    # cast): refused by range, no undefined behaviour on the way.
    for value, tag, frag in [(7.77778e26, "7e26", "above the largest index"),
                             (-7.77778e26, "neg7e26", "must not be negative")]:
        g = triangle(); g["meshes"][0]["primitives"][0]["indices"] = value
        gltf("index_float_%s.gltf" % tag, g, 1, frag)
    g = textured("x.png"); g["textures"][0]["source"] = -3
    gltf("index_texture_source_neg3.gltf", g, 1, "textures[0].source is -3")
    g = textured("x.png"); g["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = -2
    gltf("index_texture_info_neg2.gltf", g, 1, "baseColorTexture.index is -2")
    g = triangle(); g["extras"] = {"count": -1, "bufferView": -9}
    gltf("negative_in_extras_ok.gltf", g, 0, "1 triangles")
    # GLB container
    g = triangle(); del g["buffers"][0]["uri"]
    blob = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<3H", 0, 1, 2) + b"\0\0"
    raw("glb_ok.glb", glb(g, blob), 0, "1 triangles")
    for version in (0, 3, 0xFFFFFFFF):
        raw("glb_version_%d.glb" % version, glb(g, blob, version=version), 1,
            "is a GLB container of version %d, but Voltex reads version 2 only" % version)
    raw("glb_version_1.glb", glb(g, blob, version=1), 1, GLTF1)  # binary glTF 1.0
    raw("glb_length_past_file.glb", glb(g, blob, length=2**31), 1, "GLB header says 2147483648 bytes")
    raw("glb_length_5.glb", glb(g, blob, length=5), 1, "GLB header says 5 bytes, less than the 20-byte header")
    raw("glb_json_past_file.glb", glb(g, blob, json_len=2**31), 1, "runs past the end of the file")
    raw("glb_json_len_ffff.glb", glb(g, blob, json_len=0xFFFFFFFF), 1, "runs past the end of the file")
    raw("glb_first_chunk_bin.glb", glb(g, blob, json_type=b"BIN\0"), 1, "first chunk is not JSON")
    raw("glb_header_only.glb", b"glTF\x02\0\0\0\x0c\0\0\0", 1, "shorter than its 20-byte header")
    raw("glb_magic_only.glb", b"glTF", 1, "shorter than its 20-byte header")
    raw("glb_bin_chunk_huge.glb", glb(g, blob)[:-len(blob) - 8] +
        struct.pack("<I", 2**31) + b"BIN\0" + blob, 1, "")
    rows[-1] = (rows[-1][0], "scene", "1", "glb_bin_chunk_huge.glb: ")
    # degenerate geometry
    gltf("degenerate_point.gltf", triangle((1, 1, 1) * 3), 1, "all 1 triangles are degenerate")
    gltf("degenerate_collinear.gltf", triangle((0, 0, 0, 1, 1, 1, 2, 2, 2)), 1, "are degenerate (zero area)")
    g = triangle(); g["accessors"][1]["count"] = 3
    blob = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<3H", 0, 0, 0) + b"\0\0"
    g["buffers"][0] = {"byteLength": len(blob), "uri": data_uri(blob)}
    gltf("degenerate_repeated_index.gltf", g, 1, "are degenerate")
    g = triangle(); g["nodes"][0]["scale"] = [0, 0, 0]
    gltf("degenerate_zero_scale_node.gltf", g, 1, "")
    rows[-1] = (rows[-1][0], "scene", "0", "1 triangles")  # the mesh has area; the node hides it
    # cameras and lights
    def with_camera(yfov=0.8, scale=None, rotation=None):
        g = triangle()
        g["cameras"] = [{"type": "perspective", "perspective": {"yfov": yfov, "znear": 0.1}}]
        node = {"camera": 0, "translation": [0, 0, 5]}
        if scale: node["scale"] = scale
        g["nodes"].append(node); g["scenes"][0]["nodes"].append(1)
        return g
    gltf("camera_yfov_zero.gltf", with_camera(0), 0, "camera 0 has yfov 0.000000, outside (0, pi); using 50 degrees")
    gltf("camera_yfov_negative.gltf", with_camera(-1), 0, "outside (0, pi)")
    gltf("camera_yfov_4.gltf", with_camera(4), 0, "outside (0, pi)")
    gltf("camera_zero_scale.gltf", with_camera(scale=[0, 0, 0]), 0, "with a zero-scale transform")
    gltf("camera_flat_scale.gltf", with_camera(scale=[1, 1, 0]), 0, "with a zero-scale transform")
    def with_ortho(**mag):
        g = with_camera(); g["cameras"][0] = {"type": "orthographic", "orthographic": dict(mag, znear=0, zfar=9)}
        return g
    gltf("camera_ortho_zero_mag.gltf", with_ortho(xmag=0, ymag=1), 0,
         "camera 0 is orthographic with xmag 0.000000 and ymag 1.000000, but both must be finite and non-zero")
    gltf("camera_ortho_missing_mag.gltf", with_ortho(), 1, "'xmag' property is missing")  # tinygltf's check
    g = with_camera(); g["cameras"][0] = {"type": "fisheye"}
    gltf("camera_unknown_type.gltf", g, 1, 'Invalid camera type: "fisheye"')
    g = triangle(); g["extensionsUsed"] = ["KHR_lights_punctual"]
    g["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "directional"}]}}
    g["nodes"].append({"scale": [0, 0, 0], "extensions": {"KHR_lights_punctual": {"light": 0}}})
    g["scenes"][0]["nodes"].append(1)
    gltf("light_zero_scale.gltf", g, 0, "places light 0 with a zero-scale transform")
    # a DAG that places one point light 2^17 times: each visit would be a shadowed light
    g = triangle(); g["extensionsUsed"] = ["KHR_lights_punctual"]; n = 17
    g["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "point"}]}}
    g["nodes"] += [{"children": [i + 2, i + 2]} for i in range(n)]
    g["nodes"].append({"extensions": {"KHR_lights_punctual": {"light": 0}}})
    g["scenes"][0]["nodes"].append(1)
    gltf("dag_2e17_point_lights.gltf", g, 1, "more than 65536 point and spot lights, the limit")
    # non-finite and overflowing transforms and positions
    g = triangle(); g["nodes"] = [{"scale": [1e38] * 3, "children": [1]}, {"scale": [1e38] * 3, "mesh": 0}]
    gltf("transform_product_overflow.gltf", g, 1, "node 1's world transform overflows")
    g = triangle(); g["nodes"][0]["translation"] = [3e38, 0, 0]; g["nodes"][0]["scale"] = [1e38] * 3
    gltf("transform_scale_1e38.gltf", g, 1, "overflow")
    g = triangle(); g["nodes"][0]["scale"] = [1e39, 1, 1]
    gltf("transform_scale_float_overflow.gltf", g, 1, "node 0 has a non-finite transform")
    g = triangle(); g["nodes"][0]["matrix"] = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1e300, 0, 0, 1]
    gltf("transform_matrix_1e300.gltf", g, 1, "node 0 has a non-finite transform")
    gltf("positions_1e38.gltf", triangle((0, 0, 0, 1e38, 0, 0, 0, 1e38, 0)), 1, "above the limit of 1e18")
    g = triangle((0, 0, 0, 1e30, 0, 0, 0, 1e30, 0)); g["nodes"][0]["scale"] = [1e10] * 3
    gltf("positions_times_scale_overflow.gltf", g, 1, "overflow")
    g = triangle((0, 0, 0, 1e20, 0, 0, 0, 1e20, 0))
    gltf("positions_1e20.gltf", g, 1, "above the limit of 1e18")
    g = triangle(); g["nodes"][0]["translation"] = [1e25, 0, 0]
    gltf("translation_1e25.gltf", g, 1, "above the limit of 1e18")
    gltf("positions_nan.gltf", triangle((0, 0, 0, float("nan"), 0, 0, 0, 1, 0)), 1, "")
    rows[-1] = (rows[-1][0], "scene", "1", "positions_nan.gltf: ")
    raw("not_json.gltf", "this is not json", 1, "not_json.gltf: ")
    raw("json_array.gltf", "[1,2,3]", 1, "its JSON is not an object")
    raw("truncated_json.gltf", json.dumps(triangle())[:200], 1, "truncated_json.gltf: ")

    # ---- 5. OBJ: face size, triangulation ----------------------------------------------
    raw("obj_face_100k.obj", quad + "f" + " 1 2 3" * 33334 + "\n", 1,
        "line 8: face has 100002 vertices, above the limit of 255 per face")
    raw("obj_face_256.obj", "".join("v %d %d 0\n" % (i % 16, i // 16) for i in range(256)) +
        "f " + " ".join(str(i + 1) for i in range(256)) + "\n", 1, "face has 256 vertices")
    import math
    star = []
    for i in range(254):
        r = 1.0 if i % 2 == 0 else 0.3
        a = 2 * math.pi * i / 254
        star.append("v %.6f %.6f 0\n" % (r * math.cos(a), r * math.sin(a)))
    raw("obj_concave_star_254.obj", "".join(star) + "f " + " ".join(str(i + 1) for i in range(254)) + "\n",
        0, "252 triangles")
    raw("obj_all_degenerate.obj", "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\nf 3 2 1\n", 1,
        "all 2 triangles are degenerate")
    raw("obj_same_vertex.obj", "v 1 1 1\nf 1 1 1\n", 1, "are degenerate")
    raw("obj_coords_1e30.obj", "v 0 0 0\nv 1e30 0 0\nv 0 1e30 0\nf 1 2 3\n", 1, "above the limit of 1e18")
    raw("obj_coords_inf.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n", 1, "malformed number 'inf'")
    raw("obj_coords_1e39.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n", 1, "vertex 1 has a non-finite position")
    raw("obj_nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", 1, "malformed number 'nan'")
    raw("obj_index_zero.obj", quad + "f 0 1 2\n", 1, "face vertex index '0' is malformed or out of range")
    raw("obj_index_2e40.obj", quad + "f 1 2 1099511627776\n", 1, "'1099511627776' is malformed or out of range")
    raw("obj_index_neg_big.obj", quad + "f -1 -2 -99\n", 1, "'-99' is malformed or out of range")
    raw("obj_index_overflow.obj", quad + "f 1 2 99999999999999999999999\n", 1, "is malformed or out of range")
    raw("obj_vt_out_of_range.obj", quad + "f 1/9 2/1 3/1\n", 1, "texture coordinate index '9'")
    raw("obj_vn_out_of_range.obj", quad + "f 1//4 2//1 3//1\n", 1, "normal index '4'")
    raw("obj_vertex_short.obj", "v 1 2\nv 0 0 0\nv 1 0 0\nf 1 2 3\n", 1, "line 1: vertex needs 3 numbers")
    raw("obj_no_faces.obj", quad, 1, "contains no triangles")
    raw("obj_face_two.obj", quad + "f 1 2\n", 1, "contains no triangles")
    raw("obj_binary_garbage.obj", bytes(range(256)) * 4, 1, "")
    rows[-1] = (rows[-1][0], "scene", "1", "obj_binary_garbage.obj: ")
    # tinyobjloader's skin weights ("vw"): it converted a joint of 1e40 to int unchecked (UBSan,
    # found by fuzz_obj); Voltex skins no OBJ, so the lines are ignored, with a warning.
    raw("obj_fuzz_vw_huge_joint.obj", base64.b64decode(
        "ICh0aWNlcyn///90aSn///9oLgptdGxsMCAw/2guCm10bGwwIDAgMQp2dyAodGljZWguiv////Blcyn/////////"
        "////////////////////////////dGljZXMp////aC4KbXRsbDAgMCAxCnZ3ICh0aWNlaGxsMCAwIDEKdncgKCAx"
        "CnZ3ICh0dGkp////aC4KbXRsbDAgMP9oLgptdGxsMCAwIDEKdncgKHRpY2VoLor////wZXMp////////////////"
        "/////////zc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3"
        "Nzc3Nzc3byA3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3Nzc3////////////dGljZXMp"
        "////aC4KbXRsbP//////////+///////////dGljZXMpRkZGRkZGRkZGRkZGRkZGRkZGRkZGRkZGRkZGRkZGRkZG"
        "RkZGRkZGRkZGRkZGRkZGRkZGRkZGRkYp////aDAgMQp2dyAoI3RpY2V2dzQK"), 1, "contains no triangles")
    raw("obj_vertex_weights.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvw 1 0 0.5 1 0.5\nvw 2 1e40 1\nf 1 2 3\n", 0,
        "its 2 vertex-weight statements (vw, tinyobjloader's skinning extension) are ignored")
    # Lone "\r" line ends (classic Mac OS): tinyobjloader ends lines there, so the pre-scan must
    # too -- it saw one line, and the statements reached tinyobjloader unchecked.
    raw("obj_cr_line_ends_vw.obj", "o x\rv 0 0 0\rv 1 0 0\rv 0 1 0\rvw 1 1e40 1\rf 1 2 3\r", 0,
        "its 1 vertex-weight statements (vw, tinyobjloader's skinning extension) are ignored")
    raw("obj_cr_line_ends_bad_face.obj", "o x\rv 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 9\r", 1,
        "line 5: face vertex index '9' is malformed or out of range (3 defined)")
    raw("obj_concave_u.obj", "v 0 0 0\nv 3 0 0\nv 3 3 0\nv 2 3 0\nv 2 1 0\nv 1 1 0\nv 1 3 0\nv 0 3 0\n"
        "f 1 2 3 4 5 6 7 8\n", 0, "6 triangles")
    raw("obj_self_intersecting.obj", "v 0 0 0\nv 1 1 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\n", 0, "2 triangles")
    raw("obj_many_faces_ok.obj", quad + "f 1 2 3 4\n" * 2000, 0, "4000 triangles")
    raw("obj_mtl_huge_map.obj", "mtllib obj_mtl_huge_map.mtl\n%susemtl m\nf 1/1 2/2 3/3\n" % quad, 0,
        "above the limit of 16384 texels per side")
    raw("obj_mtl_huge_map.mtl", "newmtl m\nmap_Kd obj_wide.png\n", 0, ""); rows.pop()
    raw("obj_wide.png", png(16400, 1), 1, "above the limit of 16384 texels per side", "png")

    # ---- images through the readers ------------------------------------------------------
    raw("png_ok.png", png(3, 2), 0, "3x2 PNG", "png")
    raw("png_20000x1.png", png(20000, 1), 1, "is 20000x1, above the limit of 16384 texels per side", "png")
    raw("png_header_2e31.png", png(2**31 - 1, 1, rows_data=b""), 1, "cannot decode image", "png")
    raw("png_header_16384sq_no_data.png", png(16384, 16384, rows_data=b""), 1, "cannot decode image", "png")
    raw("png_zero_width.png", png(0, 5, rows_data=b""), 1, "cannot decode image", "png")
    raw("png_truncated.png", png(64, 64)[:60], 1, "cannot decode image", "png")
    raw("png_not_png.png", "GIF89a....", 1, "cannot decode image", "png")
    raw("png_bad_bit_depth.png", png(2, 2, bit_depth=7), 1, "cannot decode image", "png")
    raw("png_bad_color_type.png", png(2, 2, color_type=5), 1, "cannot decode image", "png")
    for i, (plte, trns) in enumerate([(b"", None), (b"\0" * 5, None), (None, None),
                                      (b"\0" * 900, None), (b"\0\0\0", b"\0" * 9)]):
        raw("png_paletted_%d.png" % i, png(2, 2, color_type=3, plte=plte, trns=trns), 1,
            "cannot decode image (", "png")
    # An empty IDAT before the data (valid; stb did memcpy(NULL, p, 0), a UBSan report).
    ok = png(3, 2)
    at = ok.index(b"IDAT") - 4
    raw("png_empty_first_idat.png", ok[:at] + struct.pack(">I", 0) + b"IDAT" +
        struct.pack(">I", zlib.crc32(b"IDAT")) + ok[at:], 0, "3x2 PNG", "png")
    # An IDAT longer than the file: stb grew its buffer to the declared length first (2 GiB for
    # the fuzz input's 2^30, libFuzzer's out-of-memory), so each chunk's data must fit.
    raw("png_fuzz_idat_2e30.png", base64.b64decode(
        "iVBORw0KGgoAAAANSUhEUgAAAAMAAAkCCAIAAAASFvFNAAAAAElEQVQ1rwYeAAAADklEQVR42mNoAAGAAWDgAgAAABIW"
        "8U1AAAAASURBVDWvBoI="), 1,
        "PNG chunk IDAT claims 1073741824 bytes, more than the 4 left in the file", "png")
    raw("png_idat_past_end.png", ok[:at] + struct.pack(">I", 1000) + ok[at + 4:], 1,
        "PNG chunk IDAT claims 1000 bytes, more than the", "png")
    # JPEG Huffman tables whose 16 counts add up to more than 256 codes (stb wrote past its
    # 257-entry size list): the fuzz input, and a well-formed DHT segment with 16 x 255.
    raw("jpeg_fuzz_dht_overflow.jpg", base64.b64decode("///////Y/8TExAAAAQLExP///+//AA=="), 1,
        "a JPEG Huffman table defines 1654 codes, more than the 256 allowed", "png")
    raw("jpeg_dht_4080_codes.jpg", b"\xff\xd8\xff\xc4" + struct.pack(">H", 19) + b"\x00" +
        b"\xff" * 16 + b"\xff\xd9", 1,
        "a JPEG Huffman table defines 4080 codes, more than the 256 allowed", "png")
    raw("png_idat_garbage.png", png(4, 4)[:41] + b"garbage" + png(4, 4)[48:], 1, "cannot decode image", "png")
    # TGA and BMP: stb reads zeros past the end and decodes every pixel the header claims
    # X, so the header's pixels
    # must fit in the file (at most 128 per byte).
    def tga(w, h, image_type=2, bpp=24, body=b""):
        return struct.pack("<BBBHHBHHHHBB", 0, 0, image_type, 0, 0, 0, 0, 0, w, h, bpp, 0) + body
    def bmp(w, h, bpp=24, body=b""):
        dib = struct.pack("<IiiHHIIiiII", 40, w, h, 1, bpp, 0, len(body), 2835, 2835, 0, 0)
        return b"BM" + struct.pack("<IHHI", 54 + len(body), 0, 0, 54) + dib + body
    raw("tga_ok.tga", tga(2, 2, body=bytes(range(12))), 0, "2x2 PNG, 3 channels", "png")
    raw("tga_rle_16384sq_no_data.tga", tga(16384, 16384, 10, 32, b"\xff\0\0\0\0"), 1,
        "the TGA/BMP header claims 16384x16384 pixels, more than its 23 bytes can hold", "png")
    raw("tga_raw_16384sq_no_data.tga", tga(16384, 16384), 1,
        "the TGA/BMP header claims 16384x16384 pixels, more than its 18 bytes can hold", "png")
    raw("tga_fuzz_rle_6666x16130.tga",
        base64.b64decode("FQAKMjAKAIlQTkcNChoCPyBgggD/QAAAQA=="), 1,
        "the TGA/BMP header claims 6666x16130 pixels, more than its 25 bytes can hold", "png")
    raw("bmp_ok.bmp", bmp(1, 1, body=b"\1\2\3\0"), 0, "1x1 PNG, 3 channels", "png")
    raw("bmp_16384sq_no_data.bmp", bmp(16384, 16384), 1,
        "the TGA/BMP header claims 16384x16384 pixels, more than its 54 bytes can hold", "png")
    pfm_ok = b"PF\n2 1\n-1.0\n" + struct.pack("<6f", 1, 2, 3, 4, 5, 6)
    raw("pfm_ok.pfm", pfm_ok, 0, "2x1 PFM", "pfm")
    for name, header, frag in [
            ("pfm_huge_dims", b"PF\n999999999 999999999\n-1.0\n", "above the limit of 268435456 pixels"),
            ("pfm_16385sq", b"PF\n16385 16385\n-1.0\n", "above the limit of"),
            ("pfm_truncated", b"PF\n100 100\n-1.0\n" + b"\0" * 40, "raster is truncated"),
            ("pfm_zero_width", b"PF\n0 5\n-1.0\n", "width and height must be positive"),
            ("pfm_negative_height", b"PF\n5 -5\n-1.0\n", "width and height must be positive"),
            ("pfm_ten_digit_width", b"PF\n1234567890 1\n-1.0\n", "width and height must be positive"),
            ("pfm_zero_scale", b"PF\n1 1\n0\n" + b"\0" * 12, "scale must be a non-zero number"),
            ("pfm_nan_scale", b"PF\n1 1\nnan\n" + b"\0" * 12, "scale must be a non-zero number"),
            ("pfm_no_raster", b"PF\n1 1\n-1.0", "no raster after the scale"),
            ("pfm_bad_magic", b"P6\n1 1\n255\n\0\0\0", "not a PFM file"),
            ("pfm_only_magic", b"PF", "width and height must be positive"),
            ("pfm_gray_truncated", b"Pf\n4 4\n1.0\n" + b"\0" * 8, "raster is truncated")]:
        raw(name + ".pfm", header, 1, frag, "pfm")

    # ---- 5. material attributes and textures (issue 11) ---------------------------------------
    uv = struct.pack("<6f", 0, 0, 1, 0, 0, 1)
    g = with_attribute(triangle(), "TANGENT", struct.pack("<9f", 1, 0, 0, 1, 0, 0, 1, 0, 0), 5126, "VEC3", 3)
    gltf("tangent_vec3.gltf", g, 1, "TANGENT) has 3 components per element, expected 4")
    g = textured(data_uri(png(1, 1), "image/png"))  # normal-mapped, so its tangents are read
    g["materials"][0]["normalTexture"] = {"index": 0}
    g = with_attribute(g, "TANGENT", struct.pack("<12f", *([0, 0, 0, 1] * 3)), 5126, "VEC4", 3)
    gltf("tangent_zero.gltf", g, 0, "TANGENT value(s) that are zero, not finite or parallel to the normal")
    g = with_attribute(triangle(), "COLOR_0", struct.pack("<6f", 1, 0, 0, 0, 1, 0), 5126, "VEC3", 2)
    gltf("color_0_count_mismatch.gltf", g, 1, "has 2 COLOR_0 values for 3 positions")
    g = with_attribute(triangle(), "COLOR_0", struct.pack("<12f", *([1, 0, 0, 1] * 3)), 5126, "VEC4", 2**30)
    gltf("color_0_count_2e30.gltf", g, 1, "above its 3 positions")
    g = with_attribute(triangle(), "COLOR_0", struct.pack("<6f", 1, 0, 0, 0, 1, 0), 5126, "VEC2", 3)
    gltf("color_0_vec2.gltf", g, 1, "expected 3 (RGB) or 4 (RGBA)")
    g = with_attribute(triangle(), "COLOR_0", bytes(12), 5120, "VEC4", 3, normalized=True)
    gltf("color_0_signed_byte.gltf", g, 1, "but colours are float, unsigned byte or unsigned short")
    g = with_attribute(triangle(), "TEXCOORD_1", uv[:16], 5126, "VEC2", 3)
    gltf("texcoord_1_short.gltf", g, 1, "accessor 2 reads past the end of buffer view 2")
    # JSON has no NaN: a bare NaN and an overflowing 1e999 are parse errors; 1e300 is a double
    # but an infinite float; a string is the wrong type.
    raw("texture_transform_nan.gltf", textured_transform('{"rotation":NaN}'), 1, "invalid literal")
    raw("texture_transform_1e999.gltf", textured_transform('{"offset":[0,1e999]}'), 1,
        "number overflow parsing '1e999'")
    raw("texture_transform_1e300.gltf", textured_transform('{"offset":[0,1e300],"scale":[2,2]}'), 0,
        "KHR_texture_transform whose offset, rotation or scale is not finite as a float")
    raw("texture_transform_string.gltf", textured_transform('{"rotation":"NaN"}'), 1,
        "KHR_texture_transform.rotation is a string, but glTF 2.0 requires a number")
    raw("texture_transform_scale_3.gltf", textured_transform('{"scale":[1,2,3]}'), 1,
        "KHR_texture_transform.scale has 3 elements, but glTF 2.0 requires 2")
    raw("texture_transform_texcoord_5.gltf", textured_transform('{"texCoord":5}'), 0,
        "samples TEXCOORD_5; Voltex reads sets 0 and 1, so it samples TEXCOORD_0")
    raw("texture_transform_texcoord_neg.gltf", textured_transform('{"texCoord":-1}'), 1, "must not be negative")
    g = textured(data_uri(png(1, 1), "image/png"))
    g["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = 1
    gltf("texcoord_1_missing.gltf", g, 0, "has no TEXCOORD_1, which its material (0) samples; TEXCOORD_0 is used")
    g = textured(data_uri(png(1, 1), "image/png")); g["textures"][0]["sampler"] = 3
    gltf("sampler_missing.gltf", g, 1, "texture 0 refers to missing sampler 3")
    g = textured(data_uri(png(1, 1), "image/png")); g["textures"][0]["sampler"] = 0
    g["samplers"] = [{"wrapS": 1234, "minFilter": 7, "magFilter": 9987}]
    gltf("sampler_bad_enums.gltf", g, 0, "sampler 0 has unknown wrapS 1234; using REPEAT")
    g = triangle(); g["materials"] = [{"alphaMode": "CUTOUT", "alphaCutoff": -1,
                                       "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": -3}}}]
    g["meshes"][0]["primitives"][0]["material"] = 0
    gltf("material_bad_alpha.gltf", g, 0, "has alphaMode 'CUTOUT', not OPAQUE, MASK or BLEND")
    g = textured(data_uri(png(1, 1), "image/png"))
    g["materials"][0]["normalTexture"] = {"index": 0, "scale": 1}
    g["meshes"][0]["primitives"][0]["material"] = 0
    g = with_attribute(g, "TEXCOORD_0", uv, 5126, "VEC2", 3)
    gltf("normal_map_generated_tangents_ok.gltf", g, 0, "1 triangles")
    # OBJ + MTL: the new material statements and vertex colours.
    def obj_with_mtl(name, mtl, code, fragment, vertices=None):
        raw(name + ".mtl", "newmtl m\n" + mtl, 0, ""); rows.pop()
        write_obj(name + ".obj", "mtllib %s.mtl\n%susemtl m\nf 1/1 2/2 3/3\n" % (name, vertices or quad), code, fragment)
    obj_with_mtl("obj_map_d_dev_zero", "map_Kd png_ok.png\nmap_d /dev/zero\n", 0,
                 "/dev/zero': is a character device, not a regular file; its material is drawn without its alpha map")
    obj_with_mtl("obj_bump_directory", "map_Bump directory.gltf\n", 0, "is a directory")
    obj_with_mtl("obj_map_ke_garbage", "map_Ke png_not_png.png\n", 0, "cannot decode image")
    obj_with_mtl("obj_bump_huge", "bump obj_wide.png\n", 0, "above the limit of 16384 texels per side")
    obj_with_mtl("obj_texopt_nan", "map_Kd -s nan nan 1 -o inf 0 0 png_ok.png\n", 0, "1 textures")
    obj_with_mtl("obj_d_zero", "Kd 1 1 1\nd 0\n", 0, "fully transparent; it is drawn opaque")
    obj_with_mtl("obj_norm_no_uvs", "norm png_ok.png\n", 0, "1 textures",
                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 0 0\nvt 0 0\n")
    raw("obj_vertex_colors_partial.obj", "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0 0 1\nf 1 2 3\n", 0, "1 triangles")
    raw("obj_vertex_colors_nan.obj", "v 0 0 0 nan 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n", 1,
        "malformed number 'nan' in a vertex")
    raw("obj_vertex_colors_1e30.obj", "v 0 0 0 1e30 -5 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n", 0, "1 triangles")

    with open(out("manifest.tsv"), "w") as f:
        f.write("# file\tmode\texit\tfragment  (written by generate.py; see its docstring)\n")
        for row in rows:
            assert "\t" not in "".join(row) and "\n" not in "".join(row), row
            f.write("\t".join(row) + "\n")
    print("%d cases" % len(rows))


if __name__ == "__main__":
    main()
