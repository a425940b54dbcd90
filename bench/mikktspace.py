#!/usr/bin/env python3
"""Rows of the MikkTSpace benchmark (bench/mikktspace_bench.cpp, docs/performance.md).

On one generated grid (2M triangles; --quick: 250k), in the same run: our MikkTSpace
(framework/mikktspace.hpp) on 1 thread and on every core, per corner and with the per-vertex
output and its splits; our Lengyel generator (tangents/tangents.hpp) on the same mesh; and
MikkTSpace's WebAssembly build (npm mikktspace, tools/mikktspace-peer/peer.js --time) under
node on the same corners, with the ratio. Without node or the package the peer's rows say why.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import ROOT, fmt, log, parse_args, row  # noqa: E402

PEER = os.path.join(ROOT, "tools", "mikktspace-peer")


def main():
    args = parse_args(__doc__.splitlines()[0])
    exe = os.path.join(args.build, "bin", "mikktspace_bench")
    if not os.path.exists(exe):
        log(f"mikktspace: {exe} is missing (does the build have framework/mikktspace.cpp and tangents.cpp?)")
        return 1
    triangles = 250_000 if args.quick else 2_000_000
    repeats = 1 if args.quick else 3
    node = shutil.which("node")
    peer_ok = node and os.path.isdir(os.path.join(PEER, "node_modules", "mikktspace"))
    with tempfile.TemporaryDirectory(prefix="bumplab-mikk-", dir=args.build) as tmp:
        corners = os.path.join(tmp, "corners.bin")
        load_before = os.getloadavg()[0]
        cmd = [exe, "--triangles", str(triangles), "--repeats", str(repeats)]
        if peer_ok:
            cmd += ["--dump", corners]
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, text=True)
        if proc.returncode != 0:
            log(f"mikktspace: mikktspace_bench failed (exit {proc.returncode})")
            return 1
        r = json.loads(proc.stdout)
        peer = None
        if peer_ok:
            p = subprocess.run([node, os.path.join(PEER, "peer.js"), "--time", str(max(1, repeats - 1)), corners],
                               stdout=subprocess.PIPE, text=True)
            if p.returncode == 0:
                peer = json.loads(p.stdout)["best_s"]
            else:
                log(f"mikktspace: the peer failed (exit {p.returncode})")
        load = f"load {load_before:.1f} -> {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs"
    mtri = r["triangles"] / 1e6
    size = f"grid {fmt(mtri)}M tris"
    n = r["threads"]
    best = f"best of {repeats}"
    row(f"mikktspace {size} 1 thread, per corner", mtri / r["mikk_corners_1"], "Mtri/s", None,
        f"Lengyel 1 thread {fmt(mtri / r['lengyel_1'])} Mtri/s",
        f"{fmt(r['mikk_corners_1'])} s; Lengyel {fmt(r['lengyel_1'])} s; {best}; {load}")
    row(f"mikktspace {size} {n} threads, per corner", mtri / r["mikk_corners_n"], "Mtri/s", None,
        f"Lengyel {n} threads {fmt(mtri / r['lengyel_n'])} Mtri/s",
        f"{fmt(r['mikk_corners_n'])} s; Lengyel {fmt(r['lengyel_n'])} s; {best}; {load}")
    row(f"mikktspace {size} {n} threads, per vertex with splits", mtri / r["mikk_n"], "Mtri/s", None,
        f"1 thread {fmt(mtri / r['mikk_1'])} Mtri/s",
        f"generate_mikktspace: {fmt(r['mikk_n'])} s, {r['added_vertices']} vertices added; {best}; {load}")
    row(f"mikktspace {size}, time / our Lengyel's, 1 thread", r["mikk_corners_1"] / r["lengyel_1"], "x", None,
        None, f"tangents/tangents.hpp on the same mesh; {load}")
    if peer is None:
        row(f"mikktspace {size}, WebAssembly MikkTSpace / ours", None, "x", None, None,
            "node or tools/mikktspace-peer/node_modules missing (./bumplab build installs it)")
        return 0
    row(f"mikktspace {size}, WebAssembly MikkTSpace (node)", mtri / peer, "Mtri/s", None, None,
        f"{fmt(peer)} s, best of {max(1, repeats - 1)}; npm mikktspace 1.1.1; {load}")
    row(f"mikktspace {size}, WebAssembly MikkTSpace time / ours 1 thread", peer / r["mikk_corners_1"], "x", None,
        f"ours on {n} threads: {fmt(peer / r['mikk_corners_n'])}x",
        f"the same corners in the same run; {load}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
