#!/usr/bin/env python3
"""The house's two shape rules, checked on the real code (a ctest: "house: ...").

  python3 tools/house_check.py --build BUILD [--source ROOT] [--only sizes|arrows] [--list]

sizes:  no function in framework/, scenes/, tangents/ or grader/ is over 100 lines, no file
        there over 600 lines (tests and generated code aside; docs/architecture.md). Functions
        are found by clang's parser (libclang, the library of the clang package that ./bumplab
        installs, called through ctypes), reading every source of the build's
        compile_commands.json with the build's own flags; a function's lines run from the first
        line of its declaration (template<> and return type included) to its closing brace,
        lambdas and local classes inside it counted with it. A file of these parts that this
        build does not compile (another platform's backend) is parsed with the flags of a
        source beside it.
arrows: the #include lines between the parts run one way (PARTS below): a part includes
        only itself and the parts listed for it; docs/architecture.md's arrows block (after
        "<!-- house-arrows:") must be the same table, so the page cannot drift from the check.

Without libclang the sizes check prints "bumplab-skip:" and the test counts as skipped; a
missing compile_commands.json, a source it names that is not there, or a part's folder that is
not there fails. --list prints every function over 60 lines and every file over 400, with
their sizes, as well as what breaks a rule.
"""
import argparse
import ctypes
import ctypes.util
import fnmatch
import glob
import json
import os
import re
import shutil
import sys

MAX_FUNCTION_LINES = 100
MAX_FILE_LINES = 600

# The parts whose functions and files the sizes rule holds (issue 26, "Done when").
SIZED_PARTS = ("framework", "scenes", "tangents", "grader")

# What the sizes rule leaves out: tests and generated code.
NOT_SIZED = (
    "*_test.cpp", "*_gl_test.cpp", "*_glu_test.cpp", "*/test_*.py", "grader/tests/*",
    "scenes/*/instructor-only/*",  # a lab's corpus entries: submissions, test data
    "framework/test_main.cpp", "framework/gl_test_util.hpp",
)

# Files allowed over the limits for now, each with its reason; the check still lists them.
ALLOWED_FOR_NOW = {
}

# The parts, bottom to top, and what each may include besides itself (docs/architecture.md,
# "Arrows", whose block must say the same). A folder that is a part's is matched before its parent's.
PARTS = {
    "framework": set(),
    "tangents": {"framework"},                # the fast generator: meshes in, tangents out
    "grader/isolation": {"framework"},
    "grader/probe": {"framework", "grader/isolation"},  # the probe runtime: its filter, nothing of a lab
    "scenes": {"framework", "tangents", "grader/probe"},  # tangents_main.cpp; each lab's probe.cpp
    "labs": {"framework", "scenes"},          # a lab's code includes its header (scenes/NN/labNN.hpp)
    "solutions": {"framework", "scenes"},
    "grader": {"framework", "scenes", "grader/isolation"},
    "bench": {"framework", "tangents", "scenes"},
    "fuzz": {"framework", "scenes", "grader", "grader/isolation", "grader/probe"},  # the readers' fuzzers
    "tools": {"framework", "tangents", "scenes"},
}
# Includes that run up the parts on purpose: (includer pattern, included part) -> reason.
ARROWS_ALLOWED = {
    ("tangents/tangents_test.cpp", "scenes"):
        "the fast generator's test holds it against lab 05's solution on the labs' meshes",
}

SOURCE_SUFFIXES = (".cpp", ".hpp", ".h", ".c", ".cc")


def part_of(rel):
    """The part a repository path belongs to, or None."""
    for part in sorted(PARTS, key=len, reverse=True):
        if rel == part or rel.startswith(part + "/"):
            return part
    return None


def matches(rel, patterns):
    return any(fnmatch.fnmatch(rel, p) for p in patterns)


def allowed_reason(rel):
    for pattern, reason in ALLOWED_FOR_NOW.items():
        if fnmatch.fnmatch(rel, pattern):
            return reason
    return None


