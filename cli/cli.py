"""The ``tririse`` command: generate, check, verify, simulate, compare, and ``all`` (the main job)."""
from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import sys
import threading
import time
from pathlib import Path

import tririse
from tririse.core import paths
from tririse.core.layout import LAW_NAMES
from tririse.codegen.writer import OutputError, preflight, report_text, write_report, write_tree
from tririse.core.params import InputError, load_vehicle


def _say(msg: str) -> None:
    print(msg, flush=True)


def _warn(msg: str) -> None:
    print(f"tririse: warning: {msg}", file=sys.stderr, flush=True)


def _report(path: Path | None, report: dict) -> None:
    """The machine-readable result of a command: into the file ``path`` ('-': standard output)."""
    if path is None:
        return
    if str(path) == "-":
        sys.stdout.write(report_text(report))
    else:  # replaces only an earlier report, never a file of the user's or of an output folder
        write_report(path, report)


def _preflight(args) -> None:
    """Refuse --out before the work starts, as writing into it after the work would be refused."""
    preflight(args.out, args.keep_other_files, args.overwrite_edited)


def _write(files: dict[str, str | bytes], args) -> None:
    write_tree(files, args.out, keep_other_files=args.keep_other_files, overwrite_edited=args.overwrite_edited)


def _generate(args) -> int:
    from tririse.codegen.cache import generation

    vehicle = load_vehicle(args.params)
    # foreign files refused now; an edit is refused by the write, which knows the new text and so shows
    # the first line that differs
    preflight(args.out, args.keep_other_files, overwrite_edited=True)
    t0 = time.perf_counter()
    g = generation(vehicle, use_cache=not args.no_cache, warn=_warn,
                   progress=lambda msg: _say(f"  {msg} ..."))
    _write(g.files, args)
    how = "sources, parameters and versions unchanged: wrote the cached generation" if g.cached else \
        f"derived from {args.params} and wrote"
    _say(f"{how} ({len(g.files)} files, input hash {g.input_hash[:12]}) to {args.out} "
         f"in {time.perf_counter() - t0:.2f} s")
    _say(f"  {'function':<24}{'instructions':>14}{'operations':>12}")
    for name, n_instructions, n_operations in g.stats:
        _say(f"  {name:<24}{n_instructions:>14}{n_operations:>12}")
    return 0


def _check(args) -> int:
    from tririse.codegen.drift import check

    vehicle = load_vehicle(args.params)
    if not args.generated.is_dir():  # a typo in the folder's name, not an out-of-date folder
        raise InputError(f"--generated {args.generated}: " + ("is not a folder" if args.generated.exists() else
                         "no such folder") + "; name the folder of the generated C, or make it with "
                         f"`tririse generate --out {args.generated}`")
    drift = check(args.generated, vehicle, use_cache=not args.no_cache, warn=_warn)
    _report(args.json, {"command": "check", "folder": str(args.generated), "params": str(args.params),
                        "ok": drift.clean, "up_to_date": drift.clean, "stale": list(drift.stale), "missing": list(drift.missing),
                        "no_longer_generated": list(drift.extra)})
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


def _generated_c(folder: Path) -> Path:
    """``folder`` if it holds generated C; otherwise an InputError that says how to make it."""
    missing = [n for n in ("tricopter.h", "tricopter.c") if not (Path(folder) / n).is_file()]
    if missing:
        raise InputError(f"{folder}: no generated C ({', '.join(missing)} missing); make it with "
                         f"`tririse generate --out {folder}`, or name the folder with --generated")
    return Path(folder)


