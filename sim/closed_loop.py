"""Closed-loop runs of a scenario: the generated C controller and plant (sim/sim_harness.c).

The controller measures the plant state every dt, its (f, delta) is held over ``plant_substeps``
classical RK4 steps, and the disturbance is sampled at the RK4 stage times
(verify.checks.closed_loop runs the same schedule in numpy, to check this one against).
"""
from __future__ import annotations

import ctypes
import tempfile
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import numpy as np

from tririse.core.layout import COMMAND_FIELDS, N_STATE, layout_size, layout_slices

from tririse.verify.bindings.clib import Library, compile_object, header_struct, public_functions

from .scenario import Effects, Scenario

HARNESS = Path(__file__).with_name("sim_harness.c")
SIM_CONTROLLER = Path(__file__).with_name("sim_controller.c")
COMMAND = layout_slices(COMMAND_FIELDS)
N_COMMAND = layout_size(COMMAND_FIELDS)
#: struct sim_effects as sim_harness.c declares it; its members are the fields of scenario.Effects.
SimEffects = header_struct(HARNESS.read_text(encoding="utf-8"), "sim_effects", {"double": ctypes.c_double})
if {f for f, _ in SimEffects._fields_} != {f.name for f in fields(Effects)}:
    raise RuntimeError("struct sim_effects (sim_harness.c) and sim.scenario.Effects name different members")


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
    renamed tri_f_* by the preprocessor) while the plant stays double."""

    def __init__(self, generated_dir: Path, opt: str = "-O2", controller: str = "double"):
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
        self.lib = Library(generated_dir, opt=opt, sources=sources)
        D, I = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int)
        fn = self.lib.lib.tri_sim_run
        fn.restype = ctypes.c_int
        fn.argtypes = [D, D, D, ctypes.c_int, D, D, ctypes.c_int, D, ctypes.c_int, D, ctypes.c_int, D,
                       ctypes.POINTER(SimEffects), D, ctypes.c_long, ctypes.c_int, ctypes.c_double, D, D, D, D, I, I,
                       ctypes.POINTER(ctypes.c_long)]

    def run(self, s: Scenario) -> Run:
        n = s.n_steps
        refs = np.ascontiguousarray(s.reference_samples())
        sines = np.array([[d.axis, d.amplitude, d.frequency, d.phase] for d in s.sines]).reshape(-1, 4)
        steps = np.array([[d.axis, d.amplitude, d.at] for d in s.steps]).reshape(-1, 3)
        forces = np.array([d.row() for d in s.forces]).reshape(-1, 7)
        noise = s.noise.samples(n, s.dt)
        x_log, cmd_log, tau_log = np.zeros((n + 1, N_STATE)), np.zeros((n, N_COMMAND)), np.zeros((n, 3))
        servo_log, status_log, sat_log = np.zeros(n), np.zeros(n, dtype=np.intc), np.zeros(n, dtype=np.intc)
        flown = ctypes.c_long(0)

        def ptr(a):
            if a is None:
                return None
            return np.ascontiguousarray(a, dtype=float).ctypes.data_as(ctypes.POINTER(ctypes.c_double))

        def iptr(a):
            return a.ctypes.data_as(ctypes.POINTER(ctypes.c_int))

        vectors = [np.array(s.plant.vector()), np.array(s.controller.vector()), s.gains_vector(), s.x0]
        effects = SimEffects(**{k: float(v) for k, v in asdict(s.effects).items()})
        noise_arr = None if noise is None else np.ascontiguousarray(noise)
        status = self.lib.lib.tri_sim_run(*map(ptr, vectors[:3]), s.law, ptr(vectors[3]), ptr(refs),
                                          len(sines), ptr(sines), len(steps), ptr(steps), len(forces), ptr(forces),
                                          ctypes.byref(effects), ptr(noise_arr), n, s.plant_substeps, s.dt,
                                          ptr(x_log), ptr(cmd_log), ptr(tau_log), ptr(servo_log), iptr(status_log),
                                          iptr(sat_log), ctypes.byref(flown))
        k = flown.value
        return Run(s.times()[:k], x_log[:k + 1], cmd_log[:k], refs[:k], tau_log[:k], status_log[:k].astype(int), n,
                   int(status), sat_log[:k].astype(int), servo_log[:k])