# ---- libclang, through ctypes ----------------------------------------------------------------

class CXCursor(ctypes.Structure):
    _fields_ = [("kind", ctypes.c_int), ("xdata", ctypes.c_int), ("data", ctypes.c_void_p * 3)]


class CXSourceLocation(ctypes.Structure):
    _fields_ = [("ptr_data", ctypes.c_void_p * 2), ("int_data", ctypes.c_uint)]


class CXSourceRange(ctypes.Structure):
    _fields_ = [("ptr_data", ctypes.c_void_p * 2), ("begin_int_data", ctypes.c_uint),
                ("end_int_data", ctypes.c_uint)]


class CXString(ctypes.Structure):
    _fields_ = [("data", ctypes.c_void_p), ("private_flags", ctypes.c_uint)]


# CXCursorKind values (clang-c/Index.h); stable across clang releases.
STRUCT_DECL, UNION_DECL, CLASS_DECL = 2, 3, 4
FUNCTION_DECL, CXX_METHOD, NAMESPACE, CONSTRUCTOR, DESTRUCTOR, CONVERSION = 8, 21, 22, 24, 25, 26
FUNCTION_TEMPLATE, CLASS_TEMPLATE, CLASS_TEMPLATE_PARTIAL, LINKAGE_SPEC = 30, 31, 32, 23
FUNCTIONS = {FUNCTION_DECL, CXX_METHOD, CONSTRUCTOR, DESTRUCTOR, CONVERSION, FUNCTION_TEMPLATE}
SCOPES = {NAMESPACE, STRUCT_DECL, UNION_DECL, CLASS_DECL, CLASS_TEMPLATE, CLASS_TEMPLATE_PARTIAL,
          LINKAGE_SPEC}
VISIT_CONTINUE = 1
VISITOR = ctypes.CFUNCTYPE(ctypes.c_int, CXCursor, CXCursor, ctypes.py_object)
PARSE_INCOMPLETE, PARSE_KEEP_GOING = 0x02, 0x200


def find_libclang():
    """libclang of the clang on PATH (its lib folder beside bin/), else any the loader knows."""
    candidates = []
    for compiler in ("clang++", "clang"):
        path = shutil.which(compiler)
        if path:
            lib = os.path.join(os.path.dirname(os.path.dirname(os.path.realpath(path))), "lib")
            candidates += sorted(glob.glob(os.path.join(lib, "libclang.so*")))
            candidates += sorted(glob.glob(os.path.join(lib, "libclang-*.so*")))
    candidates += sorted(glob.glob("/usr/lib/llvm-*/lib/libclang.so*"), reverse=True)
    name = ctypes.util.find_library("clang")
    if name:
        candidates.append(name)
    for c in candidates:
        try:
            return ctypes.CDLL(c)
        except OSError:
            continue
    return None


