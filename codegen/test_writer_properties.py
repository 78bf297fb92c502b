"""The writer's promise over random folder states: nothing outside tririse's own files changes, and
tririse's files are the old or the new output whole, whatever the folder holds and wherever a run is
killed."""
import collections
import hashlib
import json
import os
import shutil
import stat
import tempfile

from hypothesis import event, given, settings
from hypothesis import strategies as st

from tririse.codegen import writer
from tririse.codegen.writer_lock import LOCK_MARKER
from tririse.codegen.writer_manifest import LOCK, MANIFEST, PLAN, STAGING, OutputError

NAMES = ["a.c", "b.h", "d/x.c", "d/y.c", "e/f/z.c", "CMakeLists.txt"]
FOREIGN = ["notes.md", "d/mine.c", "e/own.txt", "g/h.txt", "a.c"]
BANNER = "/*\n * tricopter.c: generated — do not edit.\n * Generator: tririse 0.1.0\n */\n"
KINDS = ["edit", "delete", "foreign", "banner", "link_in_file", "link_out_file", "link_out_dir", "stale_incomplete",
         "stale_complete", "tamper_manifest", "truncate_manifest", "wrong_hash", "read_only", "link_over_owned",
         "stale_cut_plan", "staging_user_file", "staging_link", "lock_user", "lock_stale"]
#: The kinds after which a run first finishes or removes what a killed run left, even when it then refuses.
STALE = {"stale_incomplete", "stale_complete", "stale_cut_plan", "lock_stale"}
KILL_CALLS = ["replace", "unlink", "fsync", "rename", "rmdir"]

outputs = st.dictionaries(st.sampled_from(NAMES), st.sampled_from(["1", "2", "3\n4", ""]), max_size=4) \
    .filter(lambda d: not ("e/f/z.c" in d and "e" in d))
perturbation = st.tuples(st.sampled_from(KINDS), st.integers(0, 5), st.sampled_from(["x", "y\n"]))


def _snapshot(top):
    """Every entry below ``top``, symlinks not followed."""
    snap = {}
    for root, dirs, names in os.walk(top):
        for n in dirs + names:
            p = os.path.join(root, n)
            rel = os.path.relpath(p, top)
            st_ = os.lstat(p)
            if stat.S_ISLNK(st_.st_mode):
                snap[rel] = ("link", os.readlink(p))
            elif stat.S_ISDIR(st_.st_mode):
                snap[rel] = ("dir",)
            else:
                with open(p, "rb") as fh:
                    snap[rel] = ("file", fh.read(), stat.S_IMODE(st_.st_mode))
        dirs[:] = [d for d in dirs if not os.path.islink(os.path.join(root, d))]
    return snap


def _manifest(path):
    """{name: sha256} of the manifest at ``path``, read independently of the writer ({} if none or bad)."""
    try:
        with open(path, "rb") as fh:
            files = json.loads(fh.read().decode())["files"]
        return files if isinstance(files, dict) else {}
    except (OSError, ValueError, KeyError, TypeError):
        return {}


def _regular(out, name):
    """The bytes of ``out/name`` if every folder on the way is a real folder and it is a regular file."""
    p = out
    for part in name.split("/")[:-1]:
        p = os.path.join(p, part)
        if not os.path.isdir(p) or os.path.islink(p):
            return None
    p = os.path.join(p, name.split("/")[-1])
    if os.path.islink(p) or not os.path.isfile(p):
        return None
    with open(p, "rb") as fh:
        return fh.read()


def _absent(out, name):
    """Whether nothing, not even a symlink or a file on the way, is at ``out/name``."""
    p = out
    for part in name.split("/"):
        p = os.path.join(p, part)
        if not os.path.lexists(p):
            return True
        if os.path.islink(p) or not os.path.isdir(p) and p != os.path.join(out, name):
            return False
    return False


def _tririses(out, manifest):
    """{name: bytes} of the files of ``out`` the manifest names with their recorded bytes."""
    have = {n: _regular(out, n) for n in manifest}
    return {n: b for n, b in have.items() if b is not None and hashlib.sha256(b).hexdigest() == manifest[n]}


def _ancestors(names):
    return {"/".join(n.split("/")[:i]) for n in names for i in range(1, n.count("/") + 1)}


def _killed_write(files, out, k, calls, keep=False, overwrite=False):
    """Run write_tree in a forked child that dies (os._exit: no cleanup runs) at its k-th call of any of
    ``calls``; its exit code (9: killed, 2: refused, 0: written)."""
    pid = os.fork()
    if pid == 0:  # pragma: no cover (the child)
        count = [0]

        def dying(real):
            def call(*args, **kwargs):
                count[0] += 1
                if count[0] == k:
                    os._exit(9)
                return real(*args, **kwargs)
            return call
        for name in calls:
            setattr(os, name, dying(getattr(os, name)))
        try:
            writer.write_tree(files, out, keep_other_files=keep, overwrite_edited=overwrite)
            os._exit(0)
        except OutputError:
            os._exit(2)
        except BaseException:
            os._exit(3)
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status)


