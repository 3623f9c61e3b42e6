#!/usr/bin/env python3
"""Writes the small glTF files of tests/animation/test_gltf.cpp (run from anywhere; the files are
committed, so this only documents how they were made and remakes them).

A two-joint arm ("root" → "tip") skinning one triangle, with an animation rotating "tip" (LINEAR)
and translating "root" (CUBICSPLINE), and a STEP scale channel, in three containers (.gltf + .bin,
.gltf with a data URI, .glb); then broken variants, one per error class the reader reports."""
import base64, copy, json, math, os, struct

HERE = os.path.dirname(os.path.abspath(__file__))


def f32(*v): return struct.pack('<%df' % len(v), *v)


def pad4(b, fill=b'\0'): return b + fill * ((4 - len(b) % 4) % 4)


def build():
    chunks, views, accessors = [], [], []

    def add(data, comp, typ, count, target=None, minmax=None, normalized=False):
        offset = sum(len(c) for c in chunks)
        chunks.append(pad4(data))
        view = {"buffer": 0, "byteOffset": offset, "byteLength": len(data)}
        if target: view["target"] = target
        views.append(view)
        acc = {"bufferView": len(views) - 1, "componentType": comp, "count": count, "type": typ}
        if normalized: acc["normalized"] = True
        if minmax: acc["min"], acc["max"] = minmax
        accessors.append(acc)
        return len(accessors) - 1

    pos = add(f32(0, 0, 0, 0.1, 0, 0, 0, 1, 0), 5126, "VEC3", 3, 34962, ([0, 0, 0], [0.1, 1, 0]))
    joints = add(bytes([0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0]), 5121, "VEC4", 3, 34962)
    weights = add(f32(1, 0, 0, 0, 0.5, 0.5, 0, 0, 1, 0, 0, 0), 5126, "VEC4", 3, 34962)
    # rest: root at origin, tip at (0, 0.5, 0); inverse binds = inverse rest world matrices
    ibm = add(f32(*([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1] + [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -0.5, 0, 1])),
              5126, "MAT4", 2)
    times = add(f32(0, 0.5, 1.0), 5126, "SCALAR", 3, None, ([0], [1.0]))
    s = math.sin(0.4)
    c = math.cos(0.4)
    rot = add(f32(0, 0, 0, 1, 0, 0, s, c, 0, 0, 0, 1), 5126, "VEC4", 3)
    # cubic translation: in-tangent, value, out-tangent per key
    cub = add(f32(0, 0, 0, 0, 0, 0, 0.2, 0, 0,
                  0.2, 0, 0, 0.1, 0, 0, 0.2, 0, 0,
                  0, 0, 0, 0.2, 0, 0, 0, 0, 0), 5126, "VEC3", 9)
    step_times = add(f32(0, 0.75), 5126, "SCALAR", 2, None, ([0], [0.75]))
    scale = add(f32(1, 1, 1, 1.5, 1.5, 1.5), 5126, "VEC3", 2)
    binary = b''.join(chunks)
    gltf = {
        "asset": {"version": "2.0", "generator": "make_test_files.py"},
        "scene": 0, "scenes": [{"nodes": [0, 2]}],
        "nodes": [{"name": "root", "children": [1]},
                  {"name": "tip", "translation": [0, 0.5, 0]},
                  {"name": "skinned", "mesh": 0, "skin": 0}],
        "meshes": [{"name": "triangle", "primitives": [{"attributes": {"POSITION": pos, "JOINTS_0": joints, "WEIGHTS_0": weights}}]}],
        "skins": [{"name": "arm", "joints": [0, 1], "inverseBindMatrices": ibm}],
        "animations": [{"name": "wave", "samplers": [
            {"input": times, "output": rot, "interpolation": "LINEAR"},
            {"input": times, "output": cub, "interpolation": "CUBICSPLINE"},
            {"input": step_times, "output": scale, "interpolation": "STEP"}],
            "channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}},
                         {"sampler": 1, "target": {"node": 0, "path": "translation"}},
                         {"sampler": 2, "target": {"node": 1, "path": "scale"}}]}],
        "accessors": accessors, "bufferViews": views,
        "buffers": [{"byteLength": len(binary)}],
    }
    return gltf, binary


def write_json(name, doc):
    with open(os.path.join(HERE, name), 'w') as f:
        json.dump(doc, f, indent=1)
        f.write('\n')


def glb(doc, binary):
    j = pad4(json.dumps(doc, separators=(',', ':')).encode(), b' ')
    b = pad4(binary)
    out = struct.pack('<III', 0x46546C67, 2, 12 + 8 + len(j) + 8 + len(b))
    out += struct.pack('<II', len(j), 0x4E4F534A) + j + struct.pack('<II', len(b), 0x004E4942) + b
    return out


def png_pixel(r, g, b):
    """A valid 1×1 RGB PNG."""
    import zlib

    def chunk(kind, data):
        return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = zlib.compress(bytes([0, r, g, b]))
    return (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 1, 1, 8, 2, 0, 0, 0)) +
            chunk(b'IDAT', raw) + chunk(b'IEND', b''))


def ibm_index(doc):
    return doc["skins"][0]["inverseBindMatrices"]


