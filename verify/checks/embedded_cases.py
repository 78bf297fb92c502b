"""The inputs of the processor-in-the-loop program, float-rounded, and what the double reference says
of them: model inputs as tririse verify draws them, a controller run, and the cost measurement's inputs
(tri_allocate's demands and windows, the step's sampled states and a stretch of the closed loop);
rendered from verify/pil/pil_cases.in.h into the build's pil_cases.h."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tririse.airframes.tricopter.tables import COMMAND_FIELDS, GAIN_FIELDS, PARAM_FIELDS, REFERENCE_FIELDS
from tririse.airframes.tricopter.vehicle import Vehicle
from tririse.codegen.outputs import render
from tririse.core.layout import STATE_FIELDS
from tririse.sim.scenario import Scenario
from tririse.verify.checks.embedded_build import PIL_DIR
from tririse.verify.checks.equivalence import Sampler
from tririse.verify.oracle import model as oracle
from tririse.verify.oracle.controller import Controller

#: The step's controllers in the cost measurement, in pil_main.c's order (rendered as COST_<NAME>):
#: the scenario's law and the paper's (the one law that can refuse a thrust), each having flown a few
#: steps; the scenario's with servo_lag = 30 ms; and three that init refused.
CONTROLLERS = ("scenario", "paper", "servo_lag", "params_refused", "gains_refused", "law_refused")


def _f32(x) -> np.ndarray:
    """Rounded to float, back in double: the value the target actually sees."""
    return np.asarray(x, np.float32).astype(np.float64)


def _lit(x: float) -> str:
    x = float(np.float32(x))
    if not np.isfinite(x):
        return "NAN" if np.isnan(x) else ("INFINITY" if x > 0 else "-INFINITY")  # <math.h>, pil_cases.in.h
    return x.hex() + "f"


def _init(fields, vector) -> str:
    """C99 designated initializer of a layout struct."""
    parts, i = [], 0
    for f in fields:
        vals = [_lit(v) for v in vector[i:i + f.size]]
        parts.append(f".{f.name} = " + (vals[0] if f.size == 1 else "{" + ", ".join(vals) + "}"))
        i += f.size
    return "{" + ", ".join(parts) + "}"


def _array(name: str, rows, width: int | None) -> str:
    if width is None:
        return f"static const tri_real {name}[{len(rows)}] = {{{', '.join(_lit(v) for v in rows)}}};"
    body = ",\n  ".join("{" + ", ".join(_lit(v) for v in row) + "}" for row in rows)
    return f"static const tri_real {name}[{len(rows)}][{width}] = {{\n  {body}}};"


@dataclass
class Cases:
    """Inputs of the PIL program, float-rounded, and what the double reference says of them; and the
    inputs of its cost measurement (tri_allocate's demands and windows, the step's states)."""

    model: dict[str, np.ndarray]
    params: np.ndarray
    gains: np.ndarray
    law: int
    y: np.ndarray
    r: np.ndarray
    dt: np.ndarray
    cost: dict[str, np.ndarray]

    def header(self) -> str:
        """pil_cases.h, from verify/pil/pil_cases.in.h."""
        m = self.model
        return render(PIL_DIR / "pil_cases.in.h",
                      model_params=[_init(PARAM_FIELDS, p) for p in m["p"]],
                      model_arrays=[_array(f"MODEL_{key.upper()}", m[key], width) for key, width in (
                          ("eta", 3), ("eta_dot", 3), ("f", 3), ("delta", None), ("w", 4), ("x", 12), ("tau_d", 3))],
                      params=_init(PARAM_FIELDS, self.params), gains=_init(GAIN_FIELDS, self.gains), law=self.law,
                      measurements=[_init(STATE_FIELDS, y) for y in self.y],
                      references=[_init(REFERENCE_FIELDS, r) for r in self.r],
                      dt=_array("CTRL_DT", self.dt, None), command_fields=COMMAND_FIELDS,
                      alloc_w=self.cost["alloc_w"],
                      alloc_arrays="\n".join([_array("ALLOC_W", self.cost["alloc_w"], 4),
                                              _array("ALLOC_LO", self.cost["alloc_lo"], None),
                                              _array("ALLOC_HI", self.cost["alloc_hi"], None)]),
                      step_y=[_init(STATE_FIELDS, y) for y in self.cost["step_y"]],
                      step_r=[_init(REFERENCE_FIELDS, r) for r in self.cost["step_r"]],
                      step_dt=_array("STEP_DT", self.cost["step_dt"], None),
                      step_law=[str(int(x)) for x in self.cost["step_law"]], controllers=CONTROLLERS,
                      flight_y=[_init(STATE_FIELDS, y) for y in self.cost["flight_y"]],
                      flight_r=[_init(REFERENCE_FIELDS, r) for r in self.cost["flight_r"]])

    def reference(self) -> dict[str, list[np.ndarray]]:
        """The double reference's outputs, in the order the PIL program prints them."""
        m, out = self.model, {}
        for i in range(len(m["p"])):
            p = m["p"][i]
            rows = {
                "tri_rotation": oracle.rotation(m["eta"][i]).ravel(),
                "tri_mass_matrix": oracle.mass_matrix(p, m["eta"][i]).ravel(),
                "tri_coriolis": oracle.coriolis(p, m["eta"][i], m["eta_dot"][i]).ravel(),
                "tri_wrench": oracle.wrench(p, m["f"][i], m["delta"][i]),
                "tri_wrench_inverse": np.append(*oracle.wrench_inverse(p, m["w"][i])),
                "tri_dynamics": oracle.dynamics(p, m["x"][i], m["f"][i], m["delta"][i], m["tau_d"][i]),
                "tri_rotor_forces": np.concatenate(oracle.force_torque(p, m["f"][i], m["delta"][i])),
                "tri_rigid_body": oracle.rigid_body(p, m["x"][i], m["f"][i], m["tau_d"][i]),
            }
            for k, v in rows.items():
                out.setdefault(k, []).append(np.asarray(v, float))
        ctl = Controller(self.params, self.gains, self.law)
        for y, r, dt in zip(self.y, self.r, self.dt, strict=True):
            cmd = ctl.step(y, r, dt)
            out.setdefault("tri_controller_step", []).append(
                np.concatenate([np.ravel(cmd[f.name]) for f in COMMAND_FIELDS]))
        return out