def _verify(args) -> int:
    from tririse.toolchain.library import Library
    from tririse.toolchain.build import strict_builds
    from tririse.verify.checks import allocation, equivalence

    vehicle = load_vehicle(args.params)
    strict_builds(_generated_c(args.generated), progress=_say)
    lib = Library(args.generated)
    _say(f"comparing generated C with the numpy reference, {args.n} random inputs per function ...")
    results = equivalence.run(lib, vehicle, n=args.n, seed=args.seed,
                              progress=lambda name, i, n: _say(f"  [{i}/{n}] {name}"))
    _say(f"\n  {'function':<22}{'samples':>9}{'worst error':>14}{'tolerance':>11}  result")
    for r in results:
        _say(f"  {r.function:<22}{r.samples:>9}{r.worst_error:>14.3e}{r.tolerance:>11.0e}  {'ok' if r.ok else 'FAIL'}")
    failed = [r.function for r in results if not r.ok]
    _say(f"error: {equivalence.ERROR_METRIC}; " + ("all functions agree" if not failed else f"FAILED: {', '.join(failed)}"))
    _say(f"\nthe saturating allocation (tri_allocate) against the brute-force optimum, {args.n} infeasible demands ...")
    alloc = allocation.run(allocation.double_allocate(lib), vehicle, n=args.n, seed=args.seed,
                           progress=lambda done, n: (done % 2500 == 0 or done == n) and _say(f"  {done}/{n}"))
    _say(f"  levels outside the oracle's range (roll-pitch, thrust, yaw): {list(alloc.level_misses)}, worst "
         f"{', '.join(f'{w:.1e}' for w in alloc.worst)} (tolerance {allocation.TOLERANCE['double']:g}); "
         f"flags wrong: {alloc.flag_misses}; outside a limit: {alloc.infeasible}; refused: {len(alloc.refused)}"
         f"  {'ok' if alloc.ok else 'FAIL'}")
    for w, lo, hi in alloc.refused[:3]:
        _say(f"  refused: w = {list(w)}, servo window [{lo!r}, {hi!r}]")
    if not alloc.ok:
        failed.append("tri_allocate")
    gap, agreement = _closed_loop_gap(args.generated)
    if gap > agreement:
        failed.append("closed loop")
    _report(args.json, {"command": "verify", "folder": str(args.generated), "params": str(args.params),
                        "seed": args.seed, "samples_per_function": args.n, "ok": not failed, "failed": failed,
                        "error_metric": equivalence.ERROR_METRIC,
                        "functions": [{"function": r.function, "samples": r.samples, "worst_error": r.worst_error,
                                       "worst_sample": r.worst_index, "tolerance": r.tolerance, "ok": r.ok}
                                      for r in results],
                        "allocation": {"demands": alloc.demands, "level_misses": list(alloc.level_misses),
                                       "worst": list(alloc.worst), "flag_misses": alloc.flag_misses,
                                       "outside_limits": alloc.infeasible,
                                       "refused": [{"w": list(w), "lo": lo, "hi": hi} for w, lo, hi in alloc.refused],
                                       "tolerance": allocation.TOLERANCE["double"],
                                       "ok": alloc.ok},
                        "closed_loop": {"seconds": CLOSED_LOOP_SECONDS, "largest_difference": gap,
                                        "tolerance": agreement, "ok": gap <= agreement}})
    return 1 if failed else 0


CLOSED_LOOP_SECONDS = 2.0


def _closed_loop_gap(generated: Path) -> tuple[float, float]:
    """The paper scenario's first seconds with the C in the loop and with the numpy loop: the
    largest difference and its tolerance."""
    from tririse.sim.scenario import load_scenario
    from tririse.verify.checks.closed_loop import AGREEMENT, agreement

    s = load_scenario(paths.PAPER_SCENARIO)
    _say(f"\nclosed loop, C against numpy: {s.name} scenario, first {CLOSED_LOOP_SECONDS:g} s ...")
    gap = agreement(generated, s, CLOSED_LOOP_SECONDS)
    _say(f"  max |C - numpy| over states and commands: {gap:.3e} (tolerance {AGREEMENT:g}): "
         + ("ok" if gap <= AGREEMENT else "FAIL"))
    return gap, AGREEMENT


def _num(x, spec: str = ".4f") -> str:
    return "n/a" if x is None else format(x, spec)


def _print_metrics(m: dict) -> None:
    settle = m["attitude_settle_time_s"]
    failed = ", ".join(f"{n} x {code}" for code, n in m["failed_steps"].items()) or "none"
    _say(f"  flown: {m['steps_flown']} of {m['steps_planned']} steps"
         + ("" if m["completed"] else f", STOPPED at t = {m['stopped_at_s']:g} s (init: {m['init_status']})")
         + f"; failed steps: {failed}; every figure below is over the steps flown")
    _say(f"  attitude error after 5 s: true max {_num(m['true_attitude_error_max_deg_after_5s'])} deg, RMS "
         f"{_num(m['true_attitude_error_rms_deg_after_5s'])} deg; as the controller sees it max "
         f"{_num(m['attitude_error_max_deg_after_5s'])} deg; inside +-1 deg from "
         + (f"{settle:.2f} s" if settle is not None else "never"))
    _say(f"  position error: RMS {_num(m['position_error_rms_m'])} m, max after 10 s "
         f"{_num(m['position_error_max_after_10s_m'])} m; tilt max {_num(m['tilt_max_deg'], '.2f')} deg")
    _say(f"  servo |delta| max {_num(m['servo_delta_max_deg'], '.2f')} deg; rotor thrusts "
         f"{_num(m['motor_thrust_min_N'], '.3f')} .. {_num(m['motor_thrust_max_N'], '.3f')} N; "
         f"all finite: {m['all_finite']}")
    _say(f"  command rates RMS: motors {_num(m['motor_command_rate_rms_N_s'], '.3g')} N/s, servo "
         f"{_num(m['servo_command_rate_rms_deg_s'], '.3g')} deg/s; saturated on "
         f"{_num(m['saturated_fraction'] and 100 * m['saturated_fraction'], '.3g')} % of steps")


