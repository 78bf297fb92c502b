"""Monte Carlo robustness of the generated controller: ``tririse montecarlo SCENARIO -n N``.

Run i perturbs the scenario's plant (not the controller's model, which stays nominal) and its
disturbance and initial state, all drawn from ``numpy.random.default_rng([seed, i])``: a run is
reproducible from (seed, i) alone, whatever cluster ran it and in whichever order.

Perturbation (Perturbation's fields): mass, each principal inertia, l, l3 and k each scaled by
U(1 - spread, 1 + spread), spread = 0.2; each disturbance sine's amplitude scaled by U(0, 2) and
its frequency by U(0.5, 2), phases U(0, 2 pi); the initial position offset by U(+-0.5 m) per axis,
velocity U(+-0.5 m/s), roll and pitch U(+-10 deg), yaw U(+-30 deg), body rates U(+-0.5 rad/s).

The runs go to Dask in batches (``batches``): a LocalCluster with one single-threaded worker process
per core, or the cluster whose scheduler address is given.  The generated sources are scattered to
every worker, so a remote worker needs only tririse installed and gcc.  The client compiles the
closed-loop harness while the cluster starts and scatters the library too: a worker on the client's
platform loads it, any other compiles its own, once.  Each worker computes the reference once.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import platform
import re
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from tririse.core.inputs import InputError
from tririse.core.layout import STATE

from .closed_loop import Harness
from .disturbances import Sine
from .metrics import ATTITUDE_BAND_DEG, ATTITUDE_FROM_S
from .scenario import Scenario

SOURCES = ("tricopter.h", "tricopter.c")


@dataclass(frozen=True)
class Perturbation:
    spread: float = 0.2  # relative, of m, J, l, l3, k of the plant
    amplitude: tuple[float, float] = (0.0, 2.0)  # scale of each disturbance sine's amplitude
    frequency: tuple[float, float] = (0.5, 2.0)  # scale of its frequency
    position_m: float = 0.5
    velocity_m_s: float = 0.5
    tilt_deg: float = 10.0
    yaw_deg: float = 30.0
    rate_rad_s: float = 0.5

    def __post_init__(self):
        if not 0.0 <= self.spread < 1.0:
            raise InputError(f"--spread {self.spread:g}: the relative perturbation must lie in [0, 1), so that every "
                             "perturbed m, J, l, l3 and k stays positive")


def perturbed(s: Scenario, seed: int, index: int, how: Perturbation = Perturbation()) -> Scenario:
    """The scenario of run ``index`` of the campaign ``seed``."""
    rng = np.random.default_rng([seed, index])
    lo, hi = 1 - how.spread, 1 + how.spread
    plant = replace(s.plant, m=s.plant.m * rng.uniform(lo, hi),
                    J=tuple(float(j) * rng.uniform(lo, hi) for j in s.plant.J),
                    l=s.plant.l * rng.uniform(lo, hi), l3=s.plant.l3 * rng.uniform(lo, hi),
                    k=s.plant.k * rng.uniform(lo, hi))
    sines = tuple(Sine(d.axis, d.amplitude * rng.uniform(*how.amplitude), d.frequency * rng.uniform(*how.frequency),
                       rng.uniform(0, 2 * math.pi)) for d in s.sines)
    x0 = s.x0.copy()
    x0[STATE["xi"]] += rng.uniform(-how.position_m, how.position_m, 3)
    x0[STATE["xi_dot"]] += rng.uniform(-how.velocity_m_s, how.velocity_m_s, 3)
    x0[STATE["eta"]] += np.radians([*rng.uniform(-how.tilt_deg, how.tilt_deg, 2),
                                    rng.uniform(-how.yaw_deg, how.yaw_deg)])
    x0[STATE["omega_body"]] += rng.uniform(-how.rate_rad_s, how.rate_rad_s, 3)
    return replace(s, plant=plant, sines=sines, x0=x0)


_HARNESS: dict[str, tuple[tempfile.TemporaryDirectory, Harness]] = {}


def platform_tag() -> str:
    """Where a compiled harness library can be loaded: the OS, the machine and the C library."""
    return json.dumps([sys.platform, platform.machine(), *platform.libc_ver()])


def _harness(sources: dict[str, str], library: tuple[str, bytes] | None = None) -> Harness:
    """The closed-loop harness of these generated sources, once per worker process: ``library`` (the
    platform_tag and bytes of one the client compiled from them) loaded where the platform matches,
    else compiled here."""
    key = hashlib.sha256(json.dumps(sources, sort_keys=True).encode()).hexdigest()
    if key not in _HARNESS:
        folder = tempfile.TemporaryDirectory(prefix="tririse-mc-")
        for name, text in sources.items():
            (Path(folder.name) / name).write_text(text, encoding="utf-8")
        prebuilt = None
        if library is not None and library[0] == platform_tag():
            prebuilt = Path(folder.name) / "harness.so"
            prebuilt.write_bytes(library[1])
        _HARNESS[key] = folder, Harness(Path(folder.name), reuse_logs=True, prebuilt=prebuilt)
    return _HARNESS[key][1]


_REFERENCE: dict[str, np.ndarray] = {}


def _reference(base: Scenario) -> np.ndarray:
    """base.reference_samples(), once per worker process and reference."""
    key = json.dumps([base.reference, base.n_steps, base.dt], sort_keys=True, default=repr)
    if key not in _REFERENCE:
        _REFERENCE[key] = base.reference_samples()
    return _REFERENCE[key]


def run_batch(sources: dict[str, str], base: Scenario, seed: int, indices, how: Perturbation,
              library: tuple[str, bytes] | None = None) -> list[dict]:
    """Runs ``indices`` of the campaign, in one task: the harness built once per worker (``library``:
    as _harness), the reference, which no perturbation changes, computed once per worker, and each
    run's figures kept by the C loop as it flies (Run.summary), so that no log is read."""
    harness, reference = _harness(sources, library), _reference(base)
    out = []
    for i in indices:
        s = perturbed(base, seed, i, how)
        out.append(_record(s, i, seed, harness.run(s, reference, summary_from=ATTITUDE_FROM_S)))
    return out


