"""The one module that writes files: replaces an output folder atomically.

The new tree is written to a sibling temporary folder and swapped in with two renames, so a
failed or interrupted run leaves the previous folder untouched (at worst a stale temporary
sibling ``.<name>.new-*`` remains, which the next run removes).
"""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path


def write_tree(files: dict[str, str | bytes], out_dir: Path) -> None:
    """Make ``out_dir`` hold exactly ``files`` ({relative path: text or bytes}), atomically."""
    out_dir = Path(out_dir).resolve()
    parent = out_dir.parent
    parent.mkdir(parents=True, exist_ok=True)
    for stale in parent.glob(f".{out_dir.name}.new-*"):
        shutil.rmtree(stale, ignore_errors=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.new-", dir=parent))
    try:
        for rel, text in sorted(files.items()):
            path = staging / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            binary = isinstance(text, bytes)
            with (open(path, "wb") if binary else open(path, "w", encoding="utf-8", newline="\n")) as fh:
                fh.write(text)
                fh.flush()
                os.fsync(fh.fileno())
        os.chmod(staging, 0o755)
        if out_dir.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.old-", dir=parent))
            os.rename(out_dir, old / out_dir.name)
            os.rename(staging, out_dir)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(staging, out_dir)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
