"""The commands that make and compare generated C: ``generate`` and ``check``."""
from __future__ import annotations

import sys
import time

from tririse.airframes.tricopter.vehicle import load_vehicle
from tririse.codegen.writer import preflight
from tririse.core.inputs import InputError

from .output import report, say, warn, write


def generate(args) -> int:
    from tririse.codegen.cache import generation

    vehicle = load_vehicle(args.params)
    # foreign files refused now; an edit is refused by the write, which knows the new text and so shows
    # the first line that differs
    preflight(args.out, args.keep_other_files, overwrite_edited=True)
    t0 = time.perf_counter()
    g = generation(vehicle, use_cache=not args.no_cache, warn=warn, progress=lambda msg: say(f"  {msg} ..."))
    write(g.files, args)
    how = "sources, parameters and versions unchanged: wrote the cached generation" if g.cached else \
        f"derived from {args.params} and wrote"
    say(f"{how} ({len(g.files)} files, input hash {g.input_hash[:12]}) to {args.out} "
        f"in {time.perf_counter() - t0:.2f} s")
    say(f"  {'function':<24}{'instructions':>14}{'operations':>12}")
    for name, n_instructions, n_operations in g.stats:
        say(f"  {name:<24}{n_instructions:>14}{n_operations:>12}")
    return 0


def check(args) -> int:
    from tririse.codegen.drift import check as drift_check

    vehicle = load_vehicle(args.params)
    if not args.generated.is_dir():  # a typo in the folder's name, not an out-of-date folder
        raise InputError(f"--generated {args.generated}: " + ("is not a folder" if args.generated.exists() else
                         "no such folder") + "; name the folder of the generated C, or make it with "
                         f"`tririse generate --out {args.generated}`")
    drift = drift_check(args.generated, vehicle, use_cache=not args.no_cache, warn=warn)
    report(args.json, drift.summary(args.generated, args.params))
    out = sys.stderr if str(args.json) == "-" else sys.stdout  # keep a JSON report on stdout parseable
    if drift.clean:
        print(f"{args.generated} is up to date with the derivation.", file=out)
        return 0
    if drift.diff:
        out.write(drift.diff)
    for label, names in (("stale", drift.stale), ("missing", drift.missing), ("no longer generated", drift.extra)):
        if names:
            print(f"{label}: {', '.join(names)}", file=out)
    print(f"\n{args.generated} is out of date. Update it with:\n  tririse generate --params {args.params} "
          f"--out {args.generated}", file=out)
    return 1