def make_cases(vehicle: Vehicle, scenario: Scenario, flight, n_model: int = 200, n_steps: int = 300,
               seed: int = 0) -> Cases:
    """Model inputs as tririse verify draws them; a controller run of n_steps with the scenario's
    parameters and gains on measurements scattered around its start and its reference; and the cost
    measurement's inputs (cost_inputs), with the first COST_FLIGHT steps of ``flight``, the scenario's
    closed loop (a sim.closed_loop.Run)."""
    s = Sampler(vehicle, seed)
    model = {"p": [], "eta": [], "eta_dot": [], "f": [], "delta": [], "w": [], "x": [], "tau_d": []}
    for _ in range(n_model):
        p, f, delta = s.params(), s.thrusts(), s.delta()
        model["p"].append(p)
        model["eta"].append(s.eta())
        model["eta_dot"].append(s.rates())
        model["f"].append(f)
        model["delta"].append(delta)
        model["w"].append(oracle.wrench(p, f, delta))
        model["x"].append(s.state())
        model["tau_d"].append(s.tau_d())
    model = {k: _f32(v) for k, v in model.items()}
    refs = scenario.reference_samples()[:n_steps]
    rng = np.random.default_rng(seed)
    y = scenario.x0 + rng.normal(0.0, 0.02, (n_steps, scenario.x0.size))
    return Cases(model, _f32(scenario.controller.vector()), _f32(scenario.gains_vector()), scenario.law,
                 _f32(y), _f32(refs), _f32(np.full(n_steps, scenario.dt)),
                 {k: _f32(v) if k != "step_law" else v for k, v in cost_inputs(scenario, s, rng, flight).items()})


#: The controller step's sampled states for the cost measurement: near the scenario's reference, far
#: from it (saturating), and tririse verify's random ones; besides them a case for each refusal.
COST_STEPS = 1200
#: Of the far states, how many the cost measurement flies again with servo_lag = 30 ms.
SERVO_AWARE_STEPS = 200
#: The steps of the scenario's closed loop the cost measurement replays in order (its typical steps).
COST_FLIGHT = 800
#: tri_allocate's demands for the cost measurement: verify/checks/allocation_check.py's infeasible ones and
#: feasible ones, half with a slew window.
COST_ALLOCATIONS = 300