def _warn_gains(s) -> None:
    from tririse.sim.scenario import gain_warnings

    for line in gain_warnings(s):
        print(f"tririse: warning: {s.name}: {line}", file=sys.stderr)


def _harness(args):
    from tririse.sim.closed_loop import Harness

    _say(f"compiling {args.generated} with the closed-loop harness ...")
    return Harness(_generated_c(args.generated))


def _simulate(args) -> int:
    from tririse.sim import metrics
    from tririse.sim import simulate
    from tririse.sim.scenario import LAWS, load_scenario

    s = load_scenario(args.scenario)
    if args.law:
        s = s.with_law(LAWS[args.law])
    _preflight(args)
    _warn_gains(s)
    m, files = simulate.simulate(s, _harness(args), _say)
    _write(files, args)
    _say(f"wrote {', '.join(sorted(files))} to {args.out}")
    _print_metrics(m)
    limits = metrics.flight_limits(m)
    _say("flight limits (every step flown, none refused, finite, tilt <= tilt_max, |delta| <= delta_max, "
         "thrusts within [f_min, f_max]): " + ("hold" if not limits else "FAIL: " + "; ".join(limits)))
    failures = metrics.passes_paper_claims(m)
    _say("paper's claims (the limits, true attitude within +-1 deg from 5 s, |delta| <= 20 deg, thrusts > 0): "
         + ("hold" if not failures else "FAIL: " + "; ".join(failures)))
    return 1 if failures and args.strict else 0


def _montecarlo(args) -> int:
    from tririse.sim import metrics
    from tririse.sim import montecarlo
    from tririse.sim import plots
    from tririse.sim import simulate
    from tririse.sim.scenario import load_scenario

    s = load_scenario(args.scenario)
    how = montecarlo.Perturbation(spread=args.spread)
    _preflight(args)
    if args.run is not None:  # replay one run of a campaign, with the figures of `simulate`
        one = montecarlo.perturbed(s, args.seed, args.run, how)
        _say(f"run {args.run} of campaign seed {args.seed}: plant m = {one.plant.m:.4g} kg, J = "
             f"{', '.join(f'{j:.4g}' for j in one.plant.J)} kg m^2, l = {one.plant.l:.4g} m, l3 = {one.plant.l3:.4g} m, "
             f"k = {one.plant.k:.4g} m")
        m, files = simulate.simulate(one, _harness(args), _say)
        _write(files, args)
        _print_metrics(m)
        return 0
    _generated_c(args.generated)
    try:
        from tqdm import tqdm
    except ImportError:
        raise InputError("tririse montecarlo needs its extra: pip install 'tririse[montecarlo]'") from None

    where = f"the Dask scheduler at {args.scheduler}" if args.scheduler else \
        f"a local Dask cluster of {args.workers or os.cpu_count()} worker processes"
    _say(f"{args.n} closed-loop runs of {s.name} ({s.duration:g} s each) on {where}, seed {args.seed} ...")
    t0 = time.perf_counter()
    bars = []  # the bar starts once the cluster answers, so that a connection error stands alone

    def progress(done: int, n: int) -> None:
        if not bars:
            bars.append(tqdm(total=n, unit="run", file=sys.stderr, mininterval=1.0, dynamic_ncols=True))
        bars[0].update(done - bars[0].n)

    try:
        results = montecarlo.campaign(args.generated, s, args.n, args.seed, how, args.scheduler, args.workers,
                                      progress=progress)
    finally:
        for bar in bars:
            bar.close()
    wall = time.perf_counter() - t0
    out = montecarlo.summary(results, s.name, how)
    out["wall_s"] = wall
    head = {k: v for k, v in out.items() if k != "results"}
    _write({"montecarlo.json": json.dumps(out) + "\n", "summary.json": json.dumps(head, indent=1) + "\n",
            "histogram.png": plots.montecarlo_histogram(out)}, args)
    a = out["attitude_error_max_deg_after_5s"]
    _say(f"{out['fraction_meeting_bound']:.1%} of {args.n} runs keep the attitude within "
         f"+-{metrics.ATTITUDE_BAND_DEG:g} deg after {metrics.ATTITUDE_FROM_S:g} s "
         f"(max error: median {a['median']:.3g} deg, 95th percentile {a['p95']:.3g}, worst {a['max']:.3g}); "
         f"{wall:.1f} s wall")
    if out["failed_statuses"]:
        _say(f"runs stopped by a controller status: {out['failed_statuses']}")
    _say("worst runs (replay one with --seed S --run I --out DIR):")
    for w in out["worst"]:
        _say(f"  run {w['index']:>5}  seed {w['seed']}  status {w['status']}  "
             f"max error {w['attitude_error_max_deg_after_5s']:.4g} deg")
    _say(f"wrote montecarlo.json (every run), summary.json and histogram.png to {args.out}")
    return 0