class Clang:
    def __init__(self, lib):
        self.lib = lib
        lib.clang_createIndex.restype = ctypes.c_void_p
        lib.clang_createIndex.argtypes = [ctypes.c_int, ctypes.c_int]
        lib.clang_parseTranslationUnit.restype = ctypes.c_void_p
        lib.clang_parseTranslationUnit.argtypes = [
            ctypes.c_void_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_char_p), ctypes.c_int,
            ctypes.c_void_p, ctypes.c_uint, ctypes.c_uint]
        lib.clang_disposeTranslationUnit.argtypes = [ctypes.c_void_p]
        lib.clang_getTranslationUnitCursor.restype = CXCursor
        lib.clang_getTranslationUnitCursor.argtypes = [ctypes.c_void_p]
        lib.clang_visitChildren.argtypes = [CXCursor, VISITOR, ctypes.py_object]
        lib.clang_getCursorExtent.restype = CXSourceRange
        lib.clang_getCursorExtent.argtypes = [CXCursor]
        lib.clang_getRangeStart.restype = CXSourceLocation
        lib.clang_getRangeStart.argtypes = [CXSourceRange]
        lib.clang_getRangeEnd.restype = CXSourceLocation
        lib.clang_getRangeEnd.argtypes = [CXSourceRange]
        lib.clang_getSpellingLocation.argtypes = [
            CXSourceLocation, ctypes.POINTER(ctypes.c_void_p), ctypes.POINTER(ctypes.c_uint),
            ctypes.POINTER(ctypes.c_uint), ctypes.POINTER(ctypes.c_uint)]
        lib.clang_getFileName.restype = CXString
        lib.clang_getFileName.argtypes = [ctypes.c_void_p]
        lib.clang_getCString.restype = ctypes.c_char_p
        lib.clang_getCString.argtypes = [CXString]
        lib.clang_disposeString.argtypes = [CXString]
        lib.clang_isCursorDefinition.restype = ctypes.c_uint
        lib.clang_isCursorDefinition.argtypes = [CXCursor]
        lib.clang_getCursorSpelling.restype = CXString
        lib.clang_getCursorSpelling.argtypes = [CXCursor]
        lib.clang_getCursorSemanticParent.restype = CXCursor
        lib.clang_getCursorSemanticParent.argtypes = [CXCursor]
        self.index = lib.clang_createIndex(0, 0)
        self.file_names = {}

    def string(self, cxstring):
        s = self.lib.clang_getCString(cxstring)
        self.lib.clang_disposeString(cxstring)
        return s.decode("utf-8", "replace") if s else ""

    def where(self, location):
        f, line = ctypes.c_void_p(), ctypes.c_uint()
        self.lib.clang_getSpellingLocation(location, ctypes.byref(f), ctypes.byref(line), None, None)
        if not f.value:
            return None, 0
        name = self.file_names.get(f.value)
        if name is None:
            name = self.file_names[f.value] = os.path.realpath(self.string(self.lib.clang_getFileName(f)))
        return name, line.value

    def functions(self, source, args, inside):
        """(file, first line, last line, name) of every function defined in a file for which
        inside(file) is true, as the parse of `source` with `args` sees them."""
        argv = (ctypes.c_char_p * len(args))(*[a.encode() for a in args])
        tu = self.lib.clang_parseTranslationUnit(self.index, source.encode(), argv, len(args), None,
                                                 0, PARSE_INCOMPLETE | PARSE_KEEP_GOING)
        if not tu:
            raise RuntimeError(f"libclang could not parse {source}")
        found = []
        self.file_names = {}  # a CXFile lives as long as its translation unit

        def visit(cursor, _parent, _data):
            extent = self.lib.clang_getCursorExtent(cursor)
            start_file, start = self.where(self.lib.clang_getRangeStart(extent))
            if start_file is None or not inside(start_file):
                return VISIT_CONTINUE
            kind = cursor.kind
            if kind in FUNCTIONS:
                if self.lib.clang_isCursorDefinition(cursor):
                    end_file, end = self.where(self.lib.clang_getRangeEnd(extent))
                    if end_file == start_file:
                        name = self.string(self.lib.clang_getCursorSpelling(cursor))
                        scope = self.lib.clang_getCursorSemanticParent(cursor)
                        if scope.kind in SCOPES - {NAMESPACE, LINKAGE_SPEC}:
                            name = self.string(self.lib.clang_getCursorSpelling(scope)) + "::" + name
                        found.append((start_file, start, end, name))
            elif kind in SCOPES:
                self.lib.clang_visitChildren(cursor, callback, None)
            return VISIT_CONTINUE

        callback = VISITOR(visit)
        self.lib.clang_visitChildren(self.lib.clang_getTranslationUnitCursor(tu), callback, None)
        self.lib.clang_disposeTranslationUnit(tu)
        return found


# ---- compile commands ------------------------------------------------------------------------

