#!/usr/bin/env python3
"""The window's panel driven by real X input (cmake/SystemTests.cmake, under xvfb-run).

Each part opens lab 04's reference window (its torus does not move by itself), acts on it with
xdotool as a person would, ends it with Esc and reads its --screenshot and the panel's own
description of that frame (FILE.txt: the panel's rectangle, its widgets, its lines). It requires:
  - the panel is drawn: the window's frame differs from the offscreen render of the same view
    in the panel's rectangle, and nowhere else, pixel for pixel;
  - a click on the "bump" checkbox switches bump mapping off as the key B does: the program
    says so, its last view has --set bump=off, and that view rendered offscreen is the window's
    picture outside the panel (and not the default picture);
  - a click on the "sides" slider rebuilds the torus: the last view has the new --sides, the
    panel's mesh line in that frame counts (sides + 1) x 49 vertices and 2 x sides x 48
    triangles, and the offscreen render of that view is the window's picture outside the panel;
  - a click on the torus picks a vertex: the panel's position, normal, tangent with w,
    bitangent and texture coordinate are the vertex's in the mesh that --export writes;
  - with --lab05-student and --lab05-reference: a click on lab 05's vase in the student's window
    sets the reference's numbers beside the student's (the same vertex in the reference's
    --export), and the student's stub tangents (zero) have no angle.

Prints "bumplab-skip: ..." and exits 77 (ctest's skip) when xdotool is missing.

usage: panel_window_test.py --exe LAB04 --work DIR [--lab05-student LAB05 --lab05-reference LAB05_SOLUTION]
"""
import argparse
import base64
import json
import os
import re
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tools"))
from compare_pngs import read_png  # noqa: E402
from window_input_test import last_view, option, ready, wait_for, xdotool  # noqa: E402 (its messages say 'window input:')

SKIP = 77
SIZE = "800x600"   # room for the panel (about 280 x 560) beside the torus
BACKGROUND = (26, 77, 153)  # the scenes' clear colour (0.1, 0.3, 0.6) in 8 bits


def fail(msg):
    sys.exit("panel window: " + msg)


def panel_of(shot):
    """The panel's description of the screenshot's frame: rectangle, widgets, lines."""
    path = shot + ".txt"
    if not os.path.exists(path):
        fail("the window wrote no panel description beside its screenshot (%s)" % path)
    lines = open(path).read().splitlines()
    m = re.match(r"panel (\d+) (\d+) (\d+) (\d+)$", lines[0]) if lines else None
    if not m:
        fail("%s does not begin with 'panel X Y W H':\n%s" % (path, "\n".join(lines)))
    widgets = {}
    for line in lines:
        w = re.match(r"(checkbox|slider|field|button) (\S+) (\d+) (\d+) (\d+) (\d+)$", line)
        if w:
            widgets[w.group(2)] = tuple(map(int, w.groups()[2:]))
    texts = [l[5:] for l in lines if l.startswith("text ")]
    return tuple(map(int, m.groups())), widgets, texts


def inside(rect, x, y):
    return rect[0] <= x < rect[0] + rect[2] and rect[1] <= y < rect[1] + rect[3]


def differing(a, b):
    """The pixels (x, y) where two same-sized PNGs differ."""
    wa, ha, ca, ra = read_png(a)
    wb, hb, cb, rb = read_png(b)
    if (wa, ha) != (wb, hb):
        fail("%s is %dx%d, %s %dx%d" % (a, wa, ha, b, wb, hb))
    out = []
    for y, (la, lb) in enumerate(zip(ra, rb)):
        if la == lb:
            continue
        for x in range(wa):
            if la[x * ca:x * ca + 3] != lb[x * cb:x * cb + 3]:
                out.append((x, y))
    return out, wa * ha


def same_outside(shot, offscreen, rect, problems, what):
    diff, _ = differing(shot, offscreen)
    outside = [p for p in diff if not inside(rect, *p)]
    if outside:
        problems.append("%s: the window's frame differs from the offscreen render outside the panel at "
                        "%d pixels, e.g. %s (%s, %s)" % (what, len(outside), outside[:3], shot, offscreen))
    return diff