def run_one(sources: dict[str, str], base: Scenario, seed: int, index: int, how: Perturbation) -> dict:
    """One run: its seed, the perturbed plant, and what it achieved."""
    return run_batch(sources, base, seed, [index], how)[0]


def _record(s: Scenario, index: int, seed: int, run) -> dict:
    """A run's record: the plant's true attitude error after 5 s and the RMS position error."""
    summary = run.summary
    finite = bool(summary is not None and summary.finite == 1.0)
    ok = bool(run.status == 0 and run.completed and finite and run.t[-1] >= ATTITUDE_FROM_S)
    worst = math.degrees(summary.attitude) if ok else math.inf
    return {"index": index, "seed": seed, "status": run.status, "completed": run.completed, "finite": finite,
            "attitude_error_max_deg_after_5s": worst, "meets_bound": worst <= ATTITUDE_BAND_DEG,
            "position_error_rms_m": math.sqrt(summary.position / run.t.size) if ok else math.inf,
            "plant": {"m": s.plant.m, "J": list(s.plant.J), "l": s.plant.l, "l3": s.plant.l3, "k": s.plant.k}}


#: Tasks per worker a campaign is cut into: enough to balance the load and show progress, few enough
#: that the scheduler's cost per task (milliseconds) stays small beside a batch's runs.
TASKS_PER_WORKER = 16


def batches(n: int, workers: int) -> list[range]:
    """The run indices 0 .. n - 1 in consecutive batches, TASKS_PER_WORKER per worker."""
    size = max(1, math.ceil(n / (max(workers, 1) * TASKS_PER_WORKER)))
    return [range(i, min(i + size, n)) for i in range(0, n, size)]


#: How long a --scheduler address may take to answer [s].
CONNECT_TIMEOUT_S = 10.0
_ADDRESS = re.compile(r"(tcp|tls|ws|wss|ucx)://[^\s/:]+(:\d{1,5})?/?")


