#!/usr/bin/env python3
"""window_screenshots.py --bin BUILD/bin --out docs/images: each lab's window with its panel.

The handouts' "Build, run, check" sections show what `./bumplab demo NN` opens: the reference's
window at 800x600, its third frame (the panel sizes itself in the first two), with the panel
(framework/panel.hpp). Needs an X display; run it under xvfb-run with a 24-bit screen:

  xvfb-run -a -s "-screen 0 1024x768x24" python3 tools/window_screenshots.py --bin build/bin --out docs/images

Writes NN-topic-window.png per lab. The scene's pixels are the offscreen render's; the panel's
frame-time line is measured, so two runs differ there (and only there). The expected images of
`./bumplab docs` (each lab's instructor-only/images.txt) are offscreen renders and never contain the panel.
"""
import argparse
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lab_folders  # noqa: E402


def labs():
    """The labs, from their folders (labs/NN-topic), in order."""
    return lab_folders.labs(ROOT)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True, help="the build's bin folder (labNN_solution)")
    ap.add_argument("--out", required=True, help="where the PNGs go (docs/images)")
    args = ap.parse_args()
    if not os.environ.get("DISPLAY"):
        sys.exit("window_screenshots: no DISPLAY: run it under xvfb-run (see --help)")
    for lab in labs():
        exe = os.path.join(args.bin, "lab%s_solution" % lab[:2])
        out = os.path.join(args.out, lab + "-window.png")
        r = subprocess.run([exe, "--window", "--frames", "3", "--size", "800x600", "--screenshot", out],
                           capture_output=True, text=True, timeout=120)
        if r.returncode != 0:
            sys.exit("window_screenshots: %s failed (%d): %s" % (exe, r.returncode, r.stderr))
        os.remove(out + ".txt")  # the panel's description, for the tests only
        print(out)


if __name__ == "__main__":
    main()
