"""Closed-loop runs of a scenario: the generated C controller and plant (sim/sim_harness.c).

The controller measures the plant state every dt, its (f, delta) is held over ``plant_substeps``
classical RK4 steps, and the disturbance is sampled at the RK4 stage times
(verify.checks.closed_loop_check runs the same schedule in numpy, to check this one against).
"""
from __future__ import annotations

import ctypes
import tempfile
import time
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import numpy as np

from tririse.airframes.tricopter.tables import COMMAND_FIELDS
from tririse.core.layout import N_STATE, layout_size, layout_slices
from tririse.toolchain.build import compile_object
from tririse.toolchain.cstruct import Member, from_dataclass, header, structure
from tririse.toolchain.library import Library, header_enum, public_functions

from .disturbances import HARNESS, Force, Sine, Step
from .effects import Effects
from .scenario import Scenario

SIM_CONTROLLER = Path(__file__).with_name("sim_controller.c")
COMMAND = layout_slices(COMMAND_FIELDS)
N_COMMAND = layout_size(COMMAND_FIELDS)


@dataclass(frozen=True)
class Summary:
    """What sim_harness.c keeps of a run as it flies (struct sim_summary): the largest true attitude
    error from ``summary_from`` on [rad], the sum of |xi - xi_d|^2 over the steps [m^2], and whether
    every command was finite."""

    attitude: float
    position: float
    finite: float


# The ABI of tri_sim_run (sim_harness.c), one table each: rendered into sim_abi.h for the C, and the
# ctypes Structures that run() fills by member name.
SimSine = from_dataclass(Sine, "sim_sine")
SimStep = from_dataclass(Step, "sim_step")
SimForce = from_dataclass(Force, "sim_force")
SimEffects = from_dataclass(Effects, "sim_effects")
SimSummary = from_dataclass(Summary, "sim_summary")
_D = ctypes.POINTER(ctypes.c_double)
SimRun = structure("sim_run", "What tri_sim_run flies.", (
    Member("plant", _D, "the plant's tri_params, TRI_N_PARAMS entries", const=True),
    Member("ctrl_params", _D, "the tri_params the controller is given, TRI_N_PARAMS entries", const=True),
    Member("gains", _D, "tri_gains, TRI_N_GAINS entries", const=True),
    Member("law", ctypes.c_int, "enum tri_law"),
    Member("x0", _D, "the initial state, TRI_NX entries", const=True),
    Member("ref", _D, "n_steps rows of TRI_N_REFERENCE", const=True),
    Member("n_sines", ctypes.c_int, "at most MAX_SINES"),
    Member("sines", ctypes.POINTER(SimSine), "torque sines [N m, Hz, rad]", const=True),
    Member("n_dsteps", ctypes.c_int),
    Member("dsteps", ctypes.POINTER(SimStep), "torque steps [N m, s]", const=True),
    Member("n_forces", ctypes.c_int),
    Member("forces", ctypes.POINTER(SimForce), "force disturbances in {I} [N, s, Hz, rad]", const=True),
    Member("effects", SimEffects, "the plant's departures from the paper's ideal vehicle, each 0 for none"),
    Member("noise", _D, "n_steps rows of TRI_NX added to the measured state, or NULL for none", const=True),
    Member("turbulence", _D, "2 n_steps n_sub + 1 rows of 3: a force in {I} [N] at every RK4 stage time, or NULL "
           "for none", const=True),
    Member("n_steps", ctypes.c_long, "controller steps"),
    Member("n_sub", ctypes.c_int, "RK4 steps per controller step"),
    Member("dt", ctypes.c_double, "[s] the controller's period"),
    Member("t_from", ctypes.c_double, "[s] summary.attitude covers the steps from this time on")))
SimLogs = structure("sim_logs", "What tri_sim_run writes: the logs (allocated by the caller) and the summary.", (
    Member("x", _D, "n_steps + 1 rows of TRI_NX"),
    Member("cmd", _D, "n_steps rows of TRI_N_COMMAND, the tri_command members in order"),
    Member("tau", _D, "n_steps rows of 3: tau_d [N m] at each controller sample time"),
    Member("servo", _D, "n_steps: the servo's angle [rad] at the end of each step"),
    Member("status", ctypes.POINTER(ctypes.c_int), "n_steps: enum tri_status of each step"),
    Member("saturation", ctypes.POINTER(ctypes.c_int), "n_steps: enum tri_saturation bits of each step"),
    Member("summary", SimSummary, "of the steps flown"),
    Member("flown", ctypes.c_long, "the steps flown")))
