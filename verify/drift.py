"""Drift check: regenerate into a temporary folder and compare byte for byte with generated/."""
from __future__ import annotations

import difflib
from dataclasses import dataclass
from pathlib import Path

from tririse.codegen.generate import generate
from tririse.config import Vehicle


@dataclass(frozen=True)
class Drift:
    stale: tuple[str, ...]  # files whose committed text differs
    missing: tuple[str, ...]  # files generation makes that generated/ lacks
    extra: tuple[str, ...]  # files in generated/ that generation does not make
    diff: str

    @property
    def clean(self) -> bool:
        return not (self.stale or self.missing or self.extra)


def check(committed: Path, vehicle: Vehicle) -> Drift:
    """Compare a fresh generation for ``vehicle`` with the folder ``committed``."""
    committed = Path(committed)
    # codegen.writer writes each text as UTF-8 with "\n" line ends, so these are the bytes it would write.
    fresh = {name: text.encode("utf-8") for name, text in generate(vehicle).files.items()}
    have = ({p.relative_to(committed).as_posix(): p.read_bytes() for p in committed.rglob("*") if p.is_file()}
            if committed.is_dir() else {})
    stale = tuple(sorted(n for n in fresh if n in have and have[n] != fresh[n]))
    missing = tuple(sorted(set(fresh) - set(have)))
    extra = tuple(sorted(set(have) - set(fresh)))
    chunks = []
    for name in stale:
        chunks += difflib.unified_diff(have[name].decode("utf-8", "replace").splitlines(True),
                                       fresh[name].decode().splitlines(True),
                                       f"committed/{name}", f"regenerated/{name}", n=2)
    return Drift(stale, missing, extra, "".join(chunks))