def _compare(args) -> int:
    from tririse.sim import simulate
    from tririse.sim.scenario import load_scenario

    s = load_scenario(args.scenario)
    _preflight(args)
    _warn_gains(s)
    by_law, files = simulate.compare(s, _harness(args), _say)
    _write(files, args)
    _say(f"wrote {len(files)} files to {args.out}\n")
    sys.stdout.write(simulate.comparison_table(by_law))
    return 0


def _embedded(args) -> int:
    from tririse.sim.scenario import load_scenario
    from tririse.verify.checks import embedded

    _say(f"arm-none-eabi-gcc {' '.join(embedded.CROSS_FLAGS)}")
    r = embedded.run(_generated_c(args.generated), load_vehicle(args.params), load_scenario(paths.PAPER_SCENARIO),
                     progress=_say)
    _say(f"  compiled clean; undefined symbols: {', '.join(sorted(r.undefined))}")
    _say("  double helpers: " + ("none" if not r.double_helpers else "FOUND " + ", ".join(sorted(r.double_helpers))))
    _say(f"  size: .text {r.sizes['text']} B, .data {r.sizes['data']} B, .bss {r.sizes['bss']} B")
    _say("  cppcheck (warning, style, performance, portability; double and float): clean")
    _say(f"\n  {'function':<22}{'float vs double (M4)':>22}{'(host float)':>14}{'stack static':>14}{'measured':>10}")
    for fn in embedded.measured_functions():
        err = r.target.worst.get(fn)
        _say(f"  {fn:<22}{'' if err is None else f'{err:.2e}':>22}"
             f"{'' if err is None else f'{r.host.worst[fn]:.2e}':>14}"
             f"{r.stack[fn]['worst_in_library']:>12} B{r.target.stack[fn]:>8} B")
    _say(f"  error |c - ref| / (1 + |ref|) against the double numpy reference, tolerance {embedded.TOLERANCE:g}; "
         "static stack excludes libm, measured includes it")
    _say(f"\n  cost on the emulated Cortex-M4F (float, -O2): instructions counted, cycles by the model of "
         f"verify/pil/m4_timing.c\n  (zero wait states, a taken branch {embedded.REFILL_CYCLES} cycles of refill), "
         f"µs at {embedded.CLOCK_MHZ:g} MHz")
    _say(f"  {'function':<24}{'inputs':<16}{'calls':>6}{'instr. typical':>15}{'worst':>7}{'cycles typical':>15}"
         f"{'worst':>7}{'µs worst':>9}")
    for row in r.cost:
        _say(f"  {row['function']:<24}{row['cases']:<16}{row['calls']:>6}{row['instructions_typical']:>15,}"
             f"{row['instructions_worst']:>7,}{row['cycles_typical']:>15,}{row['cycles_worst']:>7,}"
             f"{row['us_worst_at_168MHz']:>9.1f}" + (f"  ({', '.join(row['statuses'])})" if "statuses" in row else ""))
    _say("\nfloat controller, double plant, closed loop of the paper scenario:")
    _print_metrics(r.closed_loop)
    _report(args.json, {"command": "embedded", **r.summary()})
    _say("embedded target: " + ("all checks pass" if r.ok else "FAILED " + "; ".join(r.failures)))
    return 0 if r.ok else 1