ABI_HEADER = header("sim_abi.h", "sim/closed_loop.py", (SimSine, SimStep, SimForce, SimEffects, SimSummary, SimRun,
                                                         SimLogs))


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
    summary: Summary | None = None  # sim_harness.c's, of the steps flown (None from the numpy loop)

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

    def largest_difference(self, other: Run) -> float:
        """max |self - other| / (1 + |other|) over every state, command and servo sample (compared with AGREEMENT;
        the equivalence checks' measure: absolute for small values, relative for large ones such as a u of 140
        rad/s^2); inf when the runs did not fly the same steps or their statuses or saturation bits differ."""
        if (self.x.shape != other.x.shape or not np.array_equal(self.statuses, other.statuses)
                or not np.array_equal(self.saturation, other.saturation)):
            return float("inf")
        return max(float(np.max(np.abs(a - b) / (1.0 + np.abs(b)))) for a, b in
                   ((self.x, other.x), (self.command, other.command), (self.servo, other.servo)))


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
        (Path(self._tmp.name) / "sim_abi.h").write_text(ABI_HEADER, encoding="utf-8")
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
        self.lib = Library(generated_dir, opt=opt, sources=sources, prebuilt=prebuilt, include=(self._tmp.name,))
        self.c_seconds = 0.0  # wall time spent in tri_sim_run (the C closed loop alone), for benchmarks
        fn = self.lib.lib.tri_sim_run
        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.POINTER(SimRun), ctypes.POINTER(SimLogs)]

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
        noise = s.noise.samples(n, s.dt)
        x_log, cmd_log, tau_log, servo_log, status_log, sat_log = self._log_arrays(n)

        def array(cls, items):
            return (cls * len(items))(*(cls(**asdict(d)) for d in items))

        def ptr(a):  # of an array that lives until the run returns (in ``inputs`` or the logs)
            return None if a is None else a.ctypes.data_as(_D)

        def iptr(a):
            return a.ctypes.data_as(ctypes.POINTER(ctypes.c_int))

        flat = {"plant": s.plant.vector(), "ctrl_params": s.controller.vector(), "gains": s.gains_vector(),
                "x0": s.x0, "ref": refs, "noise": noise, "turbulence": s.turbulence_samples()}
        inputs = {k: None if v is None else np.ascontiguousarray(v, dtype=float) for k, v in flat.items()}
        sines, dsteps, forces = array(SimSine, s.sines), array(SimStep, s.steps), array(SimForce, s.forces)
        run = SimRun(**{k: ptr(v) for k, v in inputs.items()}, law=s.law, n_sines=len(sines), sines=sines,
                     n_dsteps=len(dsteps), dsteps=dsteps, n_forces=len(forces), forces=forces,
                     effects=SimEffects(**asdict(s.effects)), n_steps=n, n_sub=s.plant_substeps, dt=s.dt,
                     t_from=summary_from)
        logs = SimLogs(x=ptr(x_log), cmd=ptr(cmd_log), tau=ptr(tau_log), servo=ptr(servo_log), status=iptr(status_log),
                       saturation=iptr(sat_log))
        start = time.perf_counter()
        status = self.lib.lib.tri_sim_run(ctypes.byref(run), ctypes.byref(logs))
        self.c_seconds += time.perf_counter() - start
        k = logs.flown
        summary = Summary(**{f.name: getattr(logs.summary, f.name) for f in fields(Summary)}) if k else None
        return Run(s.times()[:k], x_log[:k + 1], cmd_log[:k], refs[:k], tau_log[:k], status_log[:k].astype(int), n,
                   int(status), sat_log[:k].astype(int), servo_log[:k], summary)


class FlatController:
    """The controller through sim_controller.c's flat double interface, built in double or float: what the
    bad-input tests drive (every field of every struct as one flat vector)."""

    def __init__(self, generated_dir, precision):
        self.harness = Harness(generated_dir, controller=precision)
        self.status = header_enum(generated_dir, "tri_status")
        lib = self.harness.lib.lib
        D = ctypes.POINTER(ctypes.c_double)
        lib.sim_controller_init.argtypes = [D, D, ctypes.c_int]
        lib.sim_controller_step.argtypes = [D, D, ctypes.c_double, D, ctypes.POINTER(ctypes.c_int)]
        self.lib = lib

    @staticmethod
    def _p(a):
        return np.ascontiguousarray(a, dtype=float).ctypes.data_as(ctypes.POINTER(ctypes.c_double))

    def init(self, params, gains, law=0):
        return self.lib.sim_controller_init(self._p(params), self._p(gains), law)

    def step(self, y, r, dt):
        status, out, _ = self.step_saturation(y, r, dt)
        return status, out

    def step_saturation(self, y, r, dt):
        """The step's status, its command as a flat vector and its TRI_SAT_* bits."""
        out, saturation = np.zeros(N_COMMAND), ctypes.c_int(0)
        status = self.lib.sim_controller_step(self._p(y), self._p(r), float(dt), self._p(out), ctypes.byref(saturation))
        return status, out, saturation.value