def render(exe, out, opts):
    r = subprocess.run([exe, "--out", out, *opts], capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        fail("%s --out %s %s failed (%d): %s" % (exe, out, " ".join(opts), r.returncode, r.stderr))
    return out


class Session:
    """One window of the program, under real X input, ended with Esc."""

    def __init__(self, exe, work, name):
        self.shot = os.path.join(work, name + ".png")
        self.out_path = os.path.join(work, name + ".out")
        with open(self.out_path, "w") as out:
            self.proc = subprocess.Popen([exe, "--window", "--size", SIZE, "--screenshot", self.shot],
                                         stdout=out, stderr=subprocess.STDOUT)
        try:
            self.wid = xdotool("search", "--sync", "--onlyvisible", "--pid", self.proc.pid, timeout=60).split()[0]
            xdotool("windowfocus", "--sync", self.wid)
        except BaseException:
            self.proc.kill()
            raise

    def click(self, x, y):
        xdotool("mousemove", "--window", self.wid, x, y)
        xdotool("click", 1)

    def wait(self, pattern):
        return wait_for(self.out_path, pattern, self.proc)

    def end(self):
        """Esc, with the pointer off the panel (no tooltip in the last frame); the program's
        output and its last view's options."""
        xdotool("mousemove", "--window", self.wid, 790, 590)
        xdotool("key", "Escape")
        try:
            rc = self.proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            fail("the window did not end within 60 s of Esc")
        text = open(self.out_path, errors="replace").read()
        if rc != 0:
            fail("the window ended with status %d:\n%s" % (rc, text))
        return text, last_view(text)


def centre(rect):
    return rect[0] + rect[2] // 2, rect[1] + rect[3] // 2


def gltf_vertex(path, index):
    """Vertex `index` of the glTF file bumplab writes: one buffer, inline, tightly packed floats."""
    doc = json.load(open(path))
    uri = doc["buffers"][0]["uri"]
    data = base64.b64decode(uri.split(",", 1)[1])
    attrs = doc["meshes"][0]["primitives"][0]["attributes"]
    out = {}
    for name, n in (("POSITION", 3), ("NORMAL", 3), ("TANGENT", 4), ("TEXCOORD_0", 2)):
        acc = doc["accessors"][attrs[name]]
        view = doc["bufferViews"][acc["bufferView"]]
        at = view.get("byteOffset", 0) + acc.get("byteOffset", 0) + index * 4 * n
        out[name] = struct.unpack("<%df" % n, data[at:at + 4 * n])
    p, nrm, t, uv = out["POSITION"], out["NORMAL"], out["TANGENT"], out["TEXCOORD_0"]
    cross = (nrm[1] * t[2] - nrm[2] * t[1], nrm[2] * t[0] - nrm[0] * t[2], nrm[0] * t[1] - nrm[1] * t[0])
    # glTF's v runs down the image: bumplab's t = 1 - v (docs/architecture.md, Conventions).
    return {"position": p, "normal": nrm, "tangent": t, "bitangent": tuple(c * t[3] for c in cross),
            "texcoord": (uv[0], 1.0 - uv[1])}


def shown_frames(texts):
    """The picked vertex's rows in the panel: {'yours': {...}, 'reference': {...}}, and its index."""
    vertex, frames, who = None, {}, None
    for t in texts:
        m = re.match(r"vertex (\d+)$", t)
        if m:
            vertex = int(m.group(1))
        elif t in ("yours:", "reference:"):
            who = t[:-1]
            frames[who] = {}
        elif not t.startswith("  "):
            who = None  # the angles' rows, or the note after them
        elif who:
            m = re.match(r"  (position|normal|tangent|bitangent|texcoord) +((?:-?[\d.e+-]+ ?)+)", t)
            if m:
                frames[who][m.group(1)] = tuple(map(float, m.group(2).split()))
    return vertex, frames


def compare_frame(shown, expected, what, problems):
    for key, want in expected.items():
        got = shown.get(key)
        if got is None or len(got) != len(want):
            problems.append("%s: the panel shows no %s (%s)" % (what, key, got))
            continue
        # The panel prints 5 significant digits.
        if any(abs(g - w) > 1e-4 * max(1.0, abs(w)) for g, w in zip(got, want)):
            problems.append("%s: %s %s in the panel, %s in the mesh" % (what, key, got, tuple(round(w, 5) for w in want)))


def mesh_pixel(png, panel):
    """A pixel of the mesh right of the panel: the first one not the background colour, scanning
    the middle rows from the right edge leftwards."""
    w, h, c, rows = read_png(png)
    for y in range(h // 2, h // 2 + 40, 4):
        for x in range(w - 1, max(panel[0] + panel[2], 300) + 10, -1):
            px = tuple(rows[y][x * c:x * c + 3])
            if max(abs(a - b) for a, b in zip(px, BACKGROUND)) > 30:
                return x - 6, y  # a few pixels inside the silhouette
    fail("no mesh right of the panel in %s" % png)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True, help="lab 04's executable (the reference's)")
    ap.add_argument("--work", required=True)
    ap.add_argument("--lab05-student")
    ap.add_argument("--lab05-reference")
    args = ap.parse_args()
    if not ready(args.work):
        return SKIP
    work, exe, problems = args.work, args.exe, []

    # 1. The panel is drawn, in its rectangle only.
    s = Session(exe, work, "default")
    s.wait(r"^panel shown")
    text, opts = s.end()
    panel, widgets, texts = panel_of(s.shot)
    default_png = render(exe, os.path.join(work, "default-offscreen.png"), opts)
    diff = same_outside(s.shot, default_png, panel, problems, "the default view")
    area = panel[2] * panel[3]
    if len(diff) < 0.5 * area:
        problems.append("only %d of the panel's %d pixels differ from the offscreen render: is it drawn?" % (len(diff), area))
    for name in ("bump", "specular", "sides", "rings", "copy"):
        if name not in widgets:
            problems.append("the panel has no widget '%s': %s" % (name, sorted(widgets)))
    for want in ("tasks: L04.T1-T7", "mesh: 1225 vertices, 2304 triangles"):
        if want not in texts:
            problems.append("the panel does not show '%s'" % want)
    if not any(t.startswith("./bumplab render 04 --solution --out FILE.png ") and " ".join(opts) in t for t in texts):
        problems.append("the panel's render line is not the last view's options (%s): %s" % (" ".join(opts), texts))
    if problems:
        fail("\n  ".join(["%d problem(s):" % len(problems)] + problems))

    # 2. The checkbox does what the key B does.
    s = Session(exe, work, "checkbox")
    s.wait(r"^panel shown")
    s.click(*centre(widgets["bump"]))
    s.wait(r"^bump mapping.*: off$")
    text, opts = s.end()
    if "bump=off" not in opts:
        problems.append("after the checkbox the last view has no --set bump=off: %s" % " ".join(opts))
    else:
        off = render(exe, os.path.join(work, "checkbox-offscreen.png"), opts)
        same_outside(s.shot, off, panel_of(s.shot)[0], problems, "bump off by the checkbox")
        if not differing(off, default_png)[0]:
            problems.append("bump mapping off renders the default picture: the toggle changed nothing")

    # 3. The slider rebuilds the mesh: a click a quarter along "sides" (3..512).
    s = Session(exe, work, "slider")
    s.wait(r"^panel shown")
    x, y, w, h = widgets["sides"]
    s.click(x + w // 4, y + h // 2)
    s.wait(r"^M 6 N 2 sides \d+ rings 48 $")
    text, opts = s.end()
    sides = int(option(opts, "--sides")) if "--sides" in opts else 24
    shot_panel, _, texts = panel_of(s.shot)
    want = "mesh: %d vertices, %d triangles" % ((sides + 1) * 49, 2 * sides * 48)
    if sides == 24:
        problems.append("the click on the slider left sides at 24: %s" % " ".join(opts))
    elif want not in texts:
        problems.append("with --sides %d the panel shows %s, not '%s'" %
                        (sides, [t for t in texts if t.startswith("mesh:")], want))
    else:
        same_outside(s.shot, render(exe, os.path.join(work, "slider-offscreen.png"), opts), shot_panel, problems,
                     "the rebuilt torus")

    # 4. A click on the torus picks a vertex with the mesh's numbers.
    s = Session(exe, work, "pick")
    s.wait(r"^panel shown")
    s.click(*mesh_pixel(default_png, panel))
    s.wait(r"^picked vertex \d+$")
    text, opts = s.end()
    vertex, frames = shown_frames(panel_of(s.shot)[2])
    mesh = os.path.join(work, "torus.gltf")
    subprocess.run([exe, "--export", mesh], check=True, capture_output=True, timeout=120)
    if vertex is None or "yours" not in frames:
        problems.append("after a click on the torus the panel shows no vertex: %s" % panel_of(s.shot)[2])
    else:
        compare_frame(frames["yours"], gltf_vertex(mesh, vertex), "torus vertex %d" % vertex, problems)
        if "picked vertex %d" % vertex not in text:
            problems.append("the program picked another vertex than the panel shows (%d)" % vertex)

    # 5. The student's vase beside the reference's (lab 05: the vase is the scene's, the tangents
    # the student's stub: zero).
    if args.lab05_student and args.lab05_reference:
        s = Session(args.lab05_student, work, "lab05")
        s.wait(r"^panel shown")
        vase = render(args.lab05_student, os.path.join(work, "lab05-offscreen.png"), ["--size", SIZE])
        s.click(*mesh_pixel(vase, panel))
        s.wait(r"^picked vertex \d+$")
        s.end()
        texts = panel_of(s.shot)[2]
        vertex, frames = shown_frames(texts)
        ref_mesh = os.path.join(work, "vase.gltf")
        subprocess.run([args.lab05_reference, "--export", ref_mesh], check=True, capture_output=True, timeout=120)
        if vertex is None or "reference" not in frames:
            problems.append("lab 05: no reference beside the student's vertex: %s" % texts)
        else:
            ref = gltf_vertex(ref_mesh, vertex)
            compare_frame(frames["reference"], ref, "lab 05's reference, vertex %d" % vertex, problems)
            compare_frame(frames["yours"], {k: ref[k] for k in ("position", "normal", "texcoord")},
                          "lab 05's student vase, vertex %d" % vertex, problems)
            if frames["yours"].get("tangent") != (0.0, 0.0, 0.0, 0.0):
                problems.append("lab 05: the stub's tangent shows as %s, not zero" % (frames["yours"].get("tangent"),))
            if "  tangent   none (a zero vector)" not in texts:
                problems.append("lab 05: a zero tangent beside the reference's shows an angle")

    if problems:
        fail("\n  ".join(["%d problem(s):" % len(problems)] + problems))
    print("panel window: drawn in its rectangle only; the checkbox set bump=off as B does; the slider "
          "rebuilt the torus with %d sides; a click picked vertex %d with the mesh's numbers%s" %
          (sides, vertex, "; lab 05's reference stood beside the student's" if args.lab05_student else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