def parse_args_of(entry):
    """The compiler's arguments of a compile_commands.json entry, for libclang: the compiler,
    the output and the source dropped; a relative -I made absolute."""
    args = entry["arguments"] if "arguments" in entry else split_command(entry["command"])
    out, skip = [], False
    for a in args[1:]:
        if skip:
            skip = False
            continue
        if a in ("-o", "-c"):
            skip = a == "-o"
            continue
        if a == entry["file"] or os.path.realpath(os.path.join(entry["directory"], a)) == os.path.realpath(entry["file"]):
            continue
        if a.startswith("-I") and len(a) > 2 and not os.path.isabs(a[2:]):
            a = "-I" + os.path.join(entry["directory"], a[2:])
        out.append(a)
    # g++'s options clang does not know are warnings, never errors; the precompiled header of a
    # submission's compiles is g++'s (.gch), which clang does not read: its header is read.
    return out + ["-Wno-unknown-warning-option", "-Wno-ignored-optimization-argument"]


def split_command(command):
    import shlex
    return shlex.split(command)


# ---- sizes ------------------------------------------------------------------------------------

def repo_files(root, parts, suffixes):
    """Every file of `parts` with one of `suffixes`, as repository paths (git's view where the
    tree is a checkout, else the folder's)."""
    out = []
    for part in parts:
        folder = os.path.join(root, part)
        if not os.path.isdir(folder):
            raise SystemExit(f"house: {part}/ is not in {root}: nothing to check there")
        for dirpath, dirnames, filenames in os.walk(folder):
            dirnames[:] = [d for d in dirnames if d not in ("__pycache__", "node_modules", "build")]
            for f in filenames:
                if f.endswith(suffixes):
                    out.append(os.path.relpath(os.path.join(dirpath, f), root))
    return sorted(out)


def file_key(path):
    st = os.stat(path)
    return [path, st.st_size, st.st_mtime_ns]


def load_cache(path, stamp):
    try:
        with open(path) as f:
            cache = json.load(f)
        return cache["entries"] if cache.get("stamp") == stamp else {}
    except (OSError, ValueError, KeyError):
        return {}


def measure_functions(root, build, entries, clang):
    """(repository path, first line, lines, name) of every function of the sized parts, from a
    parse of each source in `entries` (source -> its arguments). A parse is kept in
    BUILD/house_check.json with the size and time of every file it read, and reused while none
    of them changed."""
    root_real = os.path.realpath(root)
    sized = tuple(os.path.join(root_real, p) + os.sep for p in SIZED_PARTS)
    cache_path = os.path.join(build, "house_check.json")
    me = os.path.realpath(__file__)
    stamp = [str(clang.lib._name), file_key(me)]
    cache = load_cache(cache_path, stamp)
    new_cache, found = {}, {}
    for source, args in sorted(entries.items()):
        hit = cache.get(source)
        if hit and hit["args"] == args and all(
                os.path.exists(k[0]) and file_key(k[0]) == k for k in hit["inputs"]):
            functions = hit["functions"]
            new_cache[source] = hit
        else:
            functions = clang.functions(source, args, lambda f: f.startswith(sized))
            inputs = {source} | {f[0] for f in functions} | included_project_files(source, root_real)
            new_cache[source] = {"args": args, "functions": functions,
                                 "inputs": [file_key(p) for p in sorted(inputs) if os.path.exists(p)]}
        for path, first, last, name in functions:
            rel = os.path.relpath(path, root_real)
            found[(rel, first)] = (rel, first, last - first + 1, name)
    try:
        with open(cache_path + ".tmp", "w") as f:
            json.dump({"stamp": stamp, "entries": new_cache}, f)
        os.replace(cache_path + ".tmp", cache_path)
    except OSError:
        pass  # a read-only build folder: no cache, the same result
    return sorted(found.values())


INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def included_project_files(source, root_real, seen=None):
    """The project's files `source` includes, directly or not (quoted includes resolved
    beside the includer, then from the root): what a cached parse depends on besides itself."""
    seen = set() if seen is None else seen
    for target in includes_of(source, root_real, [root_real]):
        if target not in seen:
            seen.add(target)
            included_project_files(target, root_real, seen)
    return seen


