#!/usr/bin/env python3
"""A lab's window driven by real X input (cmake/SystemTests.cmake, under xvfb-run).

xdotool sends the X server the events a person makes: H (the keys are listed), a toggle's key,
a mouse drag, two scroll steps and a resize of the window, then Esc. The test requires:
  - H prints the lab's key list, and the toggle's key switches the toggle (and says so);
  - the drag turns the orbit camera by 0.5 degree a pixel (yaw and pitch), each scroll step
    brings it 10% closer, the window's frames follow the new size;
  - Esc ends the program (status 0) and it prints the options of its last view, which
    rendered offscreen give exactly the pixels of the window's last frame (--screenshot).
The panel is hidden (--no-panel: the drag starts where it would be); panel_window_test.py
drives it. The default view comes from a first run of one frame with no input. The scene must
not move by itself (lab 04's torus does not; the other labs' lights circle with time).

Prints "bumplab-skip: ..." and exits 77 (ctest's skip) when xdotool is missing: ./bumplab test
installs it in the instructors' tree (TEST_PACKAGES); a student's copy need not have it.

usage: window_input_test.py --exe LAB_EXECUTABLE --toggle NAME --key KEY --work DIR
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import time

SKIP = 77
DRAG = (40, -20)   # pixels: right and up
SCROLLS = 2        # steps towards the target (X button 4)
SIZE = (240, 180)  # the window at start
RESIZED = (300, 200)


def fail(msg):
    sys.exit("window input: " + msg)


def xdotool(*args, timeout=20):
    r = subprocess.run(["xdotool", *map(str, args)], capture_output=True, text=True, timeout=timeout)
    if r.returncode != 0:
        fail("xdotool %s failed (%d): %s" % (" ".join(map(str, args)), r.returncode, r.stderr.strip()))
    return r.stdout


def last_view(text):
    """The options of the line 'the last view, offscreen: --out FILE.png ...', as a list."""
    m = re.search(r"^the last view, offscreen: --out FILE\.png (.*)$", text, re.M)
    if not m:
        fail("no 'the last view, offscreen:' line in the program's output:\n" + text)
    return m.group(1).split()


def option(opts, name):
    try:
        return opts[opts.index(name) + 1]
    except (ValueError, IndexError):
        fail("the last view has no %s: %s" % (name, " ".join(opts)))


def wait_for(path, pattern, proc, seconds=30):
    """Waits until the file at path matches pattern (the program has handled an event)."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        with open(path, errors="replace") as f:
            text = f.read()
        if re.search(pattern, text, re.M):
            return text
        if proc.poll() is not None:
            fail("the program ended (%d) before printing /%s/:\n%s" % (proc.returncode, pattern, text))
        time.sleep(0.05)
    fail("nothing matched /%s/ within %d s:\n%s" % (pattern, seconds, text))