def client(scheduler: str | None, workers: int | None = None):
    """A Dask client: of the given scheduler, or of a new local cluster (one process per core)."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise InputError("tririse montecarlo needs Dask: pip install 'tririse[montecarlo]'") from None
    if scheduler:
        if not _ADDRESS.fullmatch(scheduler):
            raise InputError(f"--scheduler {scheduler!r}: not a Dask scheduler address such as tcp://host:8786")
        try:
            return Client(scheduler, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError) as exc:
            raise InputError(f"--scheduler {scheduler}: no Dask scheduler answered within "
                             f"{CONNECT_TIMEOUT_S:g} s ({type(exc).__name__})") from None
    n = workers or os.cpu_count() or 1
    return Client(LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0"))


def campaign(generated_dir: Path, base: Scenario, n: int, seed: int = 0, how: Perturbation = Perturbation(),
             scheduler: str | None = None, workers: int | None = None,
             progress: Callable[[int, int], None] | None = None) -> list[dict]:
    """The n runs of campaign ``seed``, sorted by index."""
    from dask.distributed import as_completed

    sources = {name: (Path(generated_dir) / name).read_text(encoding="utf-8") for name in SOURCES}
    built: list[tuple[str, bytes]] = []

    def build() -> None:  # while the cluster starts; a client without a compiler leaves it to the workers
        try:
            built.append((platform_tag(), _harness(sources).lib.path.read_bytes()))
        except (OSError, RuntimeError):
            pass

    builder = threading.Thread(target=build)
    builder.start()
    try:
        c = client(scheduler, workers)
    finally:
        builder.join()
    with c:
        sources_f, base_f = c.scatter(sources, broadcast=True), c.scatter(base, broadcast=True)
        library_f = c.scatter(built[0], broadcast=True) if built else None
        cores = sum(c.nthreads().values()) or 1
        futures = [c.submit(run_batch, sources_f, base_f, seed, list(b), how, library_f, pure=False)
                   for b in batches(n, cores)]
        if progress:
            progress(0, n)  # connected and submitted
        results = []
        for future in as_completed(futures):
            results.extend(future.result())
            if progress:
                progress(len(results), n)
    return sorted(results, key=lambda r: r["index"])


#: The confidence of a campaign's statement (its certificate).
CONFIDENCE = 0.95
#: What a run must do to count as a success: every step flown without a refusal, a finite state, and the plant's
#: true attitude error within the paper's band after its settling time.
REQUIREMENT = (f"every step flown with TRI_OK, a finite state, and the plant's true attitude error within "
               f"+-{ATTITUDE_BAND_DEG:g} deg after {ATTITUDE_FROM_S:g} s")


def success_lower_bound(runs: int, failures: int, confidence: float = CONFIDENCE) -> float:
    """The one-sided Clopper-Pearson lower bound p_L on the probability p that a run succeeds, from ``failures``
    of ``runs`` independent runs: P(at most ``failures`` failures | p_L) = 1 - confidence, so p >= p_L at that
    confidence; with no failure p_L = (1 - confidence)^(1 / runs).  Order statistics of the runs alone: no
    distribution of the figures is assumed."""
    if not 0 <= failures <= runs or runs == 0 or not 0.0 < confidence < 1.0:
        raise ValueError(f"no bound from {failures} failures of {runs} runs at confidence {confidence}")
    if failures == runs:
        return 0.0

    def tail(p: float) -> float:  # P(at most `failures` failures | success probability p), increasing in p
        log_p, log_q = math.log(p), math.log1p(-p)
        return math.fsum(math.exp(math.lgamma(runs + 1) - math.lgamma(f + 1) - math.lgamma(runs - f + 1)
                                  + (runs - f) * log_p + f * log_q) for f in range(failures + 1))

    lo, hi = 0.0, 1.0
    for _ in range(200):  # bisection to the last bit: tail(lo) < 1 - c <= tail(hi)
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        lo, hi = (mid, hi) if tail(mid) < 1.0 - confidence else (lo, mid)
    return hi if failures else (1.0 - confidence) ** (1.0 / runs)


def runs_needed(probability: float, confidence: float = CONFIDENCE) -> int:
    """How many runs, all successes, show a success probability >= ``probability`` at ``confidence``: the least
    N with probability^N <= 1 - confidence."""
    return math.ceil(math.log1p(-confidence) / math.log(probability))


def certificate(results: list[dict], confidence: float = CONFIDENCE) -> dict:
    """The campaign's statement: how many runs met REQUIREMENT, and the probability it then holds with."""
    runs, failures = len(results), sum(not r["meets_bound"] for r in results)
    p = success_lower_bound(runs, failures, confidence)
    return {"requirement": REQUIREMENT, "runs": runs, "failures": failures, "confidence": confidence,
            "probability_at_least": p,
            "statement": f"the requirement held in {runs - failures} of {runs} runs, so a run meets it with "
                         f"probability >= {math.floor(p * 1e4) / 1e4:.4f} at {confidence:.0%} confidence "
                         f"({runs_needed(0.999, confidence):,} runs without a failure show >= 0.999)"}


def summary(results: list[dict], scenario: str, how: Perturbation) -> dict:
    errors = np.array([r["attitude_error_max_deg_after_5s"] for r in results])
    ok = np.array([r["meets_bound"] for r in results])
    worst = sorted(results, key=lambda r: -r["attitude_error_max_deg_after_5s"])[:5]
    return {"scenario": scenario, "runs": len(results), "seed": results[0]["seed"] if results else None,
            "bound_deg": ATTITUDE_BAND_DEG, "from_s": ATTITUDE_FROM_S, "perturbation": asdict(how),
            "fraction_meeting_bound": float(ok.mean()) if results else None,
            "certificate": certificate(results) if results else None,
            "failed_statuses": sorted({r["status"] for r in results if r["status"] != 0}),
            "attitude_error_max_deg_after_5s": {
                "median": float(np.median(errors)), "p95": float(np.percentile(errors, 95)),
                "max": float(np.max(errors))} if results else None,
            "worst": [{"index": r["index"], "seed": r["seed"], "status": r["status"],
                       "attitude_error_max_deg_after_5s": r["attitude_error_max_deg_after_5s"]} for r in worst],
            "results": results}


def report(generated_dir: Path, base: Scenario, n: int, seed: int, how: Perturbation, scheduler: str | None,
           workers: int | None, progress: Callable[[int, int], None] | None = None) -> dict:
    """The report of `tririse montecarlo`: the summary of campaign ``seed``, its wall time, and every run."""
    t0 = time.perf_counter()
    results = campaign(generated_dir, base, n, seed, how, scheduler, workers, progress=progress)
    return {**summary(results, base.name, how), "wall_s": time.perf_counter() - t0}


def outputs(out: dict) -> dict[str, str | bytes]:
    """The files of a campaign's report: montecarlo.json (every run), summary.json and histogram.png."""
    from .plots import montecarlo_histogram

    head = {k: v for k, v in out.items() if k != "results"}
    return {"montecarlo.json": json.dumps(out) + "\n", "summary.json": json.dumps(head, indent=1) + "\n",
            "histogram.png": montecarlo_histogram(out)}
