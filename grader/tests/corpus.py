"""The corpus's entries, found by name.

A lab's entries live in the lab's own folder, scenes/NN-topic/instructor-only/corpus/NAME/; the
entries of no one lab (00-solutions, the attacks h-*) in grader/tests/submissions/NAME/. Each
holds expect.json (grader/tests/run_corpus.py says the rest). A name is one entry's in the whole
tree: two folders of one name are an error, not a choice.
"""
import glob
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SHARED = os.path.join("grader", "tests", "submissions")
PER_LAB = os.path.join("scenes", "[0-9][0-9]-*", "instructor-only", "corpus")


class CorpusError(Exception):
    pass


def entries(root=ROOT):
    """{name: folder} of every entry (a folder with expect.json), in name order."""
    found = {}
    for pattern in (SHARED, PER_LAB):
        for expect in glob.glob(os.path.join(root, pattern, "*", "expect.json")):
            folder = os.path.dirname(expect)
            name = os.path.basename(folder)
            if name in found:
                raise CorpusError("corpus entry %s is in two folders: %s and %s; rename one"
                                  % (name, os.path.relpath(found[name], root), os.path.relpath(folder, root)))
            found[name] = folder
    return dict(sorted(found.items()))


def entry_dir(name, root=ROOT):
    """The folder of entry NAME (its expect.json need not exist yet: a new entry's folder is
    its lab's when NAME starts with a lab's number, else grader/tests/submissions/)."""
    have = entries(root)
    if name in have:
        return have[name]
    labs = glob.glob(os.path.join(root, "scenes", name[:2] + "-*", "instructor-only"))
    if name[:2].isdigit() and len(labs) == 1:
        return os.path.join(labs[0], "corpus", name)
    return os.path.join(root, SHARED, name)
