"""The files of a class's grading (grader/batch.py): written atomically, removed though a probe
may still be writing, read as JSON or None; the class's folders closed to student code; the
batch's own temporary folder."""
import errno
import json
import os
import shutil
import struct
import tempfile
import threading
import time

def write_atomic(path, text, tmp_dir):
    """Writes text to a file in tmp_dir (same filesystem) and renames it over path."""
    os.makedirs(tmp_dir, exist_ok=True)
    tmp = os.path.join(tmp_dir, os.path.basename(path) + f".tmp-{os.getpid()}-{threading.get_ident()}")
    with open(tmp, "w", encoding="utf-8", newline="") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def remove_tree(path):
    """rmtree that survives a file vanishing or appearing meanwhile (a probe orphaned by a
    killed grader may still be writing for a moment)."""
    for attempt in range(20):
        try:
            shutil.rmtree(path)
            return
        except FileNotFoundError:
            return
        except OSError:
            time.sleep(0.1 * (attempt + 1))
    shutil.rmtree(path, ignore_errors=True)


def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


# --- closing the class to student code ------------------------------------------------------

STUDENT_GROUP = 999999  # grader/view.hpp, kStudentGroup: every student process of the fallback
ACL_USER_OBJ, ACL_USER, ACL_GROUP_OBJ, ACL_GROUP, ACL_MASK, ACL_OTHER = 0x01, 0x02, 0x04, 0x08, 0x10, 0x20
NO_ID = 0xFFFFFFFF


def close_to_students(path):
    """Refuses the student group everything in the folder `path` with an ACL entry, as
    grader::protect_trees does (grader/view.cpp, grader/process.cpp set_student_group_acl):
    POSIX ACLs check a matching group entry and do not fall through to "other", so every other
    user keeps what it had. Where the file system has no ACLs, the folder's "other" bits go.
    Returns what was done, for the messages."""
    st = os.stat(path)
    try:
        raw = os.getxattr(path, "system.posix_acl_access")
        entries = [struct.unpack_from("<HHI", raw, 4 + 8 * i) for i in range((len(raw) - 4) // 8)]
    except OSError as e:
        if e.errno in (errno.ENOTSUP, errno.EOPNOTSUPP):
            os.chmod(path, st.st_mode & 0o7770)
            return "closed to all other users (no ACLs there)"
        # No ACL yet: the one the mode stands for.
        entries = [(ACL_USER_OBJ, (st.st_mode >> 6) & 7, NO_ID), (ACL_GROUP_OBJ, (st.st_mode >> 3) & 7, NO_ID),
                   (ACL_OTHER, st.st_mode & 7, NO_ID)]
    if (ACL_GROUP, 0, STUDENT_GROUP) in entries:
        return "closed to student code"
    entries = [e for e in entries if not (e[0] == ACL_GROUP and e[2] == STUDENT_GROUP)]
    entries.append((ACL_GROUP, 0, STUDENT_GROUP))
    if not any(e[0] == ACL_MASK for e in entries):
        mask = 0
        for tag, perm, _ in entries:
            if tag in (ACL_USER, ACL_GROUP_OBJ, ACL_GROUP):
                mask |= perm
        entries.append((ACL_MASK, mask, NO_ID))
    entries.sort(key=lambda e: (e[0], e[2]))
    data = struct.pack("<I", 2) + b"".join(struct.pack("<HHI", *e) for e in entries)
    try:
        os.setxattr(path, "system.posix_acl_access", data)
    except OSError as e:
        if e.errno not in (errno.ENOTSUP, errno.EOPNOTSUPP):
            raise
        os.chmod(path, st.st_mode & 0o7770)
        return "closed to all other users (no ACLs there)"
    return "closed to student code"


def inside(path, tree):
    path, tree = os.path.realpath(path), os.path.realpath(tree)
    return path == tree or path.startswith(tree.rstrip("/") + "/")


def batch_tmp_root(out, protected):
    """The batch's own temporary folder, in the system's temporary folder unless that lies in
    a protected tree (then /tmp): passable by the fallback's student uids (mode 0711), whose
    scratch folders are below it. Its path is kept in DIR/.work/tmp-root, so that the next run
    removes it if this one dies."""
    base = tempfile.gettempdir()
    if any(inside(base, t) for t in protected):
        base = "/tmp"
    root = tempfile.mkdtemp(prefix="bumplab-batch-", dir=base)
    os.chmod(root, 0o711)
    write_atomic(os.path.join(out, ".work", "tmp-root"), root + "\n", os.path.join(out, ".work"))
    return root


def remove_dead_tmp_root(out):
    """The temporary folder of a run that died, named in DIR/.work/tmp-root."""
    try:
        with open(os.path.join(out, ".work", "tmp-root"), encoding="utf-8") as f:
            root = f.read().strip()
    except OSError:
        return
    if os.path.basename(root).startswith("bumplab-batch-") and os.path.isdir(root) and not os.path.islink(root):
        remove_tree(root)
