#!/usr/bin/env python3
"""Writes the fuzzers' seed corpus, fuzz/corpus/{obj,gltf,png}/: small, valid files of each
kind the readers accept, made here (no third-party model is copied in). Run it again after
changing it; its output is committed.

    python3 fuzz/make_seeds.py
"""
import base64
import json
import struct
import zlib
from pathlib import Path

OUT = Path(__file__).resolve().parent / "corpus"


def write(rel, data):
    path = OUT / rel
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data if isinstance(data, bytes) else data.encode())


# --- OBJ: a quad (two triangles), shared and split corners, a polygon, negative indices,
# groups and a material line.
write("obj/quad.obj", """# a unit quad
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
f 1/1/1 2/2/1 3/3/1
f 1/1/1 3/3/1 4/4/1
""")
write("obj/pentagon.obj", """mtllib none.mtl
o pentagon
g face
usemtl red
v 0 0 0
v 1 0 0
v 1.5 1 0
v 0.5 1.7 0
v -0.5 1 0
vt 0 0 0
vt 1 0
vt 1 1
vt 0.5 1
vt 0 1
vn 0 0 1
vn 0 0.1 1
s 1
f 1/1/1 2/2/1 3/3/2 4/4/2 5/5/1
""")
write("obj/negative.obj", """v -1e-3 2.5e2 3
v 4 5 6
v 7 8 9.5
vt 0.25 0.75
vt 1 0
vt 0 1
vn 1 0 0
f -3/-3/-1 -2/-2/-1 -1/-1/-1
""")


# --- glTF: one triangle with POSITION, NORMAL, TEXCOORD_0, TANGENT and indices, as .gltf
# with the buffer in a data URI, and as .glb; a node transform; points skipped.
def triangle_buffer():
    pos = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    nrm = struct.pack("<9f", 0, 0, 1, 0, 0, 1, 0, 0, 1)
    uv = struct.pack("<6f", 0, 1, 1, 1, 0, 0)
    tan = struct.pack("<12f", 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, -1)
    idx = struct.pack("<3H", 0, 1, 2) + b"\0\0"
    return pos + nrm + uv + tan + idx, [(0, 36), (36, 36), (72, 24), (96, 48), (144, 6)]