def _bench(args) -> int:
    from tririse.bench import bench

    import importlib.util

    missing = [m for m in ("symforce", "dask") if importlib.util.find_spec(m) is None]
    if missing:
        print(f"tririse bench: {' and '.join(missing)} not installed; install the bench extra:  pip install "
              "'tririse[bench]'  (in a checkout:  .venv/bin/pip install -e '.[bench]', or  make bench)", file=sys.stderr)
        return 2
    _preflight(args)
    _say("benchmark (medians; ratios measured side by side in this run) ...")
    result = bench.run(_generated_c(args.generated), load_vehicle(args.params), _say)
    _say("  regeneration, cold and unchanged (new processes) ...")
    result["regeneration"] = bench.regeneration_seconds(args.params)
    _say("  closed-loop simulation speed ...")
    result["simulation"] = bench.simulation_speed(args.generated, paths.PAPER_SCENARIO)
    _say("  Monte Carlo: 1000 runs serially, then on a local cluster of 2 processes ...")
    result["montecarlo"] = bench.montecarlo_scaling(args.generated, paths.PAPER_SCENARIO)
    _write({"bench.json": json.dumps(result, indent=2) + "\n"}, args)
    _say(f"\n  {'function':<24}{'C ns':>8}{'sympy-C':>9}{'SymForce':>9}{'numpy':>10}{'x numpy':>9}"
         f"{'Ir C':>7}{'Ir sympy':>9}{'Ir SymF':>8}{'ops C':>7}{'ops SymF':>9}")
    for r in result["functions"]:
        _say(f"  {r.get('case', r['function']):<24}{r['generated_ns']:>8.1f}{_num(r['sympy_c_ns'], '.1f'):>9}"
             f"{_num(r['symforce_ns'], '.1f'):>9}{_num(r['numpy_ns'], '.0f'):>10}{_num(r['speedup_vs_numpy'], '.0f'):>9}"
             f"{_num(r['generated_instructions_per_call'], '.0f'):>7}"
             f"{_num(r['sympy_c_instructions_per_call'], '.0f'):>9}{_num(r['symforce_instructions_per_call'], '.0f'):>8}"
             f"{_num(r['casadi_operations'], 'd'):>7}{_num(r['symforce_total_ops'], 'd'):>9}")
    _say("  ns: median per call at -O2 (ratios from this one run); Ir: instructions per call under callgrind, libm "
         "included; ops: CasADi operations after CSE, SymForce's 'Total ops'")
    steps = [r for r in result["functions"] if r["function"] == "tri_controller_step" and r["saturation"]]
    if all(r["over_unsaturated"] is not None for r in steps):
        _say("  saturated steps over the unsaturated one, in instructions: "
             + ", ".join(f"{r['case'].removeprefix('controller_step_')} {r['over_unsaturated']:.3f}x" for r in steps))
    allocations = [r for r in result["functions"] if r["function"] == "tri_allocate" and r["saturation"]]
    if all(r["over_line_instructions"] is not None for r in allocations):
        _say("  tri_allocate's paths against the line's (the yaw step's), in instructions: "
             + ", ".join(f"{r['case'].removeprefix('allocate_')} {r['over_line_instructions']:+.0f}" for r in allocations))
    g, sim = result["regeneration"], result["simulation"]
    _say(f"  regeneration: cold {g['regenerate_cold_s']:.2f} s, new vehicle {g['regenerate_new_vehicle_s']:.2f} s, "
         f"unchanged {g['regenerate_unchanged_s']:.2f} s")
    _say(f"  simulation of {sim['scenario']}: {sim['simulated_s']:g} s in {sim['wall_s']:.3f} s wall = "
         f"{sim['real_time_factor']:.0f}x real time")
    mc = result["montecarlo"]
    _say(f"  Monte Carlo of {mc['scenario']}, {mc['runs']} runs: serial {mc['serial_s']:.1f} s, {mc['workers']} workers "
         f"{mc['cluster_s']:.1f} s ({mc['speedup']:.2f}x); a run costs {mc['per_run_over_c_loop']:.2f}x its C closed loop")
    _say(f"wrote {args.out / 'bench.json'}")
    return 0


def _suite(args) -> int:
    from tririse.bench import suite

    _preflight(args)
    harness = _harness(args)
    _say(f"the scenario suite: {len(suite.SUITE)} cases, each with {', '.join(l.upper() for l in suite.SUITE_LAWS)} ...")
    result = suite.run(harness, _say)
    files = suite.outputs(result)
    _write(files, args)
    missed = [row["case"] for row in result["cases"] if row["misses"]]
    _say(f"the default controller meets its bounds in {len(result['cases']) - len(missed)} of {len(result['cases'])} "
         "cases" + (f"; misses: {', '.join(missed)}" if missed else ""))
    _say(f"wrote {', '.join(sorted(files))} to {args.out}")
    return 0


