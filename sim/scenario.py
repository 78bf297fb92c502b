"""Closed-loop scenarios (TOML): the Scenario, its loader, and the gain condition (44) it is checked against.

Schema (docs/scenarios.md).  Tables: [simulation], [plant], [controller], [gains], [initial],
[reference], and optional [[disturbance.sine]] / [[disturbance.step]] / [[disturbance.force]] arrays,
[actuators], [aerodynamics] and [sensors].  [plant] and [controller] are vehicle tables (the parameter files'
[vehicle] schema); either may name a parameter file with ``from`` (relative to the scenario) and override
any of its fields, so a model mismatch is one line.  Every error names the file, the table and the field.
Each table's loader lives beside this module: gains.py, references.py, disturbances.py, effects.py
(the checks of single values in fields.py).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from tririse.airframes.tricopter.tables import GAIN_FIELDS, LAW_NAMES, PAPER_OFF
from tririse.airframes.tricopter.vehicle import Vehicle, vehicle_from_table, vehicle_table
from tririse.core.files import MAX_FROM_CHAIN
from tririse.core.inputs import read_toml, short

from .disturbances import (
    AXES,
    Force,
    Sine,
    Step,
    Turbulence,
    disturbance,
    load_disturbances,
    load_forces,
    load_turbulence,
)
from .effects import Effects, Noise, load_effects, load_noise
from .fields import ScenarioError, get_table, number, resolved, vector
from .gains import load_gains
from .references import load_reference, reference_signal

LAWS = LAW_NAMES
#: A run's size is bounded, so that a typo cannot hang the simulator or exhaust memory: at most
#: MAX_STEPS controller steps (1,000 s at 1 kHz, about 0.5 GB of logged state and commands) and
#: MAX_RK4_STEPS plant steps in all.
MAX_STEPS = 1_000_000
MAX_RK4_STEPS = 10_000_000
#: [Hz] the controller rates simulated: below 1 Hz or above 100 kHz no tricopter is flown.
CONTROLLER_RATE_RANGE = (1.0, 100_000.0)


@dataclass(frozen=True)
class Scenario:
    name: str
    duration: float  # [s]
    controller_rate: float  # [Hz]
    plant_substeps: int
    log_rate: float  # [Hz] of the CSV
    plant: Vehicle
    controller: Vehicle
    law: int
    K_xi: np.ndarray  # (3, 6)
    alpha_eta: np.ndarray
    beta_eta: np.ndarray
    k_s: np.ndarray
    h_eta: np.ndarray
    extensions: dict  # tri_gains field -> np.ndarray, in the struct's units (EXTENSION_GAINS)
    x0: np.ndarray  # (12,) plant state
    reference: dict
    sines: tuple[Sine, ...]
    steps: tuple[Step, ...]
    forces: tuple[Force, ...] = ()
    effects: Effects = Effects()
    noise: Noise = Noise()
    turbulence: Turbulence | None = None

    @property
    def dt(self) -> float:
        return 1.0 / self.controller_rate

    @property
    def n_steps(self) -> int:
        return int(round(self.duration * self.controller_rate))

    def gains_vector(self) -> np.ndarray:
        """The gains in the order of derive.symbols.GAIN_FIELDS (struct tri_gains)."""
        parts = {"K_xi": self.K_xi.ravel(), "alpha_eta": self.alpha_eta, "beta_eta": self.beta_eta,
                 "k_s": self.k_s, "h_eta": self.h_eta, **self.extensions}
        return np.concatenate([parts[f.name] for f in GAIN_FIELDS])

    def with_law(self, law: int) -> Scenario:
        return replace(self, law=law)

    def flown_extensions(self) -> dict:
        """The extensions' gains as tri_controller_init keeps them: with law "paper", the entries of
        airframes.tricopter.tables.PAPER_OFF set to 0."""
        out = {k: np.array(v, float) for k, v in self.extensions.items()}
        if self.law == LAWS["paper"]:
            for name, i in PAPER_OFF:
                out[name][i] = 0.0
        return out

    def times(self) -> np.ndarray:
        """Controller sample times t_k = k dt [s], k = 0 .. n_steps - 1."""
        return np.arange(self.n_steps) * self.dt

    def reference_samples(self) -> np.ndarray:
        """(n_steps, N_REF): the reference at every controller step (REFERENCE_FIELDS order)."""
        return reference_signal(self.reference, self.times())

    def turbulence_samples(self) -> np.ndarray | None:
        """(2 n_steps n_sub + 1, 3): the turbulence force [N] in {I} at every RK4 stage time, or None."""
        if self.turbulence is None:
            return None
        return self.turbulence.samples(2 * self.n_steps * self.plant_substeps + 1, self.dt / self.plant_substeps / 2)

    def disturbance_samples(self) -> np.ndarray:
        """(2 n_steps n_sub + 1, 3): tau_d [N m] at every RK4 stage time (sim_harness.c)."""
        t = np.arange(2 * self.n_steps * self.plant_substeps + 1) * (self.dt / self.plant_substeps / 2)
        return disturbance(self.sines, self.steps, t)


def condition_44_bound(s: Scenario) -> np.ndarray:
    """Right-hand side of Eq. (44) per axis for the disturbance alone, near level flight
    (Psi = I, so T_d = J^-1 tau_d): ||T_d_dot||_inf + ||T_d_ddot||_inf / beta, bounded by sums
    of amplitudes over the sines.  The reference term -eta_d''' of N_d is left out (docs/scenarios.md);
    steps are not differentiable, outside Assumption 5, and are not counted."""
    J = np.array(s.plant.J)
    rate, accel = np.zeros(3), np.zeros(3)
    for d in s.sines:
        w = 2 * math.pi * d.frequency
        rate[d.axis] += d.amplitude * w / J[d.axis]
        accel[d.axis] += d.amplitude * w * w / J[d.axis]
    return rate + accel / s.beta_eta


def gain_warnings(s: Scenario) -> list[str]:
    """Eq. (44) checked for the scenario's disturbance: one line per axis whose h is not above the
    bound (a sufficient condition, so the run may still be fine; it is a warning, not an error)."""
    bound = condition_44_bound(s)
    return [f"[gains] h_eta[{i}] = {s.h_eta[i]:g} rad/s^3 does not exceed the {axis} bound {bound[i]:.3g} of Eq. (44) "
            "for this disturbance (sufficient condition, sim/scenario.py::condition_44_bound)"
            for i, axis in enumerate(AXES) if s.law != LAWS["pd"] and not s.h_eta[i] > bound[i]]


def _vehicle(path: Path, data: dict, key: str) -> Vehicle:
    where = f"{path} [{key}]"
    table = data.get(key)
    if not isinstance(table, dict):
        raise ScenarioError(f"{path}: missing table [{key}]")
    table = dict(table)
    base = {}
    if "from" in table:
        name = table.pop("from")
        if not isinstance(name, str):
            raise ScenarioError(f"{where}: field 'from' must be the path of a parameter file, got {short(name)}")
        source = resolved(where, path, name)
        try:
            base = vehicle_table(source, read_toml(source, ScenarioError), ScenarioError)
        except ScenarioError as exc:
            raise ScenarioError(f"{where}: field 'from': {exc}") from None
    return vehicle_from_table({**base, **table}, where=where)


#: Tables a scenario replaces whole when it inherits (the fields of a reference depend on its kind).
_REPLACED_TABLES = ("reference",)


class _ChainTooLong(ScenarioError):
    """A chain of ``from`` files longer than MAX_FROM_CHAIN: said once, for the first file."""


def _inherit(path: Path, data: dict, seen: tuple[Path, ...] = ()) -> dict:
    """The scenario's tables on top of those of the scenario its top-level ``from`` names (relative
    to it, itself perhaps inheriting, at most MAX_FROM_CHAIN files in all): each table field by field,
    [reference] and each array of [[disturbance.*]] whole.  The base's vehicle ``from`` paths stay
    relative to the base."""
    if "from" not in data:
        return data
    name = data["from"]
    if not isinstance(name, str):
        raise ScenarioError(f"{path}: field 'from' must be the path of the scenario it builds on, got {short(name)}")
    base_path = resolved(str(path), path, name)
    if base_path in seen or base_path == path.resolve():
        raise ScenarioError(f"{path}: field 'from' = {name!r} builds on itself through {base_path}")
    if len(seen) + 2 > MAX_FROM_CHAIN:
        raise _ChainTooLong(f"{seen[0] if seen else path}: field 'from': more than {MAX_FROM_CHAIN} scenario files "
                            f"build on each other (the {MAX_FROM_CHAIN}th is {path}), the most tririse follows")
    try:
        base = _inherit(base_path, read_toml(base_path, ScenarioError), (*seen, path.resolve()))
    except _ChainTooLong:
        raise
    except ScenarioError as exc:
        raise ScenarioError(f"{path}: field 'from': {exc}") from None
    merged = {}
    for key, table in base.items():
        if key in ("plant", "controller") and isinstance(table, dict) and isinstance(table.get("from"), str):
            table = {**table, "from": str((base_path.parent / table["from"]).resolve())}
        merged[key] = table
    for key, value in data.items():
        if key == "from":
            continue
        if isinstance(value, dict) and isinstance(merged.get(key), dict) and key not in _REPLACED_TABLES:
            value = {**merged[key], **value}
        merged[key] = value
    return merged


#: The tables of a scenario.
TABLES = ("simulation", "plant", "controller", "gains", "initial", "reference", "disturbance", "actuators",
          "aerodynamics", "sensors")


def load_scenario(path: Path | str) -> Scenario:
    """Read and validate a scenario file."""
    path = Path(path)
    data = _inherit(path, read_toml(path, ScenarioError))
    unknown = sorted(set(data) - set(TABLES))
    if unknown:
        raise ScenarioError(f"{path}: unknown table [{unknown[0]}] (expected {', '.join(sorted(TABLES))})")
    simulation = _simulation(path, data)
    gains = load_gains(path, data)
    x0 = _initial(path, data)
    # the fields allowed depend on the kind: load_reference checks them
    reference = load_reference(f"{path} [reference]", get_table(str(path), data, "reference", None))
    sines, steps = load_disturbances(path, data)
    plant, controller = _vehicle(path, data, "plant"), _vehicle(path, data, "controller")
    n_steps = round(simulation["duration"] * simulation["controller_rate"])
    return Scenario(name=path.stem, **simulation, plant=plant, controller=controller, **gains, x0=x0,
                    reference=reference, sines=sines, steps=steps, forces=load_forces(path, data),
                    effects=load_effects(path, data, n_steps),
                    noise=load_noise(path, data, simulation["controller_rate"]),
                    turbulence=load_turbulence(path, data))


def _simulation(path: Path, data: dict) -> dict:
    """[simulation] as the Scenario's fields duration, controller_rate, plant_substeps and log_rate,
    within the bounds of a run's size."""
    sim = get_table(str(path), data, "simulation",
                    ("duration_s", "controller_rate_hz", "plant_substeps", "log_rate_hz"))
    where = f"{path} [simulation]"
    duration = number(where, "duration_s", sim.get("duration_s"), positive=True)
    rate = number(where, "controller_rate_hz", sim.get("controller_rate_hz", 1000.0), positive=True)
    substeps = sim.get("plant_substeps", 2)
    if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
        raise ScenarioError(f"{where}: field 'plant_substeps' must be a positive integer, got {short(substeps)}")
    lo, hi = CONTROLLER_RATE_RANGE
    if not lo <= rate <= hi:
        raise ScenarioError(f"{where}: field 'controller_rate_hz' = {rate:g} must lie in [{lo:g}, {hi:g}] Hz")
    log_rate = number(where, "log_rate_hz", sim.get("log_rate_hz", 100.0), positive=True)
    if log_rate > rate:
        raise ScenarioError(f"{where}: field 'log_rate_hz' ({log_rate}) exceeds controller_rate_hz ({rate})")
    n_steps = round(duration * rate)  # finite: both are within the magnitudes number() allows
    if n_steps > MAX_STEPS:
        raise ScenarioError(f"{where}: fields 'duration_s' x 'controller_rate_hz' make {n_steps:.3g} controller steps; "
                            f"at most {MAX_STEPS:,} are simulated")
    if n_steps * substeps > MAX_RK4_STEPS:
        raise ScenarioError(f"{where}: field 'plant_substeps' = {short(substeps)} makes "
                            f"{float(min(n_steps * substeps, 10**300)):.3g} RK4 steps; "
                            f"at most {MAX_RK4_STEPS:,} are simulated")
    if n_steps < 1:
        raise ScenarioError(f"{where}: fields 'duration_s' x 'controller_rate_hz' make no controller step")
    return {"duration": duration, "controller_rate": rate, "plant_substeps": substeps, "log_rate": log_rate}


def _initial(path: Path, data: dict) -> np.ndarray:
    """[initial]: the plant's state x0 (12,), angles in rad."""
    init = get_table(str(path), data, "initial", ("xi_m", "xi_dot_m_s", "eta_deg", "omega_body_deg_s"))
    where = f"{path} [initial]"
    x0 = np.concatenate([vector(where, init, "xi_m", 3), vector(where, init, "xi_dot_m_s", 3, default=(0, 0, 0)),
                         np.radians(vector(where, init, "eta_deg", 3, default=(0, 0, 0))),
                         np.radians(vector(where, init, "omega_body_deg_s", 3, default=(0, 0, 0)))])
    if abs(x0[7]) >= math.pi / 2 * 0.99:
        raise ScenarioError(f"{where}: field 'eta_deg[1]' (pitch) must be inside +-89 deg, where Phi(eta) exists")
    return x0
