"""The readable record of the derivation: every derived expression as LaTeX, numbered like
the paper.  ``codegen`` renders it into generated/derivation.md together with the errata table."""
from __future__ import annotations

import sympy as sp

from . import allocation, attitude_loop, dynamics, envelope, observer, position_loop, rotations
from . import symbols as sym


def _tex(expr) -> str:
    return sp.latex(expr, mat_delim="[", mat_str="matrix")


def sections() -> list[dict]:
    """[{eq, title, latex, note}] in the paper's order: the model (1)–(13), then the controller (22)–(39), (15)."""
    return _model_sections() + _controller_sections()


def _model_sections() -> list[dict]:
    """Rotations, dynamics and the rotor wrench, (1)–(13)."""
    f, delta = allocation.wrench_inverse()
    force, _ = allocation.force_torque_body()
    C = dynamics.coriolis_matrix()
    return [
        {"eq": "(1)", "title": "Rotation matrix, body to inertial",
         "latex": r"R(\eta) = R_z(\psi)R_y(\theta)R_x(\phi) = " + _tex(rotations.R_inertial_body()),
         "note": "Composed from elementary rotations."},
        {"eq": "(1)", "title": "Translational dynamics with the rotor force vector",
         "latex": r"\ddot\xi = \frac{1}{m} R(\eta) F_B - g e_3,\quad F_B = " + _tex(force),
         "note": "F_B includes the tail rotor's side force; gravity acts along −z_I."},
        {"eq": "(3)", "title": "Rotor wrench from the geometry",
         "latex": r"\begin{bmatrix}T\\ \tau\end{bmatrix} = " + _tex(allocation.wrench()),
         "note": "μᵢ = k fᵢ, spins (+1, +1, −1) about the thrust axes."},
        {"eq": "(3)⁻¹", "title": "Exact inverse allocation",
         "latex": r"f_1 = " + _tex(f[0]) + r",\quad f_2 = " + _tex(f[1]) + r",\quad f_3 = "
                  + _tex(f[2]) + r",\quad \delta = " + _tex(delta),
         "note": "Without Assumption 3: the wrench is linear in (f₁, f₂, f₃ cos δ, f₃ sin δ)."},
        {"eq": "(7)", "title": "Simplified wrench (Assumption 3: sin δ = 0)",
         "latex": _tex(allocation.wrench_simplified()),
         "note": "Kept as a named variant; it has rank 3 and cannot be inverted."},
        {"eq": "(10)", "title": r"Ψ(η), with Ω = Ψ η̇",
         "latex": r"\Psi = " + _tex(rotations.Psi()), "note": "From Rᵀ Ṙ = S(Ω)."},
        {"eq": "(9)", "title": "Φ(η) = Ψ⁻¹", "latex": r"\Phi = " + _tex(rotations.Phi()),
         "note": "Singular at θ = ±π/2."},
        {"eq": "(12)", "title": "M(η) = ΨᵀJΨ", "latex": r"M = " + _tex(dynamics.mass_matrix()),
         "note": "Coefficient of η̈ after substituting (8) into (1)."},
        {"eq": "(13)", "title": "C(η, η̇), derived",
         "latex": r"C = \Psi^T J \dot\Psi + \Psi^T S(\Psi\dot\eta) J \Psi,\quad C\dot\eta = "
                  + _tex((C * sym.eta_dot).applyfunc(sp.factor_terms)),
         "note": "Equal to the Euler–Lagrange Coriolis vector; η̇ᵀ(Ṁ − 2C)η̇ = 0."},
    ]


