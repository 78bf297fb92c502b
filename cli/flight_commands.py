"""The commands that fly scenarios with the generated C in the loop: ``simulate``, ``compare`` and
``montecarlo``."""
from __future__ import annotations

import math
import os
import sys

from tririse.core.inputs import InputError

from .output import generated_c, harness, print_metrics, refuse_out, say, write


def _warn_gains(s) -> None:
    from tririse.sim.scenario import gain_warnings

    for line in gain_warnings(s):
        print(f"tririse: warning: {s.name}: {line}", file=sys.stderr)


def simulate(args) -> int:
    from tririse.sim import metrics, simulate
    from tririse.sim.scenario import LAWS, load_scenario

    s = load_scenario(args.scenario)
    if args.law:
        s = s.with_law(LAWS[args.law])
    refuse_out(args)
    _warn_gains(s)
    m, files = simulate.simulate(s, harness(args), say)
    write(files, args)
    say(f"wrote {', '.join(sorted(files))} to {args.out}")
    print_metrics(m)
    limits = metrics.flight_limits(m)
    say("flight limits (every step flown, none refused, finite, tilt <= tilt_max, |delta| <= delta_max, "
        "thrusts within [f_min, f_max]): " + ("hold" if not limits else "FAIL: " + "; ".join(limits)))
    failures = metrics.passes_paper_claims(m)
    say("paper's claims (the limits, true attitude within +-1 deg from 5 s, |delta| <= 20 deg, thrusts > 0): "
        + ("hold" if not failures else "FAIL: " + "; ".join(failures)))
    return 1 if failures and args.strict else 0


def compare(args) -> int:
    from tririse.sim import simulate
    from tririse.sim.scenario import load_scenario

    s = load_scenario(args.scenario)
    refuse_out(args)
    _warn_gains(s)
    by_law, files = simulate.compare(s, harness(args), say)
    write(files, args)
    say(f"wrote {len(files)} files to {args.out}\n")
    sys.stdout.write(simulate.comparison_table(by_law))
    return 0


def montecarlo(args) -> int:
    from tririse.sim import montecarlo
    from tririse.sim.scenario import load_scenario

    s = load_scenario(args.scenario)
    how = montecarlo.Perturbation(spread=args.spread)
    refuse_out(args)
    if args.run is not None:
        return _replay(args, s, how)
    generated_c(args.generated)
    try:
        from tqdm import tqdm
    except ImportError:
        raise InputError("tririse montecarlo needs its extra: pip install 'tririse[montecarlo]'") from None

    where = f"the Dask scheduler at {args.scheduler}" if args.scheduler else \
        f"a local Dask cluster of {args.workers or os.cpu_count()} worker processes"
    say(f"{args.n} closed-loop runs of {s.name} ({s.duration:g} s each) on {where}, seed {args.seed} ...")
    bars = []  # the bar starts once the cluster answers, so that a connection error stands alone

    def progress(done: int, n: int) -> None:
        if not bars:
            bars.append(tqdm(total=n, unit="run", file=sys.stderr, mininterval=1.0, dynamic_ncols=True))
        bars[0].update(done - bars[0].n)

    try:
        out = montecarlo.report(args.generated, s, args.n, args.seed, how, args.scheduler, args.workers, progress)
    finally:
        for bar in bars:
            bar.close()
    write(montecarlo.outputs(out), args)
    _print_campaign(out, args.n)
    say(f"wrote montecarlo.json (every run), summary.json and histogram.png to {args.out}")
    return 0


def _replay(args, s, how) -> int:
    """One run of a campaign, with the figures of `simulate`."""
    from tririse.sim import montecarlo, simulate

    one = montecarlo.perturbed(s, args.seed, args.run, how)
    say(f"run {args.run} of campaign seed {args.seed}: plant m = {one.plant.m:.4g} kg, J = "
        f"{', '.join(f'{j:.4g}' for j in one.plant.J)} kg m^2, l = {one.plant.l:.4g} m, l3 = {one.plant.l3:.4g} m, "
        f"k = {one.plant.k:.4g} m")
    m, files = simulate.simulate(one, harness(args), say)
    write(files, args)
    print_metrics(m)
    return 0


def _print_campaign(out: dict, n: int) -> None:
    from tririse.sim import metrics

    a = out["attitude_error_max_deg_after_5s"]
    kept = n - out["certificate"]["failures"]
    say(f"{kept} of {n} runs ({math.floor(1e4 * kept / n) / 100:g} %) keep the attitude within "
        f"+-{metrics.ATTITUDE_BAND_DEG:g} deg after {metrics.ATTITUDE_FROM_S:g} s "
        f"(max error: median {a['median']:.3g} deg, 95th percentile {a['p95']:.3g}, worst {a['max']:.3g}); "
        f"{out['wall_s']:.1f} s wall")
    say(f"requirement: {out['certificate']['requirement']}; {out['certificate']['statement']}")
    if out["failed_statuses"]:
        say(f"runs stopped by a controller status: {out['failed_statuses']}")
    say("worst runs (replay one with --seed S --run I --out DIR):")
    for w in out["worst"]:
        say(f"  run {w['index']:>5}  seed {w['seed']}  status {w['status']}  "
            f"max error {w['attitude_error_max_deg_after_5s']:.4g} deg")