def _servo(args) -> int:
    from tririse.bench import servo

    _preflight(args)
    harness = _harness(args)
    _say(f"the servo-aware allocation: {servo.CASE}, {len(servo.RUNS)} runs of a lagging servo and the "
         "controller's model of it ...")
    result, traces = servo.run(harness, _say)
    files = servo.outputs(result, traces)
    _write(files, args)
    _say(f"wrote {', '.join(sorted(files))} to {args.out}")
    return 0


def _fuzz(args) -> int:
    from tririse.verify.checks import fuzzing

    _generated_c(args.generated)
    if (args.merge or args.write_seeds) and paths.REPO is None:
        raise InputError("--merge and --write-seeds add to the committed corpus of a source checkout; "
                         "this tririse is installed from a wheel (fuzzing without them works)")
    if args.write_seeds:
        fuzzing.write_seeds()
        _say(f"wrote the hand-made seeds into {fuzzing.HERE / 'corpus'}")
    failed = []
    for target in args.target or fuzzing.TARGETS:
        _say(f"fuzzing {target} for {args.seconds:g} s (libFuzzer, ASan + UBSan) ...")
        run = fuzzing.run(target, args.generated, args.seconds, merge=args.merge)
        _say(f"  {run.executions:,} executions, corpus {run.corpus_before} -> {run.corpus_after} inputs: "
             f"{'no findings' if run.ok else 'FINDING'}")
        if not run.ok:
            failed.append(target)
            sys.stdout.write(run.log[-4000:])
    if args.merge and not failed:
        _say(f"merged the inputs that add coverage into {fuzzing.HERE / 'corpus'}")
    return 1 if failed else 0


def _all(args) -> int:
    """generate, check, verify, simulate (and embedded): each step is its own command line, parsed as
    the user would type it."""
    t0 = time.perf_counter()
    common = ["--params", str(args.params)]
    folder = ["--generated", str(args.generated)]
    steps = [("generate", ["generate", *common, "--out", str(args.generated)]),
             ("check", ["check", *common, *folder]),
             ("verify", ["verify", *common, *folder, "-n", str(args.n), "--seed", str(args.seed)]),
             ("simulate the paper's experiment", ["simulate", str(paths.PAPER_SCENARIO), "--out", str(args.results),
                                                  "--strict", *folder])]
    missing = [t for t in ("arm-none-eabi-gcc", "qemu-system-arm", "cppcheck") if shutil.which(t) is None]
    if missing:
        _say(f"note: the embedded checks need {', '.join(missing)}, which are not installed; "
             "`make test` installs them (Debian, as root). They are left out of this run.")
    else:
        steps.append(("embedded target (Cortex-M4F)", ["embedded", *common, *folder]))
    for step, argv in steps:
        _say(f"\n== {step} ==")
        step_args = parser().parse_args(argv)
        if step_args.func(step_args):
            _say(f"\nstopped: '{step}' failed")
            return 1
    _say(f"\nsummary: {' -> '.join(['derive', *(name.split()[0] for name, _ in steps)])} passed in "
         f"{time.perf_counter() - t0:.1f} s; figures and metrics in {args.results}")
    return 0