def _perturb(base, out, old, kind, i, text, user):
    """Apply one kind of outsider change to the folder ``out`` (which holds ``old``); the staged
    output it leaves, if it leaves a complete staging.  The entries it puts at tririse's reserved
    names that are the user's go into ``user`` (paths relative to ``out``)."""
    outside = os.path.join(base, "outside")
    owned = sorted(old)
    pick = owned[i % len(owned)] if owned else None
    if kind in ("edit", "delete", "read_only"):
        _change_owned(out, pick, kind, text)
    elif kind in ("foreign", "banner", "link_in_file", "link_out_file", "link_out_dir", "link_over_owned"):
        _add_foreign(out, outside, pick, kind, i, text)
    elif kind in ("staging_user_file", "staging_link", "lock_user"):
        _occupy_reserved_name(out, outside, kind, i, text, user)
    elif kind in ("tamper_manifest", "truncate_manifest", "wrong_hash"):
        _alter_manifest(out, kind, i)
    elif kind in STALE:
        return _leave_killed_run(out, kind, i)
    return None


def _change_owned(out, pick, kind, text):
    """Edit, delete or make read-only the owned file ``pick``, if it is still a regular file."""
    if pick is None or _regular(out, pick) is None:
        return
    path = os.path.join(out, pick)
    if kind == "edit":
        with open(path, "a") as fh:
            fh.write(text)
    elif kind == "delete":
        os.unlink(path)
    else:
        os.chmod(path, 0o444)


def _add_foreign(out, outside, pick, kind, i, text):
    """Put a user's file (one with a generated banner for "banner") or a symlink (to an owned file, a file or
    a folder outside) at a free name, or replace the folder of the owned file ``pick`` by a symlink outside."""
    name = FOREIGN[i % len(FOREIGN)]
    p = os.path.join(out, name)
    if kind in ("foreign", "banner"):
        if not os.path.lexists(p) and os.path.isdir(os.path.dirname(p)) or _mkdirs(os.path.dirname(p)):
            if not os.path.lexists(p):
                with open(p, "w") as fh:
                    fh.write(BANNER if kind == "banner" else text)
    elif kind == "link_over_owned":
        folder = os.path.join(out, pick.split("/")[0]) if pick and "/" in pick else None
        if folder and os.path.isdir(folder) and not os.path.islink(folder):
            shutil.rmtree(folder)
            os.symlink(outside, folder)
    else:
        target = {"link_in_file": os.path.join(out, pick or "nothing"), "link_out_file": os.path.join(outside, "f.txt"),
                  "link_out_dir": outside}[kind]
        if not os.path.lexists(p) and _mkdirs(os.path.dirname(p)):
            os.symlink(target, p)


def _occupy_reserved_name(out, outside, kind, i, text, user):
    """Put a user's entry at a name tririse reserves: a file inside the staging folder, a symlink as the
    staging folder, a file of the user's as the lock; each goes into ``user``."""
    staging = os.path.join(out, STAGING)
    if kind == "staging_user_file":
        if not os.path.lexists(staging) or os.path.isdir(staging) and not os.path.islink(staging):
            os.makedirs(staging, exist_ok=True)
            rel = os.path.join(STAGING, FOREIGN[i % len(FOREIGN)].replace("/", "_"))
            if not os.path.lexists(os.path.join(out, rel)):
                with open(os.path.join(out, rel), "w") as fh:
                    fh.write(text)
                user.add(rel)
    elif kind == "staging_link" and not os.path.lexists(staging):
        os.symlink(outside, staging)
        user.add(STAGING)
    elif kind == "lock_user" and not os.path.lexists(os.path.join(out, LOCK)):
        with open(os.path.join(out, LOCK), "wb") as fh:
            fh.write(text.encode())
        user.add(LOCK)