def main():
    doc, binary = build()
    with open(os.path.join(HERE, 'arm.bin'), 'wb') as f:
        f.write(binary)
    ext = copy.deepcopy(doc)
    ext["buffers"][0]["uri"] = "arm.bin"
    write_json('arm.gltf', ext)
    embedded = copy.deepcopy(doc)
    embedded["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(binary).decode()
    write_json('arm_embedded.gltf', embedded)
    data = glb(doc, binary)
    with open(os.path.join(HERE, 'arm.glb'), 'wb') as f:
        f.write(data)

    # --- bad files ---
    with open(os.path.join(HERE, 'bad_truncated.glb'), 'wb') as f:
        f.write(data[:len(data) * 2 // 3])
    with open(os.path.join(HERE, 'bad_short.bin'), 'wb') as f:
        f.write(binary[:len(binary) // 2])
    short = copy.deepcopy(ext)
    short["buffers"][0]["uri"] = "bad_short.bin"
    write_json('bad_corrupt_bin.gltf', short)
    missing = copy.deepcopy(ext)
    missing["buffers"][0]["uri"] = "does_not_exist.bin"
    write_json('bad_missing_bin.gltf', missing)
    draco = copy.deepcopy(embedded)
    draco["extensionsUsed"] = ["KHR_draco_mesh_compression"]
    draco["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    write_json('bad_draco_required.gltf', draco)
    no_ibm = copy.deepcopy(embedded)
    del no_ibm["skins"][0]["inverseBindMatrices"]
    write_json('bad_skin_without_ibm.gltf', no_ibm)
    oob = copy.deepcopy(embedded)
    oob["accessors"][0]["count"] = 1000
    write_json('bad_accessor_out_of_bounds.gltf', oob)
    cycle = copy.deepcopy(embedded)
    cycle["nodes"][1]["children"] = [0]
    write_json('bad_node_cycle.gltf', cycle)
    times = copy.deepcopy(doc)
    # decreasing key times: overwrite the first time accessor's bytes in a copy of the buffer
    t = doc["accessors"][4]
    off = doc["bufferViews"][t["bufferView"]]["byteOffset"]
    bad_binary = binary[:off] + f32(0, 0.8, 0.4) + binary[off + 12:]
    times["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(bad_binary).decode()
    write_json('bad_animation_times.gltf', times)
    # rotations as normalized SHORT (allowed for rotation outputs by the core spec)
    quantized = copy.deepcopy(doc)
    r = doc["accessors"][5]
    roff = doc["bufferViews"][r["bufferView"]]["byteOffset"]
    rvals = struct.unpack('<12f', binary[roff:roff + 48])
    shorts = struct.pack('<12h', *[round(v * 32767) for v in rvals])
    qbinary = binary + pad4(shorts)
    quantized["bufferViews"].append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(shorts)})
    quantized["accessors"].append({"bufferView": len(quantized["bufferViews"]) - 1, "componentType": 5122,
                                   "normalized": True, "count": 3, "type": "VEC4"})
    quantized["animations"][0]["samplers"][0]["output"] = len(quantized["accessors"]) - 1
    quantized["buffers"][0] = {"byteLength": len(qbinary),
                               "uri": "data:application/octet-stream;base64," + base64.b64encode(qbinary).decode()}
    write_json('arm_quantized.gltf', quantized)
    # two arms (two skins, no shared joint) under one "stage" node: two characters of one file
    two = copy.deepcopy(embedded)
    two["nodes"] = [{"name": "stage", "children": [1, 3]},
                    {"name": "root", "children": [2]}, {"name": "tip", "translation": [0, 0.5, 0]},
                    {"name": "root", "children": [4], "translation": [1, 0, 0]}, {"name": "tip", "translation": [0, 0.5, 0]},
                    {"name": "left_mesh", "mesh": 0, "skin": 0}, {"name": "right_mesh", "mesh": 0, "skin": 1}]
    two["scenes"] = [{"nodes": [0, 5, 6]}]
    two["skins"] = [{"name": "left", "joints": [1, 2], "inverseBindMatrices": ibm_index(doc)},
                    {"name": "right", "joints": [3, 4], "inverseBindMatrices": ibm_index(doc)}]
    anim = two["animations"][0]
    anim["channels"].append({"sampler": 0, "target": {"node": 4, "path": "rotation"}})
    for ch in anim["channels"][:3]:
        ch["target"]["node"] = {0: 1, 1: 2}[ch["target"]["node"]]
    write_json('two_arms.gltf', two)
    # textures: a PNG in a data URI (base colour) and one in an external file (emissive)
    with open(os.path.join(HERE, 'pixel.png'), 'wb') as f:
        f.write(png_pixel(255, 160, 0))
    textured = copy.deepcopy(doc)
    uv = f32(0, 0, 1, 0, 0, 1)
    tbinary = binary + pad4(uv)
    textured["bufferViews"].append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(uv), "target": 34962})
    textured["accessors"].append({"bufferView": len(textured["bufferViews"]) - 1, "componentType": 5126,
                                  "count": 3, "type": "VEC2"})
    prim = textured["meshes"][0]["primitives"][0]
    prim["attributes"]["TEXCOORD_0"] = len(textured["accessors"]) - 1
    prim["material"] = 0
    textured["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(png_pixel(40, 90, 200)).decode()},
                          {"uri": "pixel.png"}]
    textured["samplers"] = [{"magFilter": 9729, "minFilter": 9729}]
    textured["textures"] = [{"source": 0, "sampler": 0}, {"source": 1, "sampler": 0}]
    textured["materials"] = [{"name": "painted", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}},
                              "emissiveTexture": {"index": 1}, "emissiveFactor": [1, 1, 1]}]
    textured["buffers"][0] = {"byteLength": len(tbinary),
                              "uri": "data:application/octet-stream;base64," + base64.b64encode(tbinary).decode()}
    write_json('arm_textured.gltf', textured)
    with open(os.path.join(HERE, 'bad_syntax.gltf'), 'w') as f:
        f.write('{\n  "asset": {"version": "2.0"},\n  "nodes": [ {"name": "a",, } ]\n}\n')


if __name__ == '__main__':
    main()
