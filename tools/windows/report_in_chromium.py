#!/usr/bin/env python3
"""The self-check's report opened in headless Chromium, for tools/windows-check and
tools/macos-profile-check: the page loads and shows the total of its results.json, and a
screenshot of it is kept.

  report_in_chromium.py DIR   (DIR: a self-check's out/check copy, with report.html and results.json)

Writes DIR-dom.html (the page as Chromium built it) and DIR-report.png (1100 x 1400) beside
DIR. Prints one line: what the page shows and where the screenshot is, or what went wrong.
Exit 0 when the page shows the total ("60 / 72") and the screenshot was made, 1 when not,
2 when results.json cannot be read or there is no chromium.
"""
import json
import os
import shutil
import subprocess
import sys

# No GPU, no sandbox (the checks may run as root), no network; 5 s of the page's own time for
# its scripts to lay it out.
CHROMIUM = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--virtual-time-budget=5000"]


def chromium(args):
    """What headless Chromium prints given ARGS (nothing when it takes over 2 minutes)."""
    try:
        return subprocess.run(["chromium", *CHROMIUM, *args], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                              timeout=120, check=False).stdout
    except subprocess.TimeoutExpired:
        return b""


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    folder = os.path.abspath(sys.argv[1])
    try:
        with open(os.path.join(folder, "results.json"), encoding="utf-8") as f:
            res = json.load(f)
        total = "%g / %g" % (res["score"], sum(t["max_score"] for t in res["tests"]))
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"{folder}: no grader's results.json ({e})")
        return 2
    if shutil.which("chromium") is None:
        print("no chromium to open the report in (apt-get install chromium)")
        return 2
    page, dom, png = "file://" + os.path.join(folder, "report.html"), folder + "-dom.html", folder + "-report.png"
    for f in (dom, png):
        if os.path.exists(f):
            os.remove(f)
    with open(dom, "wb") as out:
        out.write(chromium(["--dump-dom", page]))
    chromium(["--hide-scrollbars", "--window-size=1100,1400", "--screenshot=" + png, page])
    with open(dom, encoding="utf-8", errors="replace") as f:
        text = f.read()
    shot = os.path.exists(png) and os.path.getsize(png) > 0
    if total in text and shot:
        print(f"shows {total}; screenshot {png}")
        return 0
    print((f'no "{total}" in its page' if text else "nothing loaded") + ("" if shot else ", no screenshot"))
    return 1


if __name__ == "__main__":
    sys.exit(main())