def includes_of(path, root_real, include_dirs):
    """The files of the tree that `path`'s #include lines name, each resolved as the
    compiler does: a quoted name beside the includer first, then along `include_dirs`."""
    out = []
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = f.readlines()
    except OSError:
        return out
    for line in lines:
        m = INCLUDE.match(line)
        if not m:
            continue
        dirs = ([os.path.dirname(path)] if m.group(1) == '"' else []) + include_dirs
        for d in dirs:
            candidate = os.path.realpath(os.path.join(d, m.group(2)))
            if candidate.startswith(root_real + os.sep) and os.path.isfile(candidate):
                out.append(candidate)
                break
    return out


def count_lines(path):
    with open(path, "rb") as f:
        return f.read().count(b"\n")


def check_sizes(root, build, list_all):
    """Prints what breaks the sizes rule; returns the number of such things, or None when
    libclang is not there."""
    db_path = os.path.join(build, "compile_commands.json")
    if not os.path.isfile(db_path):
        raise SystemExit(f"house: {db_path} is not there (configure the build: ./bumplab build)")
    with open(db_path) as f:
        db = json.load(f)
    lib = find_libclang()
    if lib is None:
        print("bumplab-skip: libclang is not installed (Debian's clang package: ./bumplab build "
              "installs it), so no function's size was measured")
        return None
    clang = Clang(lib)
    root_real = os.path.realpath(root)

    # One parse per source of the sized parts (tests and generated code aside), with the
    # arguments of its first compile command.
    entries, by_folder = {}, {}
    for e in db:
        path = os.path.realpath(os.path.join(e["directory"], e["file"]))
        if not os.path.exists(path):
            raise SystemExit(f"house: {db_path} names {path}, which is not there (build again)")
        rel = os.path.relpath(path, root_real)
        if rel.startswith("..") or part_of(rel) is None or not rel.startswith(SIZED_PARTS):
            continue
        by_folder.setdefault(os.path.dirname(rel), parse_args_of(e))
        if not matches(rel, NOT_SIZED):
            entries.setdefault(path, parse_args_of(e))
    sources = [f for f in repo_files(root, SIZED_PARTS, (".cpp", ".cc", ".c"))
               if not matches(f, NOT_SIZED)]
    unparsed = []
    for rel in sources:
        path = os.path.join(root_real, rel)
        if path not in entries:
            flags = by_folder.get(os.path.dirname(rel))
            if flags is None:
                unparsed.append(rel)
            else:
                entries[path] = flags  # another platform's file: a neighbour's flags
    functions = measure_functions(root, build, entries, clang)

    problems = 0
    print(f"house: sizes: {len(entries)} sources parsed, {len(functions)} functions "
          f"(limit {MAX_FUNCTION_LINES} lines), files limited to {MAX_FILE_LINES} lines")
    for rel in unparsed:
        print(f"  NOT PARSED {rel}: no compile command in its folder to parse it with")
        problems += 1
    for rel, first, lines, name in functions:
        if matches(rel, NOT_SIZED):
            continue
        over = lines > MAX_FUNCTION_LINES
        if over or (list_all and lines > 60):
            reason = allowed_reason(rel) if over else None
            tag = "allowed for now (" + reason + ")" if reason else ("OVER" if over else "")
            print(f"  {lines:4d} lines  {rel}:{first} {name}  {tag}".rstrip())
            problems += over and not reason
    for rel in repo_files(root, SIZED_PARTS, SOURCE_SUFFIXES + (".py",)):
        if matches(rel, NOT_SIZED):
            continue
        n = count_lines(os.path.join(root, rel))
        over = n > MAX_FILE_LINES
        if over or (list_all and n > 400):
            reason = allowed_reason(rel) if over else None
            tag = "allowed for now (" + reason + ")" if reason else ("FILE OVER" if over else "file")
            print(f"  {n:4d} lines  {rel}  {tag}")
            problems += over and not reason
    return problems


# ---- arrows -----------------------------------------------------------------------------------