def ready(work):
    """Whether X input can be sent (else it says why, for ctest's skip), with an empty work folder."""
    if not shutil.which("xdotool"):
        print("bumplab-skip: xdotool is not installed (apt-get install xdotool); ./bumplab test installs it "
              "where grader/tests exists")
        return False
    if not os.environ.get("DISPLAY"):
        fail("no DISPLAY: run it under xvfb-run")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    return True


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True)
    ap.add_argument("--toggle", required=True, help="a toggle of the scene, on at start")
    ap.add_argument("--key", required=True, help="its key, as xdotool names it (b)")
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    if not ready(args.work):
        return SKIP
    size = "%dx%d" % SIZE

    # The default view: one frame, no input.
    r = subprocess.run([args.exe, "--window", "--no-panel", "--frames", "1", "--size", size],
                       capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        fail("the one-frame window failed (%d): %s" % (r.returncode, r.stderr))
    yaw0, pitch0, dist0 = map(float, option(last_view(r.stdout), "--camera").split(","))
    usage = subprocess.run([args.exe, "--help"], capture_output=True, text=True, timeout=60).stdout
    toggle_lines = [l for l in usage.splitlines() if re.match(r"^  [A-Z0-9] ", l)]
    if not toggle_lines:
        fail("--help lists no toggle keys:\n" + usage)

    shot = os.path.join(args.work, "window.png")
    out_path = os.path.join(args.work, "window.out")
    with open(out_path, "w") as out:
        proc = subprocess.Popen([args.exe, "--window", "--no-panel", "--size", size, "--screenshot", shot],
                                stdout=out, stderr=subprocess.STDOUT)
    try:
        wid = xdotool("search", "--sync", "--onlyvisible", "--pid", proc.pid, timeout=60).split()[0]
        xdotool("windowfocus", "--sync", wid)
        xdotool("key", "h")
        wait_for(out_path, r"^window keys:", proc)
        xdotool("key", args.key)
        wait_for(out_path, r": off$", proc)
        # The drag: to the start, press, to the end, release (XTEST, as a real mouse).
        xdotool("mousemove", "--window", wid, 100, 90)
        xdotool("mousedown", 1)
        xdotool("mousemove", "--window", wid, 100 + DRAG[0], 90 + DRAG[1])
        xdotool("mouseup", 1)
        for _ in range(SCROLLS):
            xdotool("click", 4)
        xdotool("windowsize", "--sync", wid, *RESIZED)
        # The X server delivers events in order: by the time Esc is handled, so are the drag,
        # the scrolls and the resize, and the frame drawn then is the screenshot.
        xdotool("key", "Escape")
        rc = proc.wait(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()
        fail("the window did not end within 60 s of Esc")
    finally:
        if proc.poll() is None:
            proc.kill()
    with open(out_path, errors="replace") as f:
        text = f.read()
    if rc != 0:
        fail("the window ended with status %d:\n%s" % (rc, text))

    problems = []
    for line in toggle_lines:
        if line not in text:
            problems.append("H did not list '%s'" % line.strip())
    if not re.search(r"^.*: off$", text, re.M):
        problems.append("the key %s printed no toggle switched off" % args.key)
    opts = last_view(text)
    if option(opts, "--size") != "%dx%d" % RESIZED:
        problems.append("the last frame is %s, not the resized %dx%d" % ((option(opts, "--size"),) + RESIZED))
    if "--set" not in opts or "%s=off" % args.toggle not in opts:
        problems.append("the last view does not have --set %s=off: %s" % (args.toggle, " ".join(opts)))
    yaw, pitch, dist = map(float, option(opts, "--camera").split(","))
    # 0.5 degree a pixel: dragging right turns the yaw down, dragging up the pitch down.
    want = (yaw0 - 0.5 * DRAG[0], pitch0 + 0.5 * DRAG[1], dist0 * 0.9 ** SCROLLS)
    for name, got, exp in zip(("yaw", "pitch", "distance"), (yaw, pitch, dist), want):
        if abs(got - exp) > 1e-4 * max(1.0, abs(exp)):
            problems.append("camera %s %.6g after the input, expected %.6g (from %s)" %
                            (name, got, exp, option(last_view(r.stdout), "--camera")))
    again = os.path.join(args.work, "offscreen.png")
    r2 = subprocess.run([args.exe, "--out", again, *opts], capture_output=True, text=True, timeout=60)
    if r2.returncode != 0:
        problems.append("rendering the last view offscreen failed (%d): %s" % (r2.returncode, r2.stderr))
    elif open(again, "rb").read() != open(shot, "rb").read():
        problems.append("the last view rendered offscreen (%s) differs from the window's last frame (%s)"
                        % (again, shot))
    if problems:
        fail("\n  ".join(["%d problem(s):" % len(problems)] + problems) + "\n--- the program's output:\n" + text)
    print("window input: H, %s, a drag of %s px, %d scroll steps, a resize to %dx%d and Esc all acted; "
          "the last view's options render the window's last frame exactly" % ((args.key, DRAG, SCROLLS) + RESIZED))
    return 0


if __name__ == "__main__":
    sys.exit(main())
