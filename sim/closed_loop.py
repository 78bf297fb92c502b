"""Closed-loop runs of a scenario: the generated C controller and plant (sim/sim_harness.c).

The controller measures the plant state every dt, its (f, delta) is held over ``plant_substeps``
classical RK4 steps, and the disturbance is sampled at the RK4 stage times
(verify.checks.closed_loop runs the same schedule in numpy, to check this one against).
"""
from __future__ import annotations

import ctypes
import re
import tempfile
import time
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import numpy as np

from tririse.core.layout import COMMAND_FIELDS, N_STATE, layout_size, layout_slices

from tririse.verify.bindings.clib import Library, compile_object, header_struct, public_functions

from .disturbances import HARNESS
from .effects import Effects
from .scenario import Scenario

SIM_CONTROLLER = Path(__file__).with_name("sim_controller.c")
COMMAND = layout_slices(COMMAND_FIELDS)
N_COMMAND = layout_size(COMMAND_FIELDS)
#: struct sim_effects as sim_harness.c declares it; its members are the fields of effects.Effects.
SimEffects = header_struct(HARNESS.read_text(encoding="utf-8"), "sim_effects", {"double": ctypes.c_double})
if {f for f, _ in SimEffects._fields_} != {f.name for f in fields(Effects)}:
    raise RuntimeError("struct sim_effects (sim_harness.c) and sim.effects.Effects name different members")


@dataclass(frozen=True)
class Summary:
    """What sim_harness.c keeps of a run as it flies (enum SUMMARY_*, in order): the largest true
    attitude error from ``summary_from`` on [rad], the sum of |xi - xi_d|^2 over the steps [m^2],
    and whether every command was finite."""

    attitude: float
    position: float
    finite: float


N_SUMMARY = len(fields(Summary))
_SUMMARY_ENUM = re.search(r"enum \{ (SUMMARY_\w+(?:, SUMMARY_\w+)*) \};", HARNESS.read_text(encoding="utf-8"))
if _SUMMARY_ENUM is None or [n.removeprefix("SUMMARY_").lower() for n in _SUMMARY_ENUM.group(1).split(", ")] != [
        f.name for f in fields(Summary)]:
    raise RuntimeError("the SUMMARY_* enum of sim_harness.c and sim.closed_loop.Summary name different entries")


@dataclass(frozen=True)
class Run:
    """One closed-loop run, the n steps that were flown and nothing else: state x(t_k) for k = 0..n
    (n + 1 rows), the command and status of each step (n rows, columns laid out as COMMAND_FIELDS),
    and the inputs it ran on.  A failed step holds the last good command and the flight goes on; a
    run ends early only if init failed (n = 0) or the plant state stopped being finite."""

    t: np.ndarray  # (n,) controller sample times [s]
    x: np.ndarray  # (n + 1, 12)
    command: np.ndarray  # (n, N_COMMAND)
    reference: np.ndarray  # (n, 14)
    tau_d: np.ndarray  # (n, 3) disturbance at the controller sample times [N m]
    statuses: np.ndarray  # (n,) enum tri_status of each step
    planned: int  # the scenario's number of steps
    init_status: int = 0
    saturation: np.ndarray | None = None  # (n,) enum tri_saturation bits of each step
    servo: np.ndarray | None = None  # (n,) the servo's angle [rad] at the end of each step (the plant's)
    summary: "Summary | None" = None  # sim_harness.c's, of the steps flown (None from the numpy loop)

    @property
    def status(self) -> int:
        """init's status if it failed, else the first failed step's, else TRI_OK (0)."""
        failed = self.statuses[self.statuses != 0]
        return self.init_status or (int(failed[0]) if failed.size else 0)

    @property
    def completed(self) -> bool:
        """Whether every planned step was flown (it may still have failed steps)."""
        return self.init_status == 0 and self.t.size == self.planned

    def field(self, name: str) -> np.ndarray:
        return self.command[:, COMMAND[name]]

    def largest_difference(self, other: "Run") -> float:
        """max |self - other| over every state, command and servo sample (compared with AGREEMENT);
        inf when the runs did not fly the same steps or their statuses or saturation bits differ."""
        if (self.x.shape != other.x.shape or not np.array_equal(self.statuses, other.statuses)
                or not np.array_equal(self.saturation, other.saturation)):
            return float("inf")
        return max(float(np.max(np.abs(a - b))) for a, b in ((self.x, other.x), (self.command, other.command),
                                                             (self.servo, other.servo)))