def cost_inputs(scenario: Scenario, s: Sampler, rng: np.random.Generator, flight) -> dict[str, np.ndarray]:
    """Inputs of the cost measurement: demands and windows of tri_allocate; the step's sampled
    measurements, references, periods and controller (an index of CONTROLLERS); and the first
    COST_FLIGHT states and references of ``flight``, replayed in order."""
    from tririse.airframes.tricopter.tables import DT_MAX
    from tririse.core.layout import STATE
    from tririse.verify.checks import allocation_check

    p = np.array(scenario.controller.vector())
    f_max, delta_max = oracle.limits(p)[1:3]
    # the first batch of allocation_check.demands is the vehicle's own (scenario.controller, as CTRL_P)
    infeasible = allocation_check.demands(scenario.controller, COST_ALLOCATIONS // 2, 0)
    n_feasible = COST_ALLOCATIONS - len(infeasible)
    hover = oracle.wrench(p, np.full(3, 0.4 * f_max), 0.0)
    w = np.vstack([[case[1] for case in infeasible], hover + rng.normal(0.0, [0.5, 0.02, 0.02, 0.02], (n_feasible, 4))])
    lo = np.concatenate([[case[2] for case in infeasible], np.full(n_feasible, -delta_max)])
    hi = np.concatenate([[case[3] for case in infeasible], np.full(n_feasible, delta_max)])
    refs = scenario.reference_samples()
    ys, rs, dts = [], [], []
    eta, xi, xi_dot = STATE["eta"], STATE["xi"], STATE["xi_dot"]
    for i in range(COST_STEPS):
        kind = i % 3
        if kind == 2:
            y, r, dt = s.measurement(), s.reference(), rng.uniform(0.5e-3, 5e-3)
        else:
            r = refs[rng.integers(len(refs))]
            spread = (0.05, 0.05, np.radians(2.0), 0.1) if kind == 0 else (3.0, 3.0, np.radians(35.0), 3.0)
            y = np.concatenate([r[0:3], r[3:6], [0.0, 0.0, r[12]], np.zeros(3)])
            y += np.concatenate([rng.normal(0.0, spread[0], 3), rng.normal(0.0, spread[1], 3),
                                 rng.normal(0.0, spread[2], 3), rng.normal(0.0, spread[3], 3)])
            dt = scenario.dt
        ys.append(y), rs.append(r), dts.append(dt)
    at = CONTROLLERS.index
    laws = [at("scenario")] * len(ys)
    y0, r0 = ys[0], rs[0]
    entry = np.arange(y0.size)
    overflow = np.where(entry == xi.start + 2, 3e38, np.where(entry == xi_dot.start + 2, -3e38, y0))
    for law in (at("scenario"), at("paper")):  # every failure status: each refusal's path through the step
        for y_bad, r_bad, dt in (
                (y0, r0, 0.0), (y0, r0, 2 * DT_MAX),                                        # TRI_ERR_DT
                (np.where(np.arange(y0.size) == eta.start, np.nan, y0), r0, scenario.dt),   # TRI_ERR_MEASUREMENT
                (y0, np.where(np.arange(r0.size) == 0, np.inf, r0), scenario.dt),           # TRI_ERR_REFERENCE
                (np.where(np.arange(y0.size) == eta.start + 1, 1.55, y0), r0, scenario.dt),  # TRI_ERR_ATTITUDE
                (np.where(np.arange(y0.size) == xi.start + 2, 1e30, y0), r0, scenario.dt),  # a huge height error
                (overflow, r0, scenario.dt),                                                # TRI_ERR_NUMERIC
                (y0, np.where(np.arange(r0.size) == 8, -30.0, r0), scenario.dt),            # a dive faster than g
                (np.where(np.arange(y0.size) == xi_dot.start + 2, 40.0, y0), r0, scenario.dt)):
            ys.append(y_bad), rs.append(r_bad), dts.append(dt), laws.append(law)
    for refused in ("params_refused", "gains_refused", "law_refused"):
        ys.append(y0), rs.append(r0), dts.append(scenario.dt), laws.append(at(refused))
    far = [k for k in range(COST_STEPS) if k % 3 == 1][:SERVO_AWARE_STEPS]
    for k in far:  # the far states again with the servo-aware allocation on
        ys.append(ys[k]), rs.append(rs[k]), dts.append(dts[k]), laws.append(at("servo_lag"))
    return {"alloc_w": w, "alloc_lo": lo, "alloc_hi": hi, "step_y": np.array(ys), "step_r": np.array(rs),
            "step_dt": np.array(dts), "step_law": np.array(laws), "flight_y": flight.x[:COST_FLIGHT],
            "flight_r": flight.reference[:COST_FLIGHT]}