def _count(minimum: int, maximum: int | None = None, why: str = ""):
    """argparse type: a whole number >= ``minimum`` (and <= ``maximum``, for ``why``)."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text[:40]!r} is not a whole number") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{value} is below {minimum}")
        if maximum is not None and value > maximum:
            raise argparse.ArgumentTypeError(f"{value:.3g} is above {maximum:,}, {why}" if value > 10**15 else
                                             f"{value:,} is above {maximum:,}, {why}")
        return value
    return parse


#: verify -n: the allocation check holds every one of its demands (about 0.5 KB each) and the
#: equivalence check an error per sample, so that the bound keeps verify within about 0.5 GB.
VERIFY_MAX_N = 1_000_000
#: montecarlo -n: a campaign keeps every run's record (about 1.5 KB, with its line of montecarlo.json).
MONTECARLO_MAX_N = 100_000


def _path(text: str) -> Path:
    """argparse type: a path, not empty (Path("") would silently be the current folder)."""
    if not text:
        raise argparse.ArgumentTypeError("an empty path; name a file or folder ('.' for the current folder)")
    return Path(text)


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not 0 < value < 1e6:
        raise argparse.ArgumentTypeError(f"{text} is not a positive number of seconds below 1e6")
    return value


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="tririse", description=__doc__)
    ap.add_argument("--version", action="version", version=f"tririse {tririse.__version__}")
    sub = ap.add_subparsers(dest="command", required=True)

    def add(name, fn, help_, params=True, generated=True, out=None):
        p = sub.add_parser(name, help=help_)
        if params:  # a scenario names its own parameter files
            p.add_argument("--params", type=_path, default=paths.DEFAULT_PARAMS,
                           help="vehicle parameter file (TOML; default: the paper's vehicle)")
        if generated:
            p.add_argument("--generated", type=_path, default=paths.GENERATED,
                           help="folder of the generated C (default: ./generated)")
        if out is not None:
            p.add_argument("--out", type=_path, required=out is True, default=None if out is True else out,
                           help="output folder; tririse replaces only the files it wrote there"
                           + ("" if out is True else f" (default: ./{out})"))
            p.add_argument("--keep-other-files", action="store_true",
                           help="write beside files in --out that tririse did not write (never over them)")
            p.add_argument("--overwrite-edited", action="store_true",
                           help="replace generated files in --out that were edited since tririse wrote them")
        p.set_defaults(func=fn)
        return p

    p = add("generate", _generate, "derive the model and write the generated C", generated=False,
            out=paths.GENERATED)
    p.add_argument("--no-cache", action="store_true", help="derive again even if nothing changed")
    p = add("check", _check, "fail if a folder of generated C differs from a fresh generation")
    p.add_argument("--no-cache", action="store_true", help="derive again instead of using the cache")
    p.add_argument("--json", type=_path, metavar="FILE", help="also write the result as JSON ('-': stdout)")
    for name, fn, help_ in (("verify", _verify, "compile the generated C and compare it with the numpy reference"),
                            ("all", _all, "the main job: generate, check, verify, simulate, embedded, with a summary")):
        p = add(name, fn, help_)
        p.add_argument("-n", type=_count(1, VERIFY_MAX_N, "the most the checks hold in memory (about 0.5 GB)"),
                       default=10_000, help=f"random samples per function (default 10000, at most {VERIFY_MAX_N:,})")
        p.add_argument("--seed", type=_count(0), default=0)
        if name == "verify":
            p.add_argument("--json", type=_path, metavar="FILE", help="also write the result as JSON ('-': stdout)")
        else:
            p.add_argument("--results", type=_path, default=paths.RESULTS / "paper",
                           help="where the paper scenario's metrics and figures go (default ./results/paper)")
    p = add("simulate", _simulate, "run a closed-loop scenario with the generated C controller in the loop",
            params=False, out=True)
    p.add_argument("scenario", type=_path, help="scenario file (TOML, docs/scenarios.md)")
    p.add_argument("--law", choices=tuple(LAW_NAMES), help="override the scenario's law (paper: the paper's controller "
                   "exactly, every extension off)")
    p.add_argument("--strict", action="store_true", help="exit 1 when the paper's claims do not hold")
    p = add("embedded", _embedded, "cross-compile for the Cortex-M4F, size, stack, cost, and run the PIL test on QEMU")
    p.add_argument("--json", type=_path, metavar="FILE", help="also write the result (sizes, stacks, cost table) as JSON")
    add("bench", _bench, "benchmark the generated C against sympy's C printer and numpy (not a test)",
        out=paths.RESULTS / "bench")
    add("suite", _suite, "fly the scenario suite (scenarios/suite/) with each law; table and figure (a benchmark)",
        params=False, out=paths.RESULTS / "suite")
    add("servo", _servo, "fly a heading turn with a lagging servo, servo-aware allocation against unaware (a benchmark)",
        params=False, out=paths.RESULTS / "servo")
    p = add("montecarlo", _montecarlo, "closed-loop runs with the plant, disturbance and start perturbed, on Dask",
            params=False, out=True)
    p.add_argument("scenario", type=_path)
    p.add_argument("-n", type=_count(1, MONTECARLO_MAX_N, "the most runs whose records a campaign holds in "
                                       "memory (about 0.2 GB)"),
                   default=1000, help=f"number of runs (default 1000, at most {MONTECARLO_MAX_N:,})")
    p.add_argument("--seed", type=_count(0), default=0, help="campaign seed: run i draws from default_rng([seed, i])")
    p.add_argument("--spread", type=float, default=0.2,
                   help="relative perturbation of m, J, l, l3, k, in [0, 1) (default 0.2)")
    p.add_argument("--scheduler", help="address of an existing Dask scheduler, tcp://host:port (default: a local cluster)")
    p.add_argument("--workers", type=_count(1), help="local cluster size (default: one process per core)")
    p.add_argument("--run", type=_count(0), help="replay only run RUN of the campaign, with figures")
    p = add("fuzz", _fuzz, "run the libFuzzer harnesses of verify/fuzz/ for a bounded time", params=False)
    p.add_argument("--seconds", type=_seconds, default=60.0, help="per target (default 60)")
    p.add_argument("--target", action="append", choices=("controller_step", "wrench_inverse"),
                   help="fuzz only this target (repeatable)")
    p.add_argument("--merge", action="store_true", help="add the new coverage to the committed corpus (checkout only)")
    p.add_argument("--write-seeds", action="store_true", help="rewrite the corpus's hand-made seeds first")
    p = add("compare", _compare, "run a scenario with each law (RISE, PD, the paper's); tabulate attitude errors",
            params=False, out=True)
    p.add_argument("scenario", type=_path)
    return ap


def _error_report(args, error: str) -> None:
    """The --json report of a command that ended on an error: which command, ok false, the error."""
    path = getattr(args, "json", None)
    if path is None:
        return
    try:
        _report(path, {"command": args.command, "ok": False, "error": error})
    except OutputError as exc:
        if str(exc) != error:  # not the error just said, of writing this report
            print(f"tririse: --json: {exc}", file=sys.stderr)


def _run(args) -> int:
    """The command's exit code, with every error said on stderr: bad input or output 2, Ctrl-C 130; a
    check's tool that failed 1, with its output; a bug 1, with its traceback (it is not the user's to fix,
    and must not be hidden)."""
    from tririse.toolchain.tools import ToolFailed

    try:
        return args.func(args)
    except (InputError, OutputError) as exc:
        error, code = str(exc), 2
    except ToolFailed as exc:  # a check's tool found something (a compile error, a cppcheck finding): the check failed
        error, code = str(exc), 1
    except OSError as exc:  # one the command did not name itself: a path of an argument
        error, code = f"{exc.filename or 'input/output'}: {exc.strerror or exc}", 2
    except Terminated:
        error, code = "terminated", 143
    except KeyboardInterrupt:
        error, code = "interrupted", 130
    except Exception as exc:  # noqa: BLE001 - a bug: said as such, with its traceback
        import traceback

        print(f"tririse: internal error (a bug in tririse, not in the input): {type(exc).__name__}: {exc}\n"
              "please report it with the command line; the traceback follows", file=sys.stderr)
        traceback.print_exc()
        error = f"internal error: {type(exc).__name__}: {exc}"
        _error_report(args, error)
        return 1
    print(f"tririse: {error}", file=sys.stderr, flush=True)
    _error_report(args, error)
    return code


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that the same clean-up runs (the writer drops its staging)."""


