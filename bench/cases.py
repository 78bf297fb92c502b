"""The inputs `tririse bench` times each function on: one valid draw per model function, and
tri_controller_step and tri_allocate on the paper's flight, once unsaturated and once per path of the
saturating allocation; and the rows of the results for the step and allocation cases."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tririse.airframes.tricopter.tables import SATURATION
from tririse.airframes.tricopter.vehicle import Vehicle
from tririse.core.layout import STATE
from tririse.toolchain.tools import run_tool
from tririse.verify.checks.equivalence import Sampler
from tririse.verify.oracle import model as oracle
from tririse.verify.oracle.controller import OK, Controller, envelope_limits


def function_inputs(vehicle: Vehicle, specs) -> dict[str, list[np.ndarray]]:
    """One fixed, valid input vector per input of each spec.  The controller's are the first random
    draw on which the numpy reference completes its step (a lift v_z + g > 0, |theta| < 85 deg),
    so that it is timed on the computation the C does and not on an early error return."""
    s = Sampler(vehicle, 1)
    p = np.array(vehicle.vector())
    f, delta = s.thrusts(), s.delta()
    for _ in range(1000):
        gains, y, r = s.gains(), s.measurement(), s.reference()
        if Controller(p, gains).step(y, r, 1e-3)["status"] == OK:
            break
    else:
        raise RuntimeError("no controller input of 1000 random draws on which the numpy reference completes")
    values = {
        "rotation": [s.eta()], "mass_matrix": [s.eta()], "coriolis": [s.eta(), s.rates()],
        "wrench": [f, np.array([delta])], "wrench_inverse": [oracle.wrench(p, f, delta)],
        "dynamics": [s.state(), f, np.array([delta]), s.tau_d()],
        # a later step: the observer running (observer_start = 0), the previous command's thrust and side force
        "controller_update": [gains, y, r, ref_allocation(p), np.array(envelope_limits(p, gains)), np.array([0.1]),
                              np.array([4.9]), np.array([0.01, -0.02, 0.03]), y[3:6] - 1e-3,
                              np.array([0.05, -0.02, 0.1]), np.array([0.0]), np.array([0.0]), np.array([1e-3])],
    }
    return {spec.name: values[spec.name] for spec in specs}


def ref_allocation(p) -> np.ndarray:
    """A^-1 row-major from the reference's allocation solve: column j solves A x = e_j."""
    return np.column_stack([oracle.allocation_solve(p, e) for e in np.eye(4)]).ravel()


@dataclass(frozen=True)
class StepCase:
    """A tri_controller_step benchmarked from the controller after one step of the paper's state: the
    measurement moved by ``edit`` (state index -> offset), and the saturation bits it must give, which
    select the allocation's path."""

    name: str
    doc: str
    edit: tuple[tuple[int, float], ...]
    bits: tuple[str, ...]

    def measurement(self, y) -> np.ndarray:
        y = np.array(y, float)
        for i, dy in self.edit:
            y[i] += dy
        return y


_OMEGA = STATE["omega_body"].start
#: The steps measured: unsaturated, and one for each path of the saturating allocation.  The saturated
#: ones differ from it in body rates only, so that the trigonometry of the attitude takes the same path
#: in libm and the ratios are the allocation's.
STEP_CASES = (
    StepCase("controller_step", "unsaturated", (), ()),
    StepCase("controller_step_yaw", "saturated: yaw beyond the servo's slew (thrust met, yaw on the line)",
             ((_OMEGA + 2, 2.0),), ("SAT_SERVO", "SAT_YAW")),
    StepCase("controller_step_thrust", "saturated: pitch that takes the thrust (a corner of the bounds)",
             ((_OMEGA + 1, 30.0),), ("SAT_MOTOR", "SAT_SERVO", "SAT_THRUST", "SAT_YAW")),
    StepCase("controller_step_pitch", "saturated: more pitch than the motors give (pitch at its most)",
             ((_OMEGA + 1, 60.0),), ("SAT_MOTOR", "SAT_SERVO", "SAT_THRUST", "SAT_ROLL_PITCH", "SAT_YAW")),
)


@dataclass(frozen=True)
class AllocateCase:
    """A tri_allocate benchmarked on the file's vehicle: a demand ``wrench`` = (T, tau_phi, tau_theta,
    tau_psi) [N, N m] over the servo window [lo, hi] [rad] (None: the vehicle's whole travel,
    +-delta_max), and the saturation bits it must give.  The
    demands are of verify/checks/allocation_check.py's random infeasible ones, one per path of the allocation
    (found by counting the paths in a copy of the C)."""

    name: str
    doc: str
    wrench: tuple[float, float, float, float]
    window: tuple[float, float] | None
    bits: tuple[str, ...]