class Harness:
    """The generated sources, sim_harness.c and sim_controller.c compiled into one library.

    ``controller="float"`` builds the controller side in single precision (its tri_* symbols
    renamed tri_f_* by the preprocessor) while the plant stays double.  With ``reuse_logs`` every
    run writes into the same log arrays, so a Run's arrays hold only until the next run."""

    def __init__(self, generated_dir: Path, opt: str = "-O2", controller: str = "double", reuse_logs: bool = False,
                 prebuilt: Path | None = None):
        """``prebuilt``: the library of a Harness of the same sources and options (its ``lib.path``), loaded
        instead of compiled (a Monte Carlo worker on the client's platform)."""
        self._reuse, self._logs = reuse_logs, None
        if controller not in ("double", "float"):
            raise ValueError(f"controller precision must be 'double' or 'float', not {controller!r}")
        self._tmp = tempfile.TemporaryDirectory(prefix="tririse-harness-")
        sources = [HARNESS]
        if controller == "double":
            sources.append(SIM_CONTROLLER)
        else:
            renames = [f"-D{n}=tri_f_{n[4:]}" for n in public_functions(generated_dir)]
            for src in (Path(generated_dir) / "tricopter.c", SIM_CONTROLLER):
                obj = Path(self._tmp.name) / f"{src.stem}-float.o"
                compile_object(generated_dir, obj, extra=(opt, "-fPIC", "-DTRI_SINGLE_PRECISION", *renames),
                               source=src)
                sources.append(obj)
        self.lib = Library(generated_dir, opt=opt, sources=sources, prebuilt=prebuilt)
        self.c_seconds = 0.0  # wall time spent in tri_sim_run (the C closed loop alone), for benchmarks
        D, I = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int)
        fn = self.lib.lib.tri_sim_run
        fn.restype = ctypes.c_int
        fn.argtypes = [D, D, D, ctypes.c_int, D, D, ctypes.c_int, D, ctypes.c_int, D, ctypes.c_int, D,
                       ctypes.POINTER(SimEffects), D, ctypes.c_long, ctypes.c_int, ctypes.c_double, ctypes.c_int,
                       ctypes.c_double, D, D, D, D, I, I, D, ctypes.POINTER(ctypes.c_long)]

    def _log_arrays(self, n: int) -> tuple[np.ndarray, ...]:
        """The logs of an n-step run: new arrays, or with ``reuse_logs`` the last run's when they fit
        (a campaign reads only Run.summary, and fresh pages cost a fault each, in every process)."""
        if self._reuse and self._logs is not None and self._logs[0].shape[0] == n + 1:
            return self._logs
        logs = (np.zeros((n + 1, N_STATE)), np.zeros((n, N_COMMAND)), np.zeros((n, 3)), np.zeros(n),
                np.zeros(n, dtype=np.intc), np.zeros(n, dtype=np.intc))
        if self._reuse:
            self._logs = logs
        return logs

    def run(self, s: Scenario, reference: np.ndarray | None = None, summary_from: float = 0.0) -> Run:
        """Fly ``s``; ``reference`` may pass s.reference_samples() computed once for many runs of the
        same reference (a Monte Carlo campaign), whose Run.summary then covers the attitude error from
        ``summary_from`` [s] on."""
        n = s.n_steps
        refs = np.ascontiguousarray(s.reference_samples() if reference is None else reference)
        sines = np.array([[d.axis, d.amplitude, d.frequency, d.phase] for d in s.sines]).reshape(-1, 4)
        steps = np.array([[d.axis, d.amplitude, d.at] for d in s.steps]).reshape(-1, 3)
        forces = np.array([d.row() for d in s.forces]).reshape(-1, 7)
        noise = s.noise.samples(n, s.dt)
        x_log, cmd_log, tau_log, servo_log, status_log, sat_log = self._log_arrays(n)
        flown, summary = ctypes.c_long(0), np.zeros(N_SUMMARY)

        def ptr(a):
            if a is None:
                return None
            return np.ascontiguousarray(a, dtype=float).ctypes.data_as(ctypes.POINTER(ctypes.c_double))

        def iptr(a):
            return a.ctypes.data_as(ctypes.POINTER(ctypes.c_int))

        vectors = [np.array(s.plant.vector()), np.array(s.controller.vector()), s.gains_vector(), s.x0]
        effects = SimEffects(**{k: float(v) for k, v in asdict(s.effects).items()})
        start = time.perf_counter()
        status = self.lib.lib.tri_sim_run(*map(ptr, vectors[:3]), s.law, ptr(vectors[3]), ptr(refs),
                                          len(sines), ptr(sines), len(steps), ptr(steps), len(forces), ptr(forces),
                                          ctypes.byref(effects), ptr(noise), n, s.plant_substeps, s.dt,
                                          COMMAND["eta_d"].start, summary_from, ptr(x_log), ptr(cmd_log),
                                          ptr(tau_log), ptr(servo_log), iptr(status_log), iptr(sat_log), ptr(summary),
                                          ctypes.byref(flown))
        self.c_seconds += time.perf_counter() - start
        k = flown.value
        return Run(s.times()[:k], x_log[:k + 1], cmd_log[:k], refs[:k], tau_log[:k], status_log[:k].astype(int), n,
                   int(status), sat_log[:k].astype(int), servo_log[:k], Summary(*summary) if k else None)
