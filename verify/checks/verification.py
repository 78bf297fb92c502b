"""`tririse verify`: the generated C against the numpy oracle, in one report: every function on random
inputs (equivalence.py), the saturating allocation against the brute-force optimum (allocation_check.py), and
the paper scenario's first seconds with the C and with numpy in the loop (closed_loop_check.py)."""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from tririse.airframes.tricopter.vehicle import Vehicle
from tririse.core import paths
from tririse.toolchain.build import strict_builds
from tririse.toolchain.library import Library

from . import allocation_check, closed_loop_check, equivalence

#: [s] of the paper scenario flown with the C and with numpy in the loop.
CLOSED_LOOP_SECONDS = 2.0


@dataclass(frozen=True)
class Verification:
    """What `tririse verify` found: one equivalence.Result per function, the allocation's Result, and
    the closed loop's largest difference and its tolerance."""

    folder: Path
    params: Path
    n: int
    seed: int
    functions: list
    allocation: allocation_check.Result
    closed_loop_gap: float
    closed_loop_tolerance: float

    @property
    def failed(self) -> list[str]:
        """The names of the checks that failed, functions first."""
        return ([r.function for r in self.functions if not r.ok] + ([] if self.allocation.ok else ["tri_allocate"])
                + (["closed loop"] if self.closed_loop_gap > self.closed_loop_tolerance else []))

    @property
    def ok(self) -> bool:
        return not self.failed

    def summary(self) -> dict:
        """The --json report."""
        alloc = self.allocation
        return {"command": "verify", "folder": str(self.folder), "params": str(self.params), "seed": self.seed,
                "samples_per_function": self.n, "ok": self.ok, "failed": self.failed,
                "error_metric": equivalence.ERROR_METRIC,
                "functions": [{"function": r.function, "samples": r.samples, "worst_error": r.worst_error,
                               "worst_sample": r.worst_index, "tolerance": r.tolerance, "ok": r.ok}
                              for r in self.functions],
                "allocation": {"demands": alloc.demands, "level_misses": list(alloc.level_misses),
                               "worst": list(alloc.worst), "flag_misses": alloc.flag_misses,
                               "outside_limits": alloc.infeasible,
                               "refused": [{"w": list(w), "lo": lo, "hi": hi} for w, lo, hi in alloc.refused],
                               "tolerance": allocation_check.TOLERANCE["double"], "ok": alloc.ok},
                "closed_loop": {"seconds": CLOSED_LOOP_SECONDS, "largest_difference": self.closed_loop_gap,
                                "tolerance": self.closed_loop_tolerance,
                                "ok": self.closed_loop_gap <= self.closed_loop_tolerance}}


def run(generated: Path, params: Path, vehicle: Vehicle, n: int, seed: int,
        progress: Callable[[str], None]) -> Verification:
    """Build the C in ``generated`` strictly (every warning an error, double and float), then run the three
    checks with ``n`` samples each from ``seed``; ``progress`` hears what is being done."""
    from tririse.sim.scenario import load_scenario

    strict_builds(generated, progress=progress)
    lib = Library(generated)
    progress(f"comparing generated C with the numpy reference, {n} random inputs per function ...")
    functions = equivalence.run(lib, vehicle, n=n, seed=seed,
                                progress=lambda name, i, k: progress(f"  [{i}/{k}] {name}"))
    progress(f"the saturating allocation (tri_allocate) against the brute-force optimum, {n} infeasible demands ...")
    alloc = allocation_check.run(allocation_check.double_allocate(lib), vehicle, n=n, seed=seed,
                           progress=lambda done, k: (done % 2500 == 0 or done == k) and progress(f"  {done}/{k}"))
    s = load_scenario(paths.PAPER_SCENARIO)
    progress(f"closed loop, C against numpy: {s.name} scenario, first {CLOSED_LOOP_SECONDS:g} s ...")
    gap = closed_loop_check.agreement(generated, s, CLOSED_LOOP_SECONDS)
    return Verification(Path(generated), Path(params), n, seed, functions, alloc, gap, closed_loop_check.AGREEMENT)