def _alter_manifest(out, kind, i):
    """Tamper with the manifest (its generator), cut it in half, or make it name a user's file with a hash
    that is not the file's."""
    mp = os.path.join(out, MANIFEST)
    if not os.path.isfile(mp) or os.path.islink(mp):
        return
    with open(mp, "rb") as fh:
        raw = fh.read()
    if kind == "tamper_manifest":
        raw = raw.replace(b'"tririse"', b'"someone"')
    elif kind == "truncate_manifest":
        raw = raw[:len(raw) // 2]
    elif _manifest(mp):
        body = json.loads(raw)
        body["files"][FOREIGN[i % len(FOREIGN)]] = "0" * 64
        raw = json.dumps(body).encode()
    with open(mp, "wb") as fh:
        fh.write(raw)


def _leave_killed_run(out, kind, i):
    """Leave what a run killed before its commit leaves: an incomplete staging (its plan cut for
    "stale_cut_plan"), a complete one (returned: a recovery commits it), or its lock."""
    if kind == "lock_stale":
        if not os.path.lexists(os.path.join(out, LOCK)):
            with open(os.path.join(out, LOCK), "wb") as fh:
                fh.write(LOCK_MARKER)
        return None
    if os.path.lexists(os.path.join(out, STAGING)):
        return None
    staged = {n: f"staged {n}" for n in NAMES[i % 3:i % 3 + 3]}
    if kind == "stale_complete":
        # killed at its first rename: the staging is complete, the old files no longer generated deleted
        return staged if _killed_write(staged, out, 1, ["replace"], keep=True, overwrite=True) == 9 else None
    # killed at its k-th fsync, before the staged manifest: at the plan's (1), then while staging files
    k = 1 if kind == "stale_cut_plan" else 2 + i
    if _killed_write(staged, out, k, ["fsync"], keep=True, overwrite=True) == 9 and kind == "stale_cut_plan":
        os.truncate(os.path.join(out, STAGING, PLAN), 9 * i)  # as if killed as it wrote it
    return None


def _mkdirs(folder):
    """Make ``folder`` unless something other than a folder is on its way; whether it is a folder now."""
    try:
        os.makedirs(folder, exist_ok=True)
        return not os.path.islink(folder)
    except OSError:
        return False


def _check(base, out, before, old_owned, allowed, new, changeable, user):
    """The invariant after a run (and its recovery).  ``user``: the user's entries at tririse's
    reserved names, which must not change either."""
    after = _snapshot(base)
    final = _manifest(os.path.join(out, MANIFEST))
    rel_out = os.path.relpath(out, base)
    mine = set(changeable) | {MANIFEST, LOCK, STAGING}
    mine |= _ancestors(mine)
    for p in set(before) | set(after):
        inside = os.path.relpath(os.path.join(base, p), out)
        if p == rel_out or not inside.startswith("..") and (
                inside in mine or inside.split("/")[0] == STAGING) \
                and not any(inside == u or inside.startswith(u + "/") for u in user):
            continue
        assert before.get(p) == after.get(p), f"{p} changed: {before.get(p)} -> {after.get(p)}"
    state = _tririses(out, final)
    assert state in allowed, (state, allowed)
    assert not os.path.lexists(os.path.join(out, STAGING)) or state == old_owned


STATS = collections.Counter()


@settings(max_examples=500, deadline=None, derandomize=True, database=None)
@given(old=outputs, new=outputs, perturbations=st.lists(perturbation, max_size=4),
       keep=st.booleans(), overwrite=st.booleans(), kill=st.none() | st.tuples(st.integers(1, 10),
                                                                                 st.sampled_from(KILL_CALLS)),
       then=st.sampled_from(["recover", "run"]))
def _property(old, new, perturbations, keep, overwrite, kill, then):
    base = tempfile.mkdtemp(prefix="tririse-prop-")
    try:
        out, outside = os.path.join(base, "out"), os.path.join(base, "outside")
        os.makedirs(os.path.join(outside, "rise"))
        for name in ("f.txt", "x.c", "rise/metrics.json"):
            with open(os.path.join(outside, name), "w") as fh:
                fh.write(f"outside {name}")
        writer.write_tree(old, out)
        staged, user = None, set()
        for kind, i, text in perturbations:
            staged = _perturb(base, out, old, kind, i, text, user) or staged
            STATS[kind] += 1
            event(kind)
        old_manifest = _manifest(os.path.join(out, MANIFEST))
        old_owned = _tririses(out, old_manifest)
        allowed = [old_owned, {n: c.encode() for n, c in new.items()}]
        # what a run may change: tririse's files, free names, and edits it was told to overwrite
        edited = {n for n in old_manifest if n not in old_owned and _regular(out, n) is not None}
        changeable = set(old_owned) | {n for n in new if _absent(out, n) or overwrite and n in edited}
        if staged is not None:
            allowed.append({n: c.encode() for n, c in staged.items()})
            changeable |= {n for n in staged if _absent(out, n)}
        before = _snapshot(base)
        if kill is None:
            try:
                writer.write_tree(new, out, keep_other_files=keep, overwrite_edited=overwrite)
                outcome = "written"
            except OutputError:
                outcome = "refused"
        else:
            code = _killed_write(new, out, kill[0], [kill[1]], keep, overwrite)
            assert code in (0, 2, 9), code
            outcome = {0: "written", 2: "refused", 9: "killed"}[code]
            if outcome == "killed":
                try:
                    writer.recover(out) if then == "recover" else \
                        writer.write_tree(new, out, keep_other_files=keep, overwrite_edited=overwrite)
                except OutputError:
                    pass
        STATS[outcome] += 1
        event(outcome)
        if outcome == "refused" and staged is None and not any(k in STALE for k, _, _ in perturbations):
            assert _snapshot(base) == before  # a refused run changes nothing at all
        _check(base, out, before, old_owned, allowed, new, changeable, user)
    finally:
        for root, dirs, _ in os.walk(base):
            for d in dirs:
                if not os.path.islink(os.path.join(root, d)):
                    os.chmod(os.path.join(root, d), 0o755)
        shutil.rmtree(base)


def test_no_run_changes_a_file_that_is_not_tririses_and_its_files_are_old_or_new_whole():
    STATS.clear()
    _property()
    # the generator really produced every kind of state and every outcome
    missing = [k for k in [*KINDS, "written", "refused", "killed"] if STATS[k] < 5]
    assert not missing, (missing, STATS)