def _controller_sections() -> list[dict]:
    """The position loop with its envelope and observer, the attitude loop and the torque map, (22)–(39), (15)."""
    T, phi_d, theta_d = position_loop.thrust_and_attitude()
    return [
        {"eq": "(22)", "title": "Virtual control",
         "latex": r"v = " + _tex(position_loop.virtual_control()), "note": ""},
        {"eq": "(24)", "title": "Thrust and reference attitude",
         "latex": r"T = " + _tex(T) + r",\quad \phi_d = " + _tex(phi_d) + r",\quad \theta_d = " + _tex(theta_d),
         "note": "φ_d = arctan(a/ρ) equals the printed arcsin; θ_d is the printed arctan; "
                 "both hold while v_z + g > 0."},
        {"eq": "(29)", "title": "Outer loop", "latex": r"v = " + _tex(position_loop.outer_loop()),
         "note": "K_ξ is a run-time 3×6 gain (row-major in tri_gains); d̂ is the disturbance observer's (0 when off)."},
        {"eq": "(24), envelope", "title": "Thrust and tilt envelope (not in the paper)",
         "latex": r"c_e = " + _tex(envelope.vertical(sym.v_ctrl[2] + sym.g)) + r",\quad (a_e, b_e) = "
                  + _tex(envelope.horizontal_scale(*position_loop.STAGE[0:2], envelope.PROJECTED[2],
                                                   envelope.BUDGET[0]))
                  + r"\,(a, b),\quad t_e = " + _tex(envelope.reserved_tan(envelope.PROJECTED[2])),
         "note": "Applied to (a, b, c) of (24) before the arctangents when tri_gains.envelope = 1; "
                 "its rates are sympy's chain rule of these pieces (derive/envelope.py)."},
        {"eq": "(24), side force", "title": "The tail's side force inverted (not in the paper)",
         "latex": r"\phi_d = \arctan\frac{a_e}{\rho} - \gamma,\quad T = |F| \cos\gamma,\quad \sin\gamma = "
                  + _tex(envelope.side_force_sine(sp.Symbol("|F|", positive=True))),
         "note": "With tri_gains.tail_side_force = 1 the rotors' force R(η_d)(0, −b₃, T), b₃ = f₃ sin δ of the "
                 "previous command, is the demand m(v + g e₃): R(ψ, θ, φ − γ)R_x(γ) = R(ψ, θ, φ). The envelope bounds "
                 "the force's tilt by tilt_max − γ_b, γ_b = asin(|b₃|/(m c_e)) ≥ |γ|, so the thrust axis tilts at most "
                 "tilt_max. The b₃ inverted is the observer's, which follows the allocation's at ω_o, its rate in η̇_d "
                 "(with the observer off the previous command's, held: rate 0)."},
        {"eq": "(1), observer", "title": "Observer: the state the outer loop flies on (not in the paper)",
         "latex": r"z_k = " + _tex(observer.velocity_estimate())
                  + r",\quad \dot z = " + _tex(observer.velocity_rate())
                  + r",\quad \dot{\hat p} = " + _tex(observer.position_rate())
                  + r",\quad \hat d_{k+1} = " + _tex(observer.observer_update()[1]),
         "note": "l_z = ω_o, l_d = ω_o²/3, innovations low-passed at 3ω_o, l_p = ω_o: velocity and disturbance errors "
                 "have a triple pole at −ω_o; (29) flies on (p̂, z, d̂), so η̇_d is the derivative of the commanded η_d "
                 "(derive/observer.py)."},
        {"eq": "d(24)/dt", "title": "Reference attitude rates",
         "latex": r"\dot v = " + _tex(position_loop.virtual_control_rate()) + r",\quad \hat{\ddot\xi} = "
                  + _tex(position_loop.acceleration_estimate()),
         "note": "η̇_d is the chain rule of (24) in (v, ψ_d), derived by sympy; the unmeasured ξ̈ in v̇ is "
                 "the model acceleration at the measured attitude, with the previous command's side force."},
        {"eq": "(18), (30)", "title": "Attitude error and filtered error",
         "latex": r"e_\eta = " + _tex(attitude_loop.attitude_error())
                  + r",\quad s_\eta = \Phi(\eta)\Omega - \dot\eta_d + \alpha_\eta e_\eta",
         "note": "Yaw error wrapped to [−π, π) with one floor."},
        {"eq": "(39)", "title": "RISE law, integrated",
         "latex": r"u = " + _tex(attitude_loop.rise_law()[0]) + r",\quad \dot w = " + _tex(attitude_loop.rise_law()[1]),
         "note": "w = (k_s + 1)s(0) − ν with ν the integral of (39)'s sign terms; forward Euler; "
                 "w = (k_s + 1)s at the first step, so u(0) = 0. The PD baseline is u = −(k_s + 1)s."},
        {"eq": "(15)", "title": "Feedback-linearising torque",
         "latex": r"\tau = J(\Psi u + \dot\Psi\dot\eta) + \Omega \times J\Omega = J\Psi u + \Phi^T C \dot\eta",
         "note": "Then (T, τ) → (f₁, f₂, f₃, δ) by the exact inverse allocation."},
    ]