#: tri_allocate on the exact inverse, and on each path of the saturating allocation, from the cheapest.
ALLOCATE_CASES = (
    AllocateCase("allocate", "the exact inverse (the demand fits)", (4.9, 0.0, 0.05, 0.01), None, ()),
    AllocateCase("allocate_pinned", "pitch at its most (one tail thrust left)",
                 (8.431348469314761, 0.303349549089594, -0.42089097871860126, -3.5655359892523115e-05),
                 (-0.3647346437276718, -0.31128009020569064),
                 ("SAT_MOTOR", "SAT_SERVO", "SAT_THRUST", "SAT_ROLL_PITCH", "SAT_YAW")),
    AllocateCase("allocate_line", "thrust met, yaw on the line",
                 (5.371485759666368, 0.3261697178777225, 0.4731419733558104, 0.24343108363867147),
                 (0.17057787676097502, 0.22410403280881186), ("SAT_SERVO", "SAT_YAW")),
    AllocateCase("allocate_least", "thrust below the least: a corner of the bounds, without the line",
                 (4.195966467523387, -0.05071718289433606, -0.46413344359286446, -0.49294034123257213),
                 (0.11788732929897144, 0.19038566286578457), ("SAT_MOTOR", "SAT_SERVO", "SAT_THRUST", "SAT_YAW")),
    AllocateCase("allocate_most", "thrust above the most: the line, then a corner of the bounds",
                 (11.657018067147568, 0.1883364897125763, -0.25646046809493506, 0.4939473108236435), None,
                 ("SAT_MOTOR", "SAT_SERVO", "SAT_THRUST", "SAT_YAW")),
    AllocateCase("allocate_candidates", "thrust above the most: the line, the corners, then the 18 candidates",
                 (11.517887922541027, -0.05550807148447664, 0.3245271215136531, -0.6429396162208331), None,
                 ("SAT_MOTOR", "SAT_THRUST", "SAT_YAW")),
)


def check_step_cases(exe: Path) -> None:
    """Each step and allocation case is the one it names: status OK and exactly its saturation bits."""
    out = run_tool([exe, "0", "1"]).stdout
    got = {line.split()[0]: line.split()[1:] for line in out.splitlines()}
    for c in (*STEP_CASES, *ALLOCATE_CASES):
        status, bits = int(got[f"c_{c.name}"][1]), int(got[f"c_{c.name}"][2])
        want = sum(SATURATION[b] for b in c.bits)
        if status != OK or bits != want:
            raise RuntimeError(f"bench: case {c.name} gave status {status}, saturation {bits}, not 0, {want}")


#: The columns of the alternatives, which the step's and the allocation's rows do not have.
_NOT_COMPARED = {"sympy_c_ns": None, "speedup_vs_sympy_c": None, "sympy_c_instructions_per_call": None,
                 "casadi_n_instructions": None, "casadi_operations": None, "symforce_ns": None,
                 "speedup_vs_symforce": None, "symforce_instructions_per_call": None, "symforce_total_ops": None}


def step_rows(c_ns: dict, ir: dict, numpy_ns: float) -> list[dict]:
    """One row per step case: ns and instructions per call without the restore's, and the case's
    instructions over the unsaturated step's."""
    def less_restore(table, name):
        if table.get(name) is None or table.get("c_controller_restore") is None:
            return None
        return table[name] - table["c_controller_restore"]

    unsaturated = less_restore(ir, "c_controller_step")
    rows = []
    for c in STEP_CASES:
        ns, count = less_restore(c_ns, f"c_{c.name}"), less_restore(ir, f"c_{c.name}")
        numpy = numpy_ns if not c.bits else None
        rows.append({"function": "tri_controller_step", "inputs": f"scenarios/paper.toml at t = 50 s, {c.doc}",
                     "case": c.name, "saturation": list(c.bits),
                     "generated_ns": ns, "numpy_ns": numpy, "speedup_vs_numpy": numpy / ns if numpy else None,
                     "generated_instructions_per_call": count,
                     "over_unsaturated": count / unsaturated if count is not None and unsaturated else None,
                     **_NOT_COMPARED})
    return rows


def allocate_rows(c_ns: dict, ir: dict) -> list[dict]:
    """One row per allocation case: ns and instructions per call, and the instructions more than the
    line's path (the path of the yaw step case), which a step on the case's path adds to that step."""
    line = ir.get("c_allocate_line")
    rows = []
    for c in ALLOCATE_CASES:
        count = ir.get(f"c_{c.name}")
        rows.append({"function": "tri_allocate", "inputs": f"airframes/tricopter/paper.toml, {c.doc}", "case": c.name,
                     "saturation": list(c.bits), "generated_ns": c_ns[f"c_{c.name}"],
                     "generated_instructions_per_call": count,
                     "over_line_instructions": count - line if count is not None and line is not None else None,
                     "numpy_ns": None, "speedup_vs_numpy": None, **_NOT_COMPARED})
    return rows


def step_inputs(generated_dir: Path) -> dict[str, np.ndarray]:
    """tri_controller_step's inputs at t = 50 s of scenarios/paper.toml's closed loop (C in the
    loop): parameters, gains, measurement and reference, as a flight computer would see them."""
    from tririse.core.paths import PAPER_SCENARIO
    from tririse.sim.closed_loop import Harness
    from tririse.sim.scenario import load_scenario

    s = load_scenario(PAPER_SCENARIO)
    run = Harness(generated_dir).run(s)
    k = int(50.0 / s.dt)
    return {"p": np.array(s.controller.vector()), "gains": s.gains_vector(), "y": run.x[k], "r": run.reference[k]}
