#!/usr/bin/env python3
"""compare_pngs.py EXPECTED_DIR ACTUAL_DIR [--tolerance 8] [--max-fraction F]: how far two folders of PNGs differ.

For each PNG of EXPECTED_DIR also in ACTUAL_DIR (same name): the largest difference of any
channel (0-255) and the share of pixels where some channel differs by more than the tolerance
(default 8/255, the render tests' pixel_tolerance: scenes/NN-topic/rubric.json). Prints one line per
image and a last line with the worst of each; exits 1 if a file is missing or the sizes differ,
if EXPECTED_DIR holds no PNG, and with --max-fraction F (0.005: the render tests' max_fraction)
if an image has a larger share of pixels over the tolerance.
Standard library only (zlib): tools/distro-check runs it on a host that may have no imaging
library. 8-bit RGB and RGBA, non-interlaced: what bumplab writes (framework/image.cpp, stb).
"""
import os
import struct
import sys
import zlib


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, w, h, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(colour)
            if depth != 8 or channels is None or interlace:
                raise ValueError(f"{path}: only 8-bit, non-interlaced grey, RGB or RGBA PNGs")
        elif kind == b"IDAT":
            idat += body
    raw = zlib.decompress(idat)
    stride = w * channels
    rows, prev, at = [], bytearray(stride), 0
    for _ in range(h):
        kind, line = raw[at], bytearray(raw[at + 1:at + 1 + stride])
        at += 1 + stride
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, channels, rows


def compare(a, b, tolerance):
    wa, ha, ca, ra = a
    wb, hb, cb, rb = b
    if (wa, ha, ca) != (wb, hb, cb):
        return None
    largest, over = 0, 0
    for la, lb in zip(ra, rb):
        if la == lb:
            continue
        for x in range(0, len(la), ca):
            d = max(abs(la[x + k] - lb[x + k]) for k in range(ca))
            largest = max(largest, d)
            over += d > tolerance
    return largest, over / float(wa * ha)


def main():
    args = sys.argv[1:]
    tolerance, max_fraction = 8, None
    if "--tolerance" in args:
        i = args.index("--tolerance")
        tolerance = int(args[i + 1])
        del args[i:i + 2]
    if "--max-fraction" in args:
        i = args.index("--max-fraction")
        max_fraction = float(args[i + 1])
        del args[i:i + 2]
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    expected, actual = args
    names = sorted(n for n in os.listdir(expected) if n.endswith(".png"))
    bad, worst_max, worst_share, identical = 0, 0, 0.0, 0
    for n in names:
        other = os.path.join(actual, n)
        if not os.path.isfile(other):
            print(f"{n}: missing from {actual}")
            bad += 1
            continue
        r = compare(read_png(os.path.join(expected, n)), read_png(other), tolerance)
        if r is None:
            print(f"{n}: the sizes differ")
            bad += 1
            continue
        worst_max, worst_share = max(worst_max, r[0]), max(worst_share, r[1])
        identical += r[0] == 0
        over = max_fraction is not None and r[1] > max_fraction
        bad += over
        print(f"{n}: largest difference {r[0]}/255, {100 * r[1]:.3f}% of pixels over {tolerance}/255"
              + (f": more than {100 * max_fraction:.2f}%" if over else ""))
    print(f"{len(names)} images, {identical} identical: largest difference {worst_max}/255, "
          f"largest share over {tolerance}/255 {100 * worst_share:.3f}%")
    if not names:
        print(f"{expected}: no PNG to compare")
        return 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