def triangle_doc(buffer, uri, transform):
    views = [{"buffer": 0, "byteOffset": o, "byteLength": n} for o, n in triangle_buffer()[1]]
    accessors = [
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
        {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"},
        {"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC4"},
        {"bufferView": 4, "componentType": 5123, "count": 3, "type": "SCALAR"},
    ]
    buf = {"byteLength": len(buffer)}
    if uri:
        buf["uri"] = uri
    node = {"mesh": 0}
    node.update(transform)
    return {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [node, {"mesh": 0, "children": []}],
        "meshes": [{"primitives": [
            {"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "TANGENT": 3}, "indices": 4, "mode": 4},
            {"attributes": {"POSITION": 0}, "mode": 0},
        ]}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [buf],
    }


buffer, _ = triangle_buffer()
uri = "data:application/octet-stream;base64," + base64.b64encode(buffer).decode()
write("gltf/triangle.gltf", json.dumps(triangle_doc(buffer, uri, {"translation": [1, 2, 3]})))
write("gltf/mirrored.gltf", json.dumps(triangle_doc(buffer, uri, {"scale": [-1, 1, 1], "rotation": [0, 0, 0.7071068, 0.7071068]})))
write("gltf/matrix.gltf", json.dumps(triangle_doc(buffer, uri, {"matrix": [2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1]})))


def glb(doc, bin_chunk):
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    bin_chunk += b"\0" * (-len(bin_chunk) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(bin_chunk), 0x004E4942) + bin_chunk
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


write("gltf/triangle.glb", glb(triangle_doc(buffer, None, {}), buffer))


# --- PNG: grey, grey+alpha, RGB, RGBA, 16-bit, a palette with transparency, Adam7.
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png(w, h, depth, colour, rows, extra=b"", interlace=0):
    raw = b"".join(b"\x01" + r if i % 2 else b"\x00" + r for i, r in enumerate(rows)) if not interlace else rows
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, colour, 0, 0, interlace))
            + extra + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def rows(w, h, bpp):
    return [bytes((x * 37 + y * 11 + k * 5) & 255 for x in range(w) for k in range(bpp)) for y in range(h)]


write("png/grey.png", png(4, 3, 8, 0, rows(4, 3, 1)))
write("png/grey-alpha.png", png(3, 3, 8, 4, rows(3, 3, 2)))
write("png/rgb.png", png(5, 4, 8, 2, rows(5, 4, 3)))
write("png/rgba.png", png(4, 4, 8, 6, rows(4, 4, 4)))
write("png/rgb16.png", png(3, 2, 16, 2, rows(3, 2, 6)))
write("png/palette.png", png(4, 2, 8, 3, rows(4, 2, 1),
                              chunk(b"PLTE", bytes((i * 7) & 255 for i in range(256 * 3))) + chunk(b"tRNS", b"\x00\x80\xff")))
# Adam7 of a 2 x 2 grey image: passes 1 (pixel 0,0), 6 (pixel 1,0) and 7 (row 1), each row
# with its filter byte.
write("png/interlaced.png", png(2, 2, 8, 0, b"\x00\x10" + b"\x00\x20" + b"\x00\x30\x40", interlace=1))


# --- Run folders (fuzz_run_folder.cpp): records of an operation byte and its fields, decoded
# into a run folder as a student's process could leave it. The layout is fuzz_run_folder.cpp's
# (`Input`, the operations in LLVMFuzzerTestOneInput); these helpers write it.
KNOWN = ["out/manifest.json", "status.json", "log.txt", "out", "out/a.f32", "out/b.f32", "out/c.f32", "out/img.png",
         "out/img2.png", "out/m.gltf", "out/link.f32", "out/fifo.f32", "out/dir.f32", "out/sock.png", "out/sparse.f32",
         "out/sub", "out/sub/a.f32", "out/.hidden.f32"]
(FILE, DIR, LINK, FIFO, SOCKET, HARD, SPARSE, MANIFEST, PNG, F32, MANY, DEEP, STATUS, LOG, MESH, ODD) = range(16)
# link targets (link_target): secret.txt absolute / relative, reference/ absolute / relative,
# reference/out, dangling, itself, secret.png relative, the run folder, reference/log.txt
SECRET_ABS, SECRET_REL, REF_ABS, REF_REL, REF_OUT, DANGLING, SELF, SECRET_PNG_REL, RUN_DIR, REF_LOG = 0, 1, 2, 3, 4, 5, 6, 8, 10, 11


def path(p):
    p = p.encode() if isinstance(p, str) else p
    if p.decode(errors="replace") in KNOWN:
        return bytes([0xE0 + KNOWN.index(p.decode())])
    assert len(p) < 0xE0
    return bytes([len(p)]) + p


def blob(b):
    b = b.encode() if isinstance(b, str) else b
    assert len(b) < 65536
    return struct.pack("<H", len(b)) + b


def rec(op, *fields):
    return bytes([op]) + b"".join(fields)


def u8(*v):
    return bytes(v)


def run_folder(name, *records, small_caps=False, copy_root=False, copy_caps=3 + 5 * 3):
    head = (1 if small_caps else 0) | (2 if copy_root else 0)
    write("run_folder/" + name, bytes([head, copy_caps]) + b"".join(records))


def manifest(outputs, renderer=None):
    doc = {"outputs": outputs}
    if renderer:
        doc["renderer"] = renderer
    return json.dumps(doc, indent=1)


def f32_entry(file, count, components):
    return {"file": file, "type": "f32", "count": count, "components": components}


STATUS_OK = '{"exit_code":0,"signal":0,"wall_seconds":0.006724093,"wall_timeout":false}'
GOOD = [rec(FILE, path("out/manifest.json"), blob(manifest({"directions": f32_entry("a.f32", 4, 3)}))),
        rec(FILE, path("out/a.f32"), blob(struct.pack("<12f", *range(12)))),
        rec(FILE, path("status.json"), blob(STATUS_OK)), rec(FILE, path("log.txt"), blob(""))]
run_folder("good-f32", *GOOD)
run_folder("good-f32-small-caps", *GOOD, small_caps=True, copy_root=True)
small = png(4, 3, 8, 2, rows(4, 3, 3))
run_folder("good-png", rec(FILE, path("out/manifest.json"), blob(manifest(
    {"render": {"file": "img.png", "type": "png", "width": 4, "height": 3, "channels": 3}},
    {"backend": "osmesa", "renderer": "llvmpipe", "version": "4.5"}))),
    rec(FILE, path("out/img.png"), blob(small)), rec(FILE, path("status.json"), blob(STATUS_OK)))

# The attacks of issue 24, each as its own seed.
run_folder("out-links-to-reference", rec(LINK, path("out"), u8(REF_REL)), rec(FILE, path("status.json"), blob(STATUS_OK)))
run_folder("out-links-to-reference-abs", rec(LINK, path("out"), u8(REF_ABS)), rec(LINK, path("log.txt"), u8(REF_LOG)))
run_folder("f32-links-to-secret", rec(FILE, path("out/manifest.json"), blob(manifest({"d": f32_entry("link.f32", 16, 1)}))),
           rec(LINK, path("out/link.f32"), u8(SECRET_REL)))
run_folder("png-links-to-secret", rec(FILE, path("out/manifest.json"), blob(manifest({"i": {"file": "img.png", "type": "png"}}))),
           rec(LINK, path("out/img.png"), u8(SECRET_PNG_REL)))
run_folder("fifos", rec(FIFO, path("log.txt")), rec(FIFO, path("status.json")), rec(FIFO, path("out/fifo.f32")),
           rec(FILE, path("out/manifest.json"), blob(manifest({"d": f32_entry("fifo.f32", 1, 1)}))))
run_folder("manifest-is-a-fifo", rec(FIFO, path("out/manifest.json")), rec(SOCKET, path("log.txt")))
run_folder("sockets-and-hard-links", *GOOD[1:], rec(SOCKET, path("out/sock.png")), rec(HARD, path("out/b.f32"), path("out/a.f32")),
           rec(FILE, path("out/manifest.json"), blob(manifest({"a": f32_entry("a.f32", 4, 3), "b": f32_entry("b.f32", 4, 3),
                                                                "s": {"file": "sock.png", "type": "png"}}))))
run_folder("link-in-the-middle", rec(DIR, path("out")), rec(LINK, path("out/sub"), u8(4)),
           rec(FILE, path("out/manifest.json"), blob(manifest({"d": f32_entry("sub/a.f32", 16, 1)}))), copy_root=True)
run_folder("loops-and-dangling", rec(LINK, path("out/dir.f32"), u8(SELF)), rec(LINK, path("out/a.f32"), u8(DANGLING)),
           rec(LINK, path("out/sub"), u8(RUN_DIR)), rec(FILE, path("out/manifest.json"), blob(manifest({"d": f32_entry("a.f32", 1, 1)}))))
# One small PNG listed many times, and one that decodes to the pixel cap.
run_folder("same-png-many-times", rec(FILE, path("out/manifest.json"), blob(
    '{"outputs":{' + ",".join('"i%d":{"file":"img.png","type":"png"}' % i for i in range(8)) + "}}")),
    rec(PNG, path("out/img.png"), u8(0, 9), u8(0), blob("")))  # 4096 x 4096, zero pixels
run_folder("png-at-the-pixel-cap", rec(FILE, path("out/manifest.json"), blob(manifest({"i": {"file": "img.png", "type": "png"}}))),
           rec(PNG, path("out/img.png"), u8(0, 10), u8(0), blob("")))  # 8192 x 2048
run_folder("png-lying-header", rec(FILE, path("out/manifest.json"), blob(manifest({"i": {"file": "img.png", "type": "png"},
                                                                                  "j": {"file": "img2.png", "type": "png"}}))),
           rec(PNG, path("out/img.png"), u8(2, 15), u8(0)), rec(PNG, path("out/img2.png"), u8(5, 9), u8(1), blob(b"\x78\x9c")))
run_folder("png-truncated", rec(FILE, path("out/manifest.json"), blob(manifest({"i": {"file": "img.png", "type": "png"}}))),
           rec(FILE, path("out/img.png"), blob(small[:40])))
run_folder("png-own-idat", rec(FILE, path("out/manifest.json"), blob(manifest({"i": {"file": "img.png", "type": "png"}}))),
           rec(PNG, path("out/img.png"), u8(6, 1), u8(0), u8(0), blob(zlib.compress(b"\x00" + b"\x10" * 12) * 2)))
# Status files of the wrong types and sizes; a 60 MiB one; logs that are not UTF-8.
run_folder("status-wrong-types", rec(FILE, path("status.json"), blob('{"exit_code":"0","signal":[],"wall_seconds":"1"}')))
run_folder("status-structured", rec(STATUS, u8(1 | 2 | 4 | 8, 15, 3, 6, 1)), rec(STATUS, u8(0x80 | 1, 0)))
run_folder("status-huge", rec(SPARSE, path("status.json"), u8(6), blob('{"exit_code":0,')))
run_folder("log-not-utf8", rec(FILE, path("log.txt"), blob(b"value: \xff\xfe\x80 \x1b[2J\x1b]0;title\x07\r\n\xc0\xaf \xe2\x80\xae"
                                                        b"evil\n01-normalization-cubemap: 16 / 16\n\xc2\x9b31m")))
run_folder("log-huge-sparse", rec(LOG, u8(2 + 4 * 5), blob(b"head \xff\n")))
# Names that are not text.
run_folder("odd-names", *GOOD, rec(FILE, bytes([40]) + b"out/x\nLEAKED: 01-normalization-cubemap: 16", blob("x")),
           rec(ODD, u8(1), u8(4), b"\xff\xfe\xfd\xfc", blob("")), rec(ODD, u8(3), u8(6), b"\x1b[2J\x07", ),
           rec(ODD, u8(0), u8(255), b"n" * 255, blob("")), rec(ODD, u8(1), u8(8), b"\xe2\x80\xaeevil", blob("")),
           copy_root=True)
# Manifests: nested, wrong types, huge counts, unknown types, names with escapes.
run_folder("manifest-nested", rec(FILE, path("out/manifest.json"), blob('{"outputs":{"a":' + "[" * 40 + "]" * 40 + "}}")))
run_folder("manifest-nested-16", rec(FILE, path("out/manifest.json"), blob('{"outputs":{"a":' + "[" * 14 + "]" * 14 + "}}")))
run_folder("manifest-wrong-types", rec(FILE, path("out/manifest.json"), blob(
    '{"outputs":{"a":{"file":3,"type":"f32"},"b":{"file":"b.f32","type":"f32","count":-1,"components":"3"}}}')))
run_folder("manifest-huge-count", rec(FILE, path("out/manifest.json"), blob(manifest({"d": f32_entry("sparse.f32", 16777216, 4)}))),
           rec(SPARSE, path("out/sparse.f32"), u8(6), blob("")))
run_folder("manifest-structured", rec(MANIFEST, u8(1 | 16, 6), blob("osmesa\x1b[2J"),
                                      u8(0, 0, 0, 3, 3, 1, 7),     # directions: a.f32, f32, 3 x 3, exact
                                      u8(2, 3, 1, 0, 0, 1, 0, 0), blob(""),  # image: img.png, png, a 1 x 1 PNG
                                      u8(8, 1, 0, 5, 1, 1, 9),     # a name with a newline
                                      u8(4, 19, 0, 3, 3, 1, 2),    # a.f32 again
                                      u8(7, 2, 2, 0, 0, 0),        # mesh: gltf with no arrays
                                      u8(6, 2, 11, 0, 0, 0)))      # unknown type
run_folder("manifest-many-outputs", rec(MANIFEST, u8(0, 70), *[u8(i % 8, i % 3, 0, 1, 1, 1, i) for i in range(70)]))
run_folder("manifest-invalid", rec(MANIFEST, u8(8 | 4, 3, 20), *[u8(i, 0, 0, 1, 1, 1, 1) for i in range(3)], struct.pack("<H", 50)))
run_folder("mesh-valid", rec(MESH, u8(0, 3)))
run_folder("mesh-bad-index", rec(MESH, u8(15, 3), u8(2, 200)))
run_folder("mesh-w-not-one", rec(MESH, u8(30, 3)))
# Many entries, deep folders, long names, huge sparse files.
run_folder("many-entries", *GOOD, rec(MANY, path("out/sub"), struct.pack("<H", 2000), u8(0)), rec(MANY, path("out"), struct.pack("<H", 300), u8(3)))
run_folder("deep-folders", *GOOD, rec(DEEP, path("out/sub"), u8(250)), copy_root=True, copy_caps=4 + 5 * 4)
run_folder("sparse-terabyte", rec(FILE, path("out/manifest.json"), blob(manifest({"d": f32_entry("sparse.f32", 1 << 40, 1)}))),
           rec(SPARSE, path("out/sparse.f32"), u8(10), blob("x")), rec(SPARSE, path("log.txt"), u8(10 | 0x20), blob("tail")))


def encode_run(folder):
    """The records that rebuild a real run folder: every regular file below it (the grader's
    own case.json too), folders as they come."""
    folder = Path(folder)
    out = []
    for f in sorted(folder.rglob("*")):
        rel = f.relative_to(folder).as_posix()
        if f.is_dir():
            out.append(rec(DIR, path(rel)))
        elif f.is_file() and f.stat().st_size < 65536:
            out.append(rec(FILE, path(rel), blob(f.read_bytes())))
    return out


if __name__ == "__main__":
    import sys
    # python3 fuzz/make_seeds.py RUN_FOLDER...: also seeds from real run folders (a grading's
    # work folder, kept with BUMPLAB_KEEP_WORK=1: runs/LAB/TEST/), named run-TEST.
    for arg in sys.argv[1:]:
        name = Path(arg).name
        run_folder("run-" + "".join(c if c.isalnum() or c in "._-" else "-" for c in name)[:60], *encode_run(arg))
