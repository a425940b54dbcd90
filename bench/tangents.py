#!/usr/bin/env python3
"""Rows of the tangent benchmarks (bench/tangents_bench.cpp, docs/performance.md).

Runs tangents_bench (Google Benchmark, JSON out), takes the best of its repetitions (the least
disturbed on a shared machine) and prints the figures: throughput in Mtri/s by mesh and thread
count beside the straightforward baseline and the bandwidth floor, the ratio to the floor, the
size curve's linearity, thread scaling, accuracy against lab 05's reference, and memory.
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

# Loaded files: the labs' meshes as the solutions export them (cmake/ExportMeshes.cmake, into a
# temporary folder), and the Khronos models of the shared assets where they are (read in place,
# never copied).
EXPORTED = [("vase", "vase.gltf"), ("torus-48x96", "torus.gltf"), ("gluSphere-32x16", "sphere.gltf")]
FILES = [
    ("NormalTangentMirrorTest", "../shared/assets/gltf/NormalTangentMirrorTest/NormalTangentMirrorTest.gltf"),
]


def export_meshes(build, out):
    """The labs' meshes, made by lab 04, 05 and 06's solutions (--export): [(name, path)]."""
    bin_dir = os.path.join(build, "bin")
    cmd = ["cmake", "-DLAB04=" + os.path.join(bin_dir, "lab04_solution"),
           "-DLAB05=" + os.path.join(bin_dir, "lab05_solution"),
           "-DLAB06=" + os.path.join(bin_dir, "lab06_solution"), "-DOUT=" + out,
           "-P", os.path.join(ROOT, "cmake", "ExportMeshes.cmake")]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if proc.returncode != 0:
        log("tangents: the labs' meshes could not be exported, so they are not benchmarked: " + proc.stdout.strip())
        return []
    return [(name, os.path.join(out, f)) for name, f in EXPORTED]


SCALE = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def best_runs(report):
    """{benchmark name: its fastest repetition (real time in seconds, counters)}."""
    best = {}
    for b in report["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        t = b["real_time"] * SCALE[b["time_unit"]]
        name = b["run_name"].replace("/process_time", "").replace("/real_time", "")
        if name not in best or t < best[name]["time"]:
            best[name] = dict(b, time=t)
    return best


def main():
    args = parse_args(__doc__.splitlines()[0])
    exe = os.path.join(args.build, "bin", "tangents_bench")
    if not os.path.exists(exe):
        log(f"tangents: {exe} is missing (does the build have libbenchmark-dev and tangents/tangents.cpp?)")
        return 1
    repetitions = 2 if args.quick else 3
    cmd = [exe, "--benchmark_format=json", f"--benchmark_repetitions={repetitions}",
           "--benchmark_min_time=" + ("0.05" if args.quick else "0.2")]
    if args.quick:
        cmd.append("--quick")
    meshes = tempfile.mkdtemp(prefix="bumplab-bench-meshes-")
    for name, path in export_meshes(args.build, meshes):
        cmd += ["--mesh", f"{name}={path}"]
    for name, rel in FILES:
        path = os.path.normpath(os.path.join(ROOT, rel))
        if os.path.exists(path):
            cmd += ["--mesh", f"{name}={path}"]
        else:
            log(f"tangents: {rel} is absent: not benchmarked")
    load_before = os.getloadavg()[0]
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, text=True)
    finally:
        shutil.rmtree(meshes, ignore_errors=True)
    if proc.returncode != 0:
        log(f"tangents: tangents_bench failed (exit {proc.returncode})")
        return 1
    runs = best_runs(json.loads(proc.stdout))
    load = f"load {load_before:.1f} -> {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs"

    def mtri(name):
        r = runs.get(name)
        return r and r["triangles"] / r["time"] / 1e6

    meshes = []  # in the order they ran
    for name in runs:
        kind, rest = name.split("/", 1)
        mesh = rest.rsplit("/threads:", 1)[0] if kind != "straightforward" else rest
        if mesh not in meshes:
            meshes.append(mesh)

    worst, w_mismatch, headline, compared = 0.0, 0, {}, False

    def cpu_mtri(r):  # triangles per second of the process's CPU time, all threads together
        return r["triangles"] / (r["cpu_time"] * SCALE[r["time_unit"]]) / 1e6

    for mesh in meshes:
        straight = mtri(f"straightforward/{mesh}")
        s = runs.get(f"straightforward/{mesh}")
        straight_cpu = f"; straightforward {fmt(cpu_mtri(s))} Mtri per CPU-second" if s else ""
        for threads in (1, 2, 3, 4):
            r = runs.get(f"fast/{mesh}/threads:{threads}")
            if not r:
                continue
            value = mtri(f"fast/{mesh}/threads:{threads}")
            floor = mtri(f"floor/{mesh}/threads:{min(threads, 2)}")
            tris = int(r["triangles"])
            label = mesh.replace("/", " ") + (" tris" if not mesh.startswith("file/") else f" ({tris} tris)")
            target = ">= 60" if mesh.split("/")[-1] == "2M" and threads == 2 and not mesh.startswith("file") else None
            baseline = ", ".join(x for x in (
                straight and f"straightforward {fmt(straight)} Mtri/s",
                floor and f"floor {fmt(floor)} Mtri/s") if x)
            cpu = cpu_mtri(r)
            note = (f"{fmt(cpu)} Mtri per CPU-second (all threads){straight_cpu}; threads used "
                    f"{int(r['threads_used'])}, spilled {int(r['spilled'])}, rescanned "
                    f"{int(r['rescanned'])}; best of {repetitions}; {load}")
            row(f"tangents {label} {threads} thread{'s' if threads > 1 else ''}", value, "Mtri/s",
                target, baseline, note)
            if r["max_diff"] >= 0:  # -1: no reference linked (no solutions/)
                compared = True
                worst = max(worst, r["max_diff"])
                w_mismatch += int(r["w_mismatch"])
            headline[(mesh, threads)] = (value, floor, r, cpu)

    # The target's mesh size against the floor, on 2 threads.
    for shape in ("grid", "torus", "sphere"):
        h = headline.get((f"{shape}/2M", 2))
        if h and h[1]:
            row(f"tangents {shape} 2M tris 2 threads, time / bandwidth floor", h[1] / h[0], "x", "<= 3",
                f"floor {fmt(h[1])} Mtri/s on 2 threads",
                f"floor: memcpy moving {fmt(runs[f'floor/{shape}/2M/threads:2']['bytes'] / 2**20)} MiB, "
                f"the bytes read and written; {load}")
    # The same on CPU time: what the target asks of each of the 2 cores (60 / 2) if the cores were
    # the benchmark's alone, a figure a busy machine disturbs less than the wall clock.
    for shape in ("grid", "torus", "sphere"):
        h = headline.get((f"{shape}/2M", 2))
        if h:
            row(f"tangents {shape} 2M tris 2 threads, per CPU-second", h[3], "Mtri/CPU-s", ">= 30",
                f"wall clock {fmt(h[0])} Mtri/s",
                f"triangles / process CPU time; 60 Mtri/s on 2 cores needs 30 of each; {load}")
    # Thread scaling on the biggest target mesh.
    one, two = headline.get(("grid/2M", 1)), headline.get(("grid/2M", 2))
    if one and two:
        row("tangents grid 2M tris, speed-up 2 threads / 1", two[0] / one[0], "x", None,
            f"1 thread {fmt(one[0])} Mtri/s", f"{os.cpu_count()} CPUs; {load}")
    # Linearity: the CPU time per triangle at 4M against 1M (both far beyond the caches; CPU
    # time, which other work on the machine disturbs less than the wall clock).
    for threads in (1, 2):
        a, b = headline.get(("grid/1M", threads)), headline.get(("grid/4M", threads))
        if a and b:
            row(f"tangents grid cost per triangle 4M / 1M, {threads} thread{'s' if threads > 1 else ''}",
                a[3] / b[3], "x", "<= 1.25",
                f"1M {fmt(a[3])}, 4M {fmt(b[3])} Mtri per CPU-second",
                f"1.0 is linear; wall clock 1M {fmt(a[0])}, 4M {fmt(b[0])} Mtri/s; {load}")
    if compared:
        row("tangents largest difference from the straightforward result", worst, "", "<= 1e-5",
            "lab 05's reference", f"every mesh and thread count; w mismatches {w_mismatch}")
        row("tangents w mismatches with the straightforward result", w_mismatch, "", "<= 0")
    # Memory: one call's allocations on a mesh without tangents, against output + accumulator.
    for threads in (1, 2):
        h = headline.get(("grid/2M", threads))
        if not h:
            continue
        r, budget = h[2], h[2]["budget_bytes"]
        s = runs.get("straightforward/grid/2M")
        row(f"tangents grid 2M tris {threads} thread{'s' if threads > 1 else ''}, memory beyond output + accumulator",
            r["alloc_bytes"] - budget, "B", "<= 4096",
            f"output + accumulator {fmt(budget / 2**20)} MiB" +
            (f", straightforward {fmt(s['alloc_bytes'] / 2**20)} MiB" if s else ""),
            "allocations during one call on a mesh without tangents (thread bookkeeping)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