def check_arrows(root, build):
    """Prints every #include that runs up the parts; returns how many there are."""
    root_real = os.path.realpath(root)
    include_dirs = [root_real]
    db_path = os.path.join(build, "compile_commands.json")
    if not os.path.isfile(db_path):
        raise SystemExit(f"house: {db_path} is not there (configure the build: ./bumplab build)")
    with open(db_path) as f:
        for e in json.load(f):
            args = e["arguments"] if "arguments" in e else split_command(e["command"])
            for i, a in enumerate(args):
                d = a[2:] if a.startswith("-I") and len(a) > 2 else (
                    args[i + 1] if a in ("-I", "-isystem", "-iquote") and i + 1 < len(args) else None)
                if d:
                    d = os.path.realpath(os.path.join(e["directory"], d))
                    if d.startswith(root_real) and d not in include_dirs:
                        include_dirs.append(d)
    problems, arrows = 0, {}
    for rel in repo_files(root, PARTS, SOURCE_SUFFIXES):
        src = part_of(rel)
        for target in includes_of(os.path.join(root_real, rel), root_real, include_dirs):
            dst = part_of(os.path.relpath(target, root_real))
            if dst is None or dst == src:
                continue
            arrows.setdefault((src, dst), 0)
            arrows[(src, dst)] += 1
            if dst not in PARTS[src]:
                reason = next((r for (p, d), r in ARROWS_ALLOWED.items()
                               if fnmatch.fnmatch(rel, p) and d == dst), None)
                if reason is None:
                    print(f"  UP {rel} includes {os.path.relpath(target, root_real)} ({src} -> {dst})")
                    problems += 1
    print("house: arrows (includer -> included: #include lines):")
    for (src, dst), n in sorted(arrows.items()):
        print(f"  {src:17s} -> {dst:17s} {n}")
    return problems


ARROWS_DOC = "docs/architecture.md"
ARROWS_MARK = "<!-- house-arrows:"


def documented_arrows(root):
    """The parts table of docs/architecture.md's block after ARROWS_MARK: part -> parts."""
    path = os.path.join(root, ARROWS_DOC)
    if not os.path.isfile(path):
        raise SystemExit(f"house: {ARROWS_DOC} is not there: the arrows it documents cannot be compared")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    at = text.find(ARROWS_MARK)
    start = text.find("```\n", at)
    end = text.find("```", start + 4)
    if at < 0 or start < 0 or end < 0:
        raise SystemExit(f"house: {ARROWS_DOC} has no block after '{ARROWS_MARK}'")
    table = {}
    for line in text[start + 4:end].splitlines():
        if "->" not in line:
            continue
        part, _, below = line.partition("->")
        below = below.strip()
        table[part.strip()] = set() if below.startswith("(") else {b.strip() for b in below.split(",")}
    return table


def check_documented_arrows(root):
    """Prints how docs/architecture.md's table differs from PARTS; returns how many parts differ."""
    table, problems = documented_arrows(root), 0
    for part in sorted(set(table) | set(PARTS)):
        if table.get(part) != PARTS.get(part):
            print(f"  {ARROWS_DOC} says {part} -> {sorted(table.get(part, []))}, "
                  f"the checker's PARTS {sorted(PARTS.get(part, []))}")
            problems += 1
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", required=True, help="the build folder (its compile_commands.json)")
    ap.add_argument("--source", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--only", choices=("sizes", "arrows"))
    ap.add_argument("--list", action="store_true", help="also list what comes near the limits")
    a = ap.parse_args()
    problems, skipped = 0, False
    if a.only in (None, "arrows"):
        problems += check_arrows(a.source, a.build) + check_documented_arrows(a.source)
    if a.only in (None, "sizes"):
        n = check_sizes(a.source, a.build, a.list)
        skipped = n is None
        problems += n or 0
    if problems:
        print(f"house: {problems} thing(s) break the house's rules (docs/architecture.md)")
        return 1
    print("house: the sizes were not measured (above)" if skipped else "house: all within the rules")
    return 0


if __name__ == "__main__":
    sys.exit(main())
