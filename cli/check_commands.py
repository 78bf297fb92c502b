"""The commands that check the generated C: ``verify``, ``embedded`` and ``fuzz``."""
from __future__ import annotations

import sys

from tririse.airframes.tricopter.vehicle import load_vehicle
from tririse.core import paths
from tririse.core.inputs import InputError

from .output import generated_c, print_metrics, report, say


def verify(args) -> int:
    from tririse.verify.checks import allocation_check, equivalence, verification

    vehicle = load_vehicle(args.params)
    v = verification.run(generated_c(args.generated), args.params, vehicle, args.n, args.seed, say)
    say(f"\n  {'function':<22}{'samples':>9}{'worst error':>14}{'tolerance':>11}  result")
    for r in v.functions:
        say(f"  {r.function:<22}{r.samples:>9}{r.worst_error:>14.3e}{r.tolerance:>11.0e}  {'ok' if r.ok else 'FAIL'}")
    failed = [r.function for r in v.functions if not r.ok]
    say(f"error: {equivalence.ERROR_METRIC}; "
        + ("all functions agree" if not failed else f"FAILED: {', '.join(failed)}"))
    a = v.allocation
    say(f"  levels outside the oracle's range (roll-pitch, thrust, yaw): {list(a.level_misses)}, worst "
        f"{', '.join(f'{w:.1e}' for w in a.worst)} (tolerance {allocation_check.TOLERANCE['double']:g}); "
        f"flags wrong: {a.flag_misses}; outside a limit: {a.infeasible}; refused: {len(a.refused)}"
        f"  {'ok' if a.ok else 'FAIL'}")
    for w, lo, hi in a.refused[:3]:
        say(f"  refused: w = {list(w)}, servo window [{lo!r}, {hi!r}]")
    close = v.closed_loop_gap <= v.closed_loop_tolerance
    say(f"  max |C - numpy| over states and commands: {v.closed_loop_gap:.3e} "
        f"(tolerance {v.closed_loop_tolerance:g}): " + ("ok" if close else "FAIL"))
    report(args.json, v.summary())
    return 0 if v.ok else 1


def embedded(args) -> int:
    from tririse.sim.scenario import load_scenario
    from tririse.verify.checks import embedded

    say(f"arm-none-eabi-gcc {' '.join(embedded.CROSS_FLAGS)}")
    r = embedded.run(generated_c(args.generated), load_vehicle(args.params), load_scenario(paths.PAPER_SCENARIO),
                     progress=say)
    say(f"  compiled clean; undefined symbols: {', '.join(sorted(r.undefined))}")
    say("  double helpers: " + ("none" if not r.double_helpers else "FOUND " + ", ".join(sorted(r.double_helpers))))
    say(f"  size: .text {r.sizes['text']} B, .data {r.sizes['data']} B, .bss {r.sizes['bss']} B")
    say("  cppcheck (warning, style, performance, portability; double and float): clean")
    say(f"\n  {'function':<22}{'float vs double (M4)':>22}{'(host float)':>14}{'stack static':>14}{'measured':>10}")
    for fn in embedded.measured_functions():
        err = r.target.worst.get(fn)
        say(f"  {fn:<22}{'' if err is None else f'{err:.2e}':>22}"
            f"{'' if err is None else f'{r.host.worst[fn]:.2e}':>14}"
            f"{r.stack[fn]['worst_in_library']:>12} B{r.target.stack[fn]:>8} B")
    say(f"  error |c - ref| / (1 + |ref|) against the double numpy reference, tolerance {embedded.TOLERANCE:g}; "
        "static stack excludes libm, measured includes it")
    say(f"\n  cost on the emulated Cortex-M4F (float, -O2): instructions counted, cycles by the model of "
        f"verify/pil/m4_timing.c\n  (zero wait states, a taken branch {embedded.REFILL_CYCLES} cycles of refill), "
        f"µs at {embedded.CLOCK_MHZ:g} MHz")
    say(f"  {'function':<24}{'inputs':<16}{'calls':>6}{'instr. typical':>15}{'worst':>7}{'cycles typical':>15}"
        f"{'worst':>7}{'µs worst':>9}")
    for row in r.cost:
        say(f"  {row['function']:<24}{row['cases']:<16}{row['calls']:>6}{row['instructions_typical']:>15,}"
            f"{row['instructions_worst']:>7,}{row['cycles_typical']:>15,}{row['cycles_worst']:>7,}"
            f"{row['us_worst_at_168MHz']:>9.1f}" + (f"  ({', '.join(row['statuses'])})" if "statuses" in row else ""))
    say("\nfloat controller, double plant, closed loop of the paper scenario:")
    print_metrics(r.closed_loop)
    report(args.json, {"command": "embedded", **r.summary()})
    say("embedded target: " + ("all checks pass" if r.ok else "FAILED " + "; ".join(r.failures)))
    return 0 if r.ok else 1


def fuzz(args) -> int:
    from tririse.verify.checks import fuzzing

    generated_c(args.generated)
    if (args.merge or args.write_seeds) and paths.REPO is None:
        raise InputError("--merge and --write-seeds add to the committed corpus of a source checkout; "
                         "this tririse is installed from a wheel (fuzzing without them works)")
    if args.write_seeds:
        fuzzing.write_seeds()
        say(f"wrote the hand-made seeds into {fuzzing.HERE / 'corpus'}")
    failed = []
    for target in args.target or fuzzing.TARGETS:
        say(f"fuzzing {target} for {args.seconds:g} s (libFuzzer, ASan + UBSan) ...")
        run = fuzzing.run(target, args.generated, args.seconds, merge=args.merge)
        say(f"  {run.executions:,} executions, corpus {run.corpus_before} -> {run.corpus_after} inputs: "
            f"{'no findings' if run.ok else 'FINDING'}")
        if not run.ok:
            failed.append(target)
            sys.stdout.write(run.log[-4000:])
    if args.merge and not failed:
        say(f"merged the inputs that add coverage into {fuzzing.HERE / 'corpus'}")
    return 1 if failed else 0