_signalled: list[int] = []  # the signals received, also those a library swallowed (casadi polls SIGINT)


def _on_signal(signum, frame):
    _signalled.append(signum)
    raise Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()


def main(argv: list[str] | None = None) -> int:
    """The command line's exit code: 0, 1 (a check failed, or a bug), 2 (bad input or output),
    130 (Ctrl-C) or 143 (SIGTERM)."""
    previous = {s: signal.signal(s, _on_signal) for s in (signal.SIGINT, signal.SIGTERM)} \
        if threading.current_thread() is threading.main_thread() else {}
    _signalled.clear()
    try:
        args = parser().parse_args(argv)
        code = _run(args)
        if _signalled and code not in (130, 143):  # the signal was caught below us: say it all the same
            raise Terminated() if signal.SIGTERM in _signalled else KeyboardInterrupt()
        return code
    except KeyboardInterrupt as exc:  # while parsing, or while reporting, or swallowed by a library
        terminated = isinstance(exc, Terminated) or signal.SIGTERM in _signalled
        print(f"tririse: {'terminated' if terminated else 'interrupted'}", file=sys.stderr)
        return 143 if terminated else 130
    finally:
        for s, handler in previous.items():
            # the command line's process exits now: a late signal must not kill it without a word (with
            # Python's handler back, a Ctrl-C after the commit died of SIGINT, its output whole)
            signal.signal(s, signal.SIG_IGN if argv is None else handler)


if __name__ == "__main__":
    sys.exit(main())
