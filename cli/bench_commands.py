"""The benchmarks: ``bench`` (the generated C against the alternatives), ``suite`` (the scenario suite,
judged) and ``servo`` (the servo-aware allocation against the unaware one)."""
from __future__ import annotations

import json

from tririse.core import paths

from .output import fmt, generated_c, harness, refuse_out, say, write


def bench(args) -> int:
    from tririse.bench import bench

    refuse_out(args)
    result = bench.report(generated_c(args.generated), args.params, paths.PAPER_SCENARIO, say)
    write({"bench.json": json.dumps(result, indent=2) + "\n"}, args)
    _print_functions(result["functions"])
    g, sim, mc = result["regeneration"], result["simulation"], result["montecarlo"]
    say(f"  regeneration: cold {g['regenerate_cold_s']:.2f} s, new vehicle {g['regenerate_new_vehicle_s']:.2f} s, "
        f"unchanged {g['regenerate_unchanged_s']:.2f} s")
    say(f"  simulation of {sim['scenario']}: {sim['simulated_s']:g} s in {sim['wall_s']:.3f} s wall = "
        f"{sim['real_time_factor']:.0f}x real time")
    say(f"  Monte Carlo of {mc['scenario']}, {mc['runs']} runs: serial {mc['serial_s']:.1f} s, {mc['workers']} "
        f"workers {mc['cluster_s']:.1f} s ({mc['speedup']:.2f}x); a run costs {mc['per_run_over_c_loop']:.2f}x its "
        "C closed loop")
    say(f"wrote {args.out / 'bench.json'}")
    return 0


def _print_functions(rows: list[dict]) -> None:
    say(f"\n  {'function':<24}{'C ns':>8}{'sympy-C':>9}{'SymForce':>9}{'numpy':>10}{'x numpy':>9}"
        f"{'Ir C':>7}{'Ir sympy':>9}{'Ir SymF':>8}{'ops C':>7}{'ops SymF':>9}")
    for r in rows:
        say(f"  {r.get('case', r['function']):<24}{r['generated_ns']:>8.1f}{fmt(r['sympy_c_ns'], '.1f'):>9}"
            f"{fmt(r['symforce_ns'], '.1f'):>9}{fmt(r['numpy_ns'], '.0f'):>10}{fmt(r['speedup_vs_numpy'], '.0f'):>9}"
            f"{fmt(r['generated_instructions_per_call'], '.0f'):>7}"
            f"{fmt(r['sympy_c_instructions_per_call'], '.0f'):>9}{fmt(r['symforce_instructions_per_call'], '.0f'):>8}"
            f"{fmt(r['casadi_operations'], 'd'):>7}{fmt(r['symforce_total_ops'], 'd'):>9}")
    say("  ns: median per call at -O2 (ratios from this one run); Ir: instructions per call under callgrind, libm "
        "included; ops: CasADi operations after CSE, SymForce's 'Total ops'")
    steps = [r for r in rows if r["function"] == "tri_controller_step" and r["saturation"]]
    if all(r["over_unsaturated"] is not None for r in steps):
        say("  saturated steps over the unsaturated one, in instructions: "
            + ", ".join(f"{r['case'].removeprefix('controller_step_')} {r['over_unsaturated']:.3f}x" for r in steps))
    allocations = [r for r in rows if r["function"] == "tri_allocate" and r["saturation"]]
    if all(r["over_line_instructions"] is not None for r in allocations):
        say("  tri_allocate's paths against the line's (the yaw step's), in instructions: "
            + ", ".join(f"{r['case'].removeprefix('allocate_')} {r['over_line_instructions']:+.0f}"
                        for r in allocations))


def suite(args) -> int:
    from tririse.bench import suite

    refuse_out(args)
    h = harness(args)
    say(f"the scenario suite: {len(suite.SUITE)} cases, each with {', '.join(l.upper() for l in suite.SUITE_LAWS)} ...")
    result = suite.run(h, say)
    files = suite.outputs(result)
    write(files, args)
    missed = [row["case"] for row in result["cases"] if row["misses"]]
    say(f"the default controller meets its bounds in {len(result['cases']) - len(missed)} of {len(result['cases'])} "
        "cases" + (f"; misses: {', '.join(missed)}" if missed else ""))
    say(f"wrote {', '.join(sorted(files))} to {args.out}")
    return 0


def servo(args) -> int:
    from tririse.bench import servo

    refuse_out(args)
    h = harness(args)
    say(f"the servo-aware allocation: {servo.CASE}, {len(servo.RUNS)} runs of a lagging servo and the "
        "controller's model of it ...")
    result, traces = servo.run(h, say)
    files = servo.outputs(result, traces)
    write(files, args)
    say(f"wrote {', '.join(sorted(files))} to {args.out}")
    return 0
