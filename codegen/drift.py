"""Drift check: compare a generation (the verified cache's, or a fresh one) byte for byte with a
folder tririse wrote.  Files in that folder that tririse did not write are not its business."""
from __future__ import annotations

import difflib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from tririse.airframes.tricopter.vehicle import Vehicle
from tririse.codegen import writer
from tririse.codegen.cache import generation


@dataclass(frozen=True)
class Drift:
    stale: tuple[str, ...]  # files whose committed text differs
    missing: tuple[str, ...]  # files generation makes that the folder lacks
    extra: tuple[str, ...]  # files tririse wrote into the folder that generation no longer makes
    diff: str

    @property
    def clean(self) -> bool:
        return not (self.stale or self.missing or self.extra)

    def summary(self, folder: Path, params: Path) -> dict:
        """The --json report of `tririse check` of ``folder`` against the parameters ``params``."""
        return {"command": "check", "folder": str(folder), "params": str(params), "ok": self.clean,
                "up_to_date": self.clean, "stale": list(self.stale), "missing": list(self.missing),
                "no_longer_generated": list(self.extra)}


def check(committed: Path, vehicle: Vehicle, use_cache: bool = True,
          warn: Callable[[str], None] = lambda msg: None) -> Drift:
    """Compare the generation for ``vehicle`` with the folder ``committed``."""
    committed = Path(committed)
    # codegen.writer writes each text as UTF-8 with "\n" line ends, so these are the bytes it would write.
    fresh = {name: text.encode("utf-8") for name, text in generation(vehicle, use_cache, warn=warn).files.items()}
    if committed.is_dir():
        writer.recover(committed)  # a write interrupted by a kill is finished first
        owned = writer.owned_files(committed)
        have = {n: (committed / n).read_bytes() for n in sorted(owned | set(fresh)) if (committed / n).is_file()}
    else:
        owned, have = set(), {}
    stale = tuple(sorted(n for n in fresh if n in have and have[n] != fresh[n]))
    missing = tuple(sorted(set(fresh) - set(have)))
    extra = tuple(sorted(owned - set(fresh)))
    chunks = []
    for name in stale:
        chunks += difflib.unified_diff(have[name].decode("utf-8", "replace").splitlines(True),
                                       fresh[name].decode().splitlines(True),
                                       f"committed/{name}", f"regenerated/{name}", n=2)
    return Drift(stale, missing, extra, "".join(chunks))
