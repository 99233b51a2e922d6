#!/usr/bin/env python3
"""Writes the seed corpus of the gltf_load fuzz target into fuzz/corpus/gltf_load/.

Seeds are small, valid and self-contained (no external files: the fuzz target writes one
file into an empty folder):
  seed-box.glb            assets/gltf-samples/Box as a GLB (its .bin as the BIN chunk)
  seed-box-datauri.gltf   the same as .gltf with the buffer as a base64 data: URI
  seed-textured.glb       one textured quad: a 2x2 PNG in a buffer view, sampler, camera,
                          KHR_lights_punctual point light, node hierarchy with TRS
  seed-sparse-strip.gltf  a triangle strip with u8 indices and a sparse POSITION accessor
Run from anywhere: python3 fuzz/make_seeds.py
"""
import base64
import json
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
OUT = os.path.join(HERE, "corpus", "gltf_load")


def compact(doc):
    return json.dumps(doc, separators=(",", ":")).encode()


def glb(doc, bin_data):
    js = compact(doc)
    js += b" " * (-len(js) % 4)
    bin_data = bin_data + b"\0" * (-len(bin_data) % 4)
    chunks = struct.pack("<II", len(js), 0x4E4F534A) + js
    if bin_data:
        chunks += struct.pack("<II", len(bin_data), 0x004E4942) + bin_data
    return struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks


def png(width, height, rgba_rows):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    raw = b"".join(b"\0" + row for row in rgba_rows)
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def box():
    gltf_dir = os.path.join(ROOT, "assets", "gltf-samples", "Box", "glTF")
    with open(os.path.join(gltf_dir, "Box.gltf")) as f:
        doc = json.load(f)
    with open(os.path.join(gltf_dir, "Box0.bin"), "rb") as f:
        data = f.read()
    as_glb = json.loads(json.dumps(doc))
    del as_glb["buffers"][0]["uri"]
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    return glb(as_glb, data), compact(doc)


def textured():
    pos = struct.pack("<12f", -1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0)
    uv = struct.pack("<8f", 0, 1, 1, 1, 1, 0, 0, 0)
    idx = struct.pack("<6H", 0, 1, 2, 0, 2, 3)  # 12 bytes: the image after it stays 4-aligned
    image = png(2, 2, [bytes([255, 0, 0, 255, 0, 255, 0, 255]), bytes([0, 0, 255, 255, 255, 255, 255, 255])])
    image += b"\0" * (-len(image) % 4)
    data = pos + uv + idx + image
    views = [
        {"buffer": 0, "byteOffset": 0, "byteLength": 48},
        {"buffer": 0, "byteOffset": 48, "byteLength": 32},
        {"buffer": 0, "byteOffset": 80, "byteLength": 12},
        {"buffer": 0, "byteOffset": 92, "byteLength": len(image)},
    ]
    doc = {
        "asset": {"version": "2.0"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 5.0}]}},
        "scene": 0,
        "scenes": [{"nodes": [0, 2, 3]}],
        "nodes": [
            {"children": [1], "translation": [0, 0, -1], "rotation": [0, 0, 0, 1], "scale": [1, 1, 1]},
            {"mesh": 0},
            {"camera": 0, "translation": [0, 0, 3]},
            {"translation": [1, 2, 3], "extensions": {"KHR_lights_punctual": {"light": 0}}},
        ],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0}}],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"magFilter": 9728, "minFilter": 9987, "wrapS": 33071}],
        "images": [{"bufferView": 3, "mimeType": "image/png"}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"},
        ],
        "bufferViews": views,
        "buffers": [{"byteLength": len(data)}],
    }
    return glb(doc, data)


def sparse_strip():
    pos = struct.pack("<12f", 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0)
    idx = bytes([0, 1, 2, 3])
    sparse_idx = bytes([3, 0, 0, 0])
    sparse_val = struct.pack("<3f", 1.5, 1.5, 0)
    data = pos + idx + sparse_idx + sparse_val
    uri = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    doc = {
        "asset": {"version": "2.0"},
        "nodes": [{"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 5}]}],
        "accessors": [
            {
                "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                "min": [0, 0, 0], "max": [1.5, 1.5, 0],
                "sparse": {"count": 1, "indices": {"bufferView": 2, "componentType": 5121},
                           "values": {"bufferView": 3}},
            },
            {"bufferView": 1, "componentType": 5121, "count": 4, "type": "SCALAR"},
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 48},
            {"buffer": 0, "byteOffset": 48, "byteLength": 4},
            {"buffer": 0, "byteOffset": 52, "byteLength": 4},
            {"buffer": 0, "byteOffset": 56, "byteLength": 12},
        ],
        "buffers": [{"byteLength": len(data), "uri": uri}],
    }
    return compact(doc)


def main():
    os.makedirs(OUT, exist_ok=True)
    box_glb, box_gltf = box()
    seeds = {
        "seed-box.glb": box_glb,
        "seed-box-datauri.gltf": box_gltf,
        "seed-textured.glb": textured(),
        "seed-sparse-strip.gltf": sparse_strip(),
    }
    for name, data in seeds.items():
        with open(os.path.join(OUT, name), "wb") as f:
            f.write(data)
        print(f"{name}: {len(data)} bytes")


if __name__ == "__main__":
    main()
