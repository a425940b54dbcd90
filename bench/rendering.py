"""Rendering speed (bench/README.md): per lab, process start to PNG offscreen at 512x512, and
the frame rate of its demo scene at 800x600 on llvmpipe with the machine's cores.

Figures (docs/performance.md):
  render labNN 512x512, start to PNG      target <= 0.3 s (the reference's scene, the default
                                          offscreen backend: OSMesa, or EGL without it;
                                          median of 3, --quick: of 1 after a warm-up)
  frames labNN 800x600                   target >= 60 fps (offscreen --frames N: N frames
                                          into one framebuffer, glFinish after each; the
                                          first frame, with the shader compiles, not counted)
The baseline for start-up is an executable that only creates the offscreen context and exits
(`labNN_solution --info`, which also names the backend the rows used).
"""
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import ROOT, fmt, log, parse_args, row  # noqa: E402


def timed(cmd, env=None):
    start = time.monotonic()
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    seconds = time.monotonic() - start
    if r.returncode != 0:
        log(r.stderr[-2000:])
        raise SystemExit(f"rendering.py: {' '.join(cmd)} exited with {r.returncode}")
    return seconds, r.stderr


def main():
    args = parse_args(__doc__)
    bin_dir = os.path.join(args.build, "bin")
    tree = "_solution" if os.path.isdir(os.path.join(ROOT, "solutions")) else ""
    labs = sorted(d[:2] for d in os.listdir(os.path.join(ROOT, "labs")) if d[:2].isdigit())
    subprocess.run(["cmake", "--build", args.build] + [x for n in labs for x in ("--target", f"lab{n}{tree}")],
                   check=True, stdout=subprocess.DEVNULL)
    runs = 1 if args.quick else 3
    frames = 61 if args.quick else 241
    env = dict(os.environ)
    env.pop("DISPLAY", None)  # offscreen
    with tempfile.TemporaryDirectory(prefix="bumplab-bench-render-") as tmp:
        exe0 = os.path.join(bin_dir, f"lab{labs[0]}{tree}")
        timed([exe0, "--info"], env)  # warm the page cache
        info = statistics.median(timed([exe0, "--info"], env)[0] for _ in range(3))
        said = subprocess.run([exe0, "--info"], stdout=subprocess.PIPE, text=True, env=env).stdout
        backend = (re.findall(r"^backend: *(.*)$", said, re.M) or ["?"])[0]
        for n in labs:
            exe = os.path.join(bin_dir, f"lab{n}{tree}")
            png = os.path.join(tmp, f"lab{n}.png")
            timed([exe, "--out", png, "--size", "512x512"], env)  # warm-up
            start = statistics.median(timed([exe, "--out", png, "--size", "512x512"], env)[0] for _ in range(runs))
            row(f"render lab{n} 512x512, start to PNG", start, "s", "<= 0.3",
                f"start + {backend} context only {fmt(info)} s", f"lab{n}{tree} --out X.png --size 512x512")
            _, err = timed([exe, "--out", png, "--size", "800x600", "--frames", str(frames)], env)
            m = re.search(r"then ([0-9.]+) ms per frame \(([0-9.]+) fps\)", err)
            first = re.search(r"first ([0-9.]+) ms", err)
            row(f"frames lab{n} 800x600", float(m.group(2)) if m else None, "fps", ">= 60",
                f"first frame {first.group(1)} ms" if first else None,
                f"offscreen, {frames} frames, LP_NUM_THREADS unset (all cores): {err.strip()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
