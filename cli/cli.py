"""The ``tririse`` command: generate, check, verify, and ``all`` (the main job)."""
from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

from tririse import paths
from tririse.config import ConfigError, load_vehicle


def _say(msg: str) -> None:
    print(msg, flush=True)


def _generate(args) -> int:
    from tririse.codegen.generate import generate
    from tririse.codegen.writer import write_tree

    vehicle = load_vehicle(args.params)
    _say(f"deriving and generating from {args.params} ...")
    t0 = time.perf_counter()
    out = generate(vehicle, progress=lambda msg: _say(f"  {msg} ..."))
    write_tree(out.files, args.out)
    elapsed = time.perf_counter() - t0
    _say(f"wrote {len(out.files)} files to {args.out} in {elapsed:.1f} s (input hash {out.input_hash[:12]})")
    _say(f"  {'function':<22}{'instructions':>14}{'operations':>12}")
    for s in out.stats:
        _say(f"  {s.name:<22}{s.n_instructions:>14}{s.n_operations:>12}")
    return 0


def _check(args) -> int:
    from tririse.verify.drift import check

    drift = check(args.generated, load_vehicle(args.params))
    if drift.clean:
        _say(f"{args.generated} is up to date with the derivation.")
        return 0
    if drift.diff:
        sys.stdout.write(drift.diff)
    for label, names in (("stale", drift.stale), ("missing", drift.missing), ("not generated", drift.extra)):
        if names:
            _say(f"{label}: {', '.join(names)}")
    _say(f"\n{args.generated} is out of date. Update it with:\n  tririse generate --params {args.params} --out {args.generated}")
    return 1


def _verify(args) -> int:
    from tririse.verify import equivalence
    from tririse.verify.clib import Library, compile_object

    vehicle = load_vehicle(args.params)
    with tempfile.TemporaryDirectory() as tmp:
        for cc in ("gcc", "clang"):
            if cc == "clang" and shutil.which(cc) is None:
                _say("clang is not installed: not compiled with clang here (the tests require it)")
                continue
            for label, extra in (("double", ()), ("float", ("-DTRI_SINGLE_PRECISION",))):
                compile_object(args.generated, Path(tmp) / f"{cc}-{label}.o", cc, extra)
                _say(f"compiled with {cc} -std=c99 -Wall -Wextra -Werror -pedantic ({label}): ok")
    lib = Library(args.generated)
    _say(f"comparing generated C with the numpy reference, {args.n} random inputs per function ...")
    results = equivalence.run(lib, vehicle, n=args.n, seed=args.seed,
                              progress=lambda name, i, n: _say(f"  [{i}/{n}] {name}"))
    _say(f"\n  {'function':<22}{'samples':>9}{'worst |c-ref|/(1+|ref|)':>26}  result")
    for r in results:
        _say(f"  {r.function:<22}{r.samples:>9}{r.worst_error:>26.3e}  {'ok' if r.ok else 'FAIL'}")
    failed = [r.function for r in results if not r.ok]
    _say(f"tolerance {equivalence.TOLERANCE:g}: " + ("all functions agree" if not failed else f"FAILED: {', '.join(failed)}"))
    return 1 if failed else 0


def _all(args) -> int:
    args.out = args.generated  # generate into the folder that check and verify read
    t0 = time.perf_counter()
    for step, fn in (("generate", _generate), ("check", _check), ("verify", _verify)):
        _say(f"\n== {step} ==")
        if fn(args):
            _say(f"\nstopped: '{step}' failed")
            return 1
    _say(f"\nsummary: derive -> generate -> verify passed in {time.perf_counter() - t0:.1f} s")
    return 0


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="tririse", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)

    def add(name, fn, help_):
        p = sub.add_parser(name, help=help_)
        p.add_argument("--params", type=Path, default=paths.DEFAULT_PARAMS, help="vehicle parameter file (TOML)")
        p.set_defaults(func=fn)
        return p

    add("generate", _generate, "derive the model and write generated/ atomically").add_argument(
        "--out", type=Path, default=paths.GENERATED, help="output folder (default: generated/)")
    add("check", _check, "fail if generated/ differs from a fresh generation").add_argument(
        "--generated", type=Path, default=paths.GENERATED)
    for name, fn, help_ in (("verify", _verify, "compile generated/ and compare it with the numpy reference"),
                            ("all", _all, "the main job: generate, check, verify, with a summary")):
        p = add(name, fn, help_)
        p.add_argument("--generated", type=Path, default=paths.GENERATED)
        p.add_argument("-n", type=int, default=10_000, help="random samples per function (default 10000)")
        p.add_argument("--seed", type=int, default=0)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    if getattr(args, "n", 1) < 1:
        print("tririse: -n must be at least 1", file=sys.stderr)
        return 2
    try:
        return args.func(args)
    except ConfigError as exc:
        print(f"tririse: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
