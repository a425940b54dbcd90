#!/usr/bin/env python3
"""handout_systems.py ROOT [--write]: every handout's "On your system" section is docs/systems.md's.

docs/systems.md holds the block (between its `<!-- block -->` and `<!-- end -->` lines) with
`NN` for the lab's number. Each handout docs/labs/NN-topic.md holds a copy between the markers
below, with its own number. Without --write: exits 1, naming each handout whose copy is
missing or differs (and what to run); with --write: writes the copies (a new one goes before
"## Checking your work"), each handout written to a temporary file and renamed into place.
Exits 2 when docs/systems.md or the handouts are missing (nothing to check is no pass).
"""
import os
import re
import sys

BEGIN = "<!-- systems: copied from docs/systems.md by tools/handout_systems.py --write; edit it there -->"
END = "<!-- systems: end -->"


def source_block(root):
    path = os.path.join(root, "docs", "systems.md")
    try:
        text = open(path, encoding="utf-8").read()
    except OSError as e:
        sys.exit("handout_systems.py: %s cannot be read (%s): it is the one source of the handouts' section" % (path, e.strerror))
    m = re.search(r"^<!-- block -->\n(.*?)^<!-- end -->$", text, re.S | re.M)
    if not m:
        print("handout_systems.py: %s has no <!-- block --> ... <!-- end --> lines" % path, file=sys.stderr)
        sys.exit(2)
    return m.group(1)


def expected(block, nn):
    # labNN, `demo NN`, `check NN`: the lab's number wherever the block says NN.
    return BEGIN + "\n" + re.sub(r"NN", nn, block) + END + "\n"


def updated(text, want):
    if BEGIN in text:
        start = text.index(BEGIN)
        end = text.find(END, start)
        if end < 0:
            return None
        return text[:start] + want + text[end + len(END) + 1:]
    at = text.find("## Checking your work")
    if at < 0:
        return None
    return text[:at] + want + "\n" + text[at:]


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip().splitlines()[0], file=sys.stderr)
        return 2
    root, write = argv[1], "--write" in argv[2:]
    block = source_block(root)
    labs = os.path.join(root, "docs", "labs")
    handouts = sorted(n for n in os.listdir(labs) if re.match(r"^\d\d-.*\.md$", n)) if os.path.isdir(labs) else []
    if not handouts:
        print("handout_systems.py: no handout in %s" % labs, file=sys.stderr)
        return 2
    wrong = []
    for name in handouts:
        path = os.path.join(labs, name)
        text = open(path, encoding="utf-8").read()
        want = expected(block, name[:2])
        new = updated(text, want)
        if new is None:
            wrong.append("%s: no \"## Checking your work\" to put the section before, or a begin marker without its end" % path)
            continue
        if new == text:
            continue
        if write:
            tmp = path + ".tmp"
            with open(tmp, "w", encoding="utf-8") as f:
                f.write(new)
            os.replace(tmp, path)
            print("wrote the section into %s" % path)
        else:
            wrong.append("%s: its \"On your system\" section is not docs/systems.md's" % path)
    for w in wrong:
        print("handout_systems.py: " + w, file=sys.stderr)
    if wrong:
        print("  run: python3 tools/handout_systems.py . --write (after editing docs/systems.md, never a handout)", file=sys.stderr)
        return 1
    print("%d handouts: each \"On your system\" section is docs/systems.md's" % len(handouts))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
