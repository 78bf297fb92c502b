/*
 * tricopter.hpp: generated — do not edit.
 * Generator: tririse 0.1.0 (codegen/generate.py); casadi 3.8.2, sympy 1.14.0.
 * Input hash: sha256:332d8dd71b6e59b48316ce55f7abb343d6bbe0ab4ee1bce17cedd509c7cf292c
 * Regenerate with `tririse generate`; `tririse check` fails when this file is stale.
 * SPDX-License-Identifier: MIT (the generated code may be embedded in any firmware)
 */
/*
 * Header-only C++ wrapper of tricopter.h: the C structs as classes with named accessors, the C enums as
 * scoped enums, and tri::Controller owning a tri_controller.  C++11 or later; every member is noexcept,
 * nothing allocates, throws or needs RTTI (it builds with -fno-exceptions -fno-rtti), and each call is the
 * C function's, so a step gives the C API's command bit for bit.  Include it instead of tricopter.h and
 * link tricopter.c compiled as C (the CMake target `tricopter`).
 */
#ifndef TRICOPTER_HPP
#define TRICOPTER_HPP

#include <array>
#include <cstddef>

#include "tricopter.h"

namespace tri {

typedef tri_real real;

/* An array member of a C struct, as the accessors return it: a reference to the member itself, so writes
 * reach the struct the C API reads.  to_array and assign copy to and from std::array (a std::array
 * reference onto a C array member would be undefined behaviour). */
template <std::size_t N>
using field = real[N];

template <std::size_t N>
inline std::array<real, N> to_array(const field<N>& a) noexcept {
  std::array<real, N> out = {};
  for (std::size_t i = 0; i < N; ++i) out[i] = a[i];
  return out;
}

template <std::size_t N>
inline void assign(field<N>& a, const std::array<real, N>& v) noexcept {
  for (std::size_t i = 0; i < N; ++i) a[i] = v[i];
}

/* enum tri_status */
enum class Status : int {
  OK = TRI_OK, /* success */
  ERR_NULL = TRI_ERR_NULL, /* a pointer argument was NULL; nothing was written */
  ERR_ARG = TRI_ERR_ARG, /* tri_controller_init: the law is not an enum tri_law */
  ERR_PARAMS = TRI_ERR_PARAMS, /* a tri_params field is NaN, +-Inf or out of range (see tri_controller_init) */
  ERR_GAINS = TRI_ERR_GAINS, /* a tri_gains field is NaN, +-Inf or out of range */
  ERR_DT = TRI_ERR_DT, /* dt is not in (0, TRI_DT_MAX], or is NaN */
  ERR_MEASUREMENT = TRI_ERR_MEASUREMENT, /* a tri_measurement field is NaN or +-Inf */
  ERR_REFERENCE = TRI_ERR_REFERENCE, /* a tri_reference field is NaN or +-Inf */
  ERR_ATTITUDE = TRI_ERR_ATTITUDE, /* |pitch| >= TRI_PITCH_LIMIT: Phi(eta) of Eq. (8) is (near) singular */
  ERR_THRUST = TRI_ERR_THRUST, /* envelope off: the position loop demands g + v_z <= 0, zero or downward thrust */
  ERR_NUMERIC = TRI_ERR_NUMERIC /* a finite input overflowed inside the step (a result is not finite); from tri_controller_init: this build does not honour NaN (finite maths assumed) */
};

/* enum tri_law */
enum class Law : int {
  RISE = TRI_LAW_RISE, /* Eq. (39) in integral form: u = -(k_s+1) s + w, w' = -(k_s+1) beta_eta s - h_eta sign(s) */
  PD = TRI_LAW_PD, /* baseline without the integral: u = -(k_s+1) s */
  PAPER = TRI_LAW_PAPER /* the paper's controller exactly: LAW_RISE with the envelope, observer, filter and motor lead off */
};

/* enum tri_saturation */
enum class Saturation : int {
  MOTOR = TRI_SAT_MOTOR, /* a motor thrust is at f_min or f_max (so thrust or roll-pitch gave way) */
  SERVO = TRI_SAT_SERVO, /* the servo is at +-delta_max or at its slew-rate limit */
  THRUST = TRI_SAT_THRUST, /* the collective thrust differs from the demand T */
  ROLL_PITCH = TRI_SAT_ROLL_PITCH, /* the roll and pitch torques are scaled down (RISE roll, pitch integrators held) */
  YAW = TRI_SAT_YAW /* the yaw torque differs from the demand (RISE yaw integrator held) */
};

/* struct tri_params, filled by tri_params_default: the vehicle. */
class Params {
 public:
  tri_params raw; /* the C struct, for the C API */
  Params() noexcept : raw() { tri_params_default(&raw); }
  /* [kg] vehicle mass */
  real& m() noexcept { return raw.m; }
  real m() const noexcept { return raw.m; }
  /* [m/s^2] gravitational acceleration */
  real& g() noexcept { return raw.g; }
  real g() const noexcept { return raw.g; }
  /* [kg m^2] principal moments of inertia (Jxx, Jyy, Jzz) about the body axes */
  field<3>& J() noexcept { return raw.J; }
  const field<3>& J() const noexcept { return raw.J; }
  /* [m] distance of front motors 1 and 2 from the centre of mass */
  real& l() noexcept { return raw.l; }
  real l() const noexcept { return raw.l; }
  /* [m] distance of the tail motor 3 from the centre of mass */
  real& l3() noexcept { return raw.l3; }
  real l3() const noexcept { return raw.l3; }
  /* [rad] angle between the line motor1-motor2 and the line motor1-origin */
  real& alpha() noexcept { return raw.alpha; }
  real alpha() const noexcept { return raw.alpha; }
  /* [m] anti-torque ratio mu_i / f_i of every rotor (Eq. 6) */
  real& k() noexcept { return raw.k; }
  real k() const noexcept { return raw.k; }
  /* [N] lowest thrust of each motor (tri_controller_step saturates to it) */
  real& f_min() noexcept { return raw.f_min; }
  real f_min() const noexcept { return raw.f_min; }
  /* [N] highest thrust of each motor */
  real& f_max() noexcept { return raw.f_max; }
  real f_max() const noexcept { return raw.f_max; }
  /* [rad] servo travel: |delta| <= delta_max, in (0, pi/2) */
  real& delta_max() noexcept { return raw.delta_max; }
  real delta_max() const noexcept { return raw.delta_max; }
  /* [rad/s] servo slew rate: |delta_k - delta_(k-1)| <= delta_rate_max dt */
  real& delta_rate_max() noexcept { return raw.delta_rate_max; }
  real delta_rate_max() const noexcept { return raw.delta_rate_max; }
};

/* struct tri_gains, filled by tri_gains_default: the controller's gains. */
class Gains {
 public:
  tri_gains raw;
  Gains() noexcept : raw() { tri_gains_default(&raw); }
  /* [1/s^2 | 1/s] outer-loop gain K_xi of Eq. (29), 3x6 row-major, acting on [e_xi, e_xi_dot] */
  field<18>& K_xi() noexcept { return raw.K_xi; }
  const field<18>& K_xi() const noexcept { return raw.K_xi; }
  /* [1/s] alpha_eta of Eq. (30), one per Euler angle */
  field<3>& alpha_eta() noexcept { return raw.alpha_eta; }
  const field<3>& alpha_eta() const noexcept { return raw.alpha_eta; }
  /* [1/s] beta_eta of Eq. (31) */
  field<3>& beta_eta() noexcept { return raw.beta_eta; }
  const field<3>& beta_eta() const noexcept { return raw.beta_eta; }
  /* [1/s] the paper's g_eta of Eq. (39), renamed because g is gravity */
  field<3>& k_s() noexcept { return raw.k_s; }
  const field<3>& k_s() const noexcept { return raw.k_s; }
  /* [rad/s^3] h_eta of Eq. (39), the gain of the integral of sign(s) */
  field<3>& h_eta() noexcept { return raw.h_eta; }
  const field<3>& h_eta() const noexcept { return raw.h_eta; }
  /* [-] 1: the demand of Eq. (29) is projected onto the thrust and tilt envelope before Eq. (24); 0: Eq. (24) on the raw demand, as in the paper */
  real& envelope() noexcept { return raw.envelope; }
  real envelope() const noexcept { return raw.envelope; }
  /* [rad] largest tilt of the commanded thrust axis from the vertical, in (0, pi/2) */
  real& tilt_max() noexcept { return raw.tilt_max; }
  real tilt_max() const noexcept { return raw.tilt_max; }
  /* [-] collective thrust (T_min, T_max) as fractions of 3 f_max: vertical acceleration stays within [T_min / m, T_max cos(tilt_max) / m], so full tilt is always within T_max */
  field<2>& thrust_range() noexcept { return raw.thrust_range; }
  const field<2>& thrust_range() const noexcept { return raw.thrust_range; }
  /* [rad/s] bandwidth omega_o of the model-based estimate of position, velocity, disturbance and the tail's side force (derive.observer: a triple pole at -omega_o), which the outer loop uses in place of the measured xi, xi_dot; 0 switches it off (Eq. 29 on the measurement, as printed) */
  real& observer() noexcept { return raw.observer; }
  real observer() const noexcept { return raw.observer; }
  /* [m | m/s] the observer's position and velocity innovations xi - p, xi_dot - z are clamped to +- these before its low-pass, so that one wild sample (a motion-capture glitch) moves the estimate by at most the low-pass's step times the limit */
  field<2>& innovation_limit() noexcept { return raw.innovation_limit; }
  const field<2>& innovation_limit() const noexcept { return raw.innovation_limit; }
  /* [Hz] cutoff of the first-order low-pass on each measurement field (xi, xi_dot, eta, omega_body) before the step uses it; 0 passes that field through */
  field<4>& filter_hz() noexcept { return raw.filter_hz; }
  const field<4>& filter_hz() const noexcept { return raw.filter_hz; }
  /* [s] (tau_m, tau_f): each motor command is led by (tau_m s + 1) / (tau_f s + 1), so a first-order motor of time constant tau_m responds as one of tau_f; tau_m = 0 switches it off */
  field<2>& motor_lead() noexcept { return raw.motor_lead; }
  const field<2>& motor_lead() const noexcept { return raw.motor_lead; }
  /* [s] time constant of the tail servo, modelled as a first-order lag behind its command no faster than delta_rate_max: the thrusts are allocated for its estimated angle; 0 takes the servo as instantaneous */
  real& servo_lag() noexcept { return raw.servo_lag; }
  real servo_lag() const noexcept { return raw.servo_lag; }
  /* [-] 1: the outer loop inverts the tail's side force b3 = f3 sin(delta) of the previous command (the reference roll turns by asin(b3 / |F|), an angle the envelope reserves within tilt_max); 0: Eq. (24) as printed, the side force left to the position loop */
  real& tail_side_force() noexcept { return raw.tail_side_force; }
  real tail_side_force() const noexcept { return raw.tail_side_force; }
};

/* struct tri_measurement, all 0 until set: what the controller measures. */
class Measurement {
 public:
  tri_measurement raw;
  Measurement() noexcept : raw() {}
  /* [m] position of the centre of mass in {I} */
  field<3>& xi() noexcept { return raw.xi; }
  const field<3>& xi() const noexcept { return raw.xi; }
  /* [m/s] velocity in {I} */
  field<3>& xi_dot() noexcept { return raw.xi_dot; }
  const field<3>& xi_dot() const noexcept { return raw.xi_dot; }
  /* [rad] ZYX Euler angles (phi, theta, psi) */
  field<3>& eta() noexcept { return raw.eta; }
  const field<3>& eta() const noexcept { return raw.eta; }
  /* [rad/s] angular velocity of {B} relative to {I}, in {B} */
  field<3>& omega_body() noexcept { return raw.omega_body; }
  const field<3>& omega_body() const noexcept { return raw.omega_body; }
};

/* struct tri_reference, all 0 until set: the position and yaw reference. */
class Reference {
 public:
  tri_reference raw;
  Reference() noexcept : raw() {}
  /* [m] reference position in {I} */
  field<3>& xi_d() noexcept { return raw.xi_d; }
  const field<3>& xi_d() const noexcept { return raw.xi_d; }
  /* [m/s] its first time derivative */
  field<3>& xi_d_dot() noexcept { return raw.xi_d_dot; }
  const field<3>& xi_d_dot() const noexcept { return raw.xi_d_dot; }
  /* [m/s^2] its second time derivative (feedforward of Eq. 29) */
  field<3>& xi_d_ddot() noexcept { return raw.xi_d_ddot; }
  const field<3>& xi_d_ddot() const noexcept { return raw.xi_d_ddot; }
  /* [m/s^3] its third time derivative (enters the reference attitude rates) */
  field<3>& xi_d_dddot() noexcept { return raw.xi_d_dddot; }
  const field<3>& xi_d_dddot() const noexcept { return raw.xi_d_dddot; }
  /* [rad] reference yaw */
  real& psi_d() noexcept { return raw.psi_d; }
  real psi_d() const noexcept { return raw.psi_d; }
  /* [rad/s] reference yaw rate */
  real& psi_d_dot() noexcept { return raw.psi_d_dot; }
  real psi_d_dot() const noexcept { return raw.psi_d_dot; }
};

/* struct tri_command, read only: what a step returns. */
class Command {
 public:
  tri_command raw;
  Command() noexcept : raw() {}
  /* [N] rotor thrusts f1, f2, f3 */
  const field<3>& f() const noexcept { return raw.f; }
  /* [rad] tail servo angle */
  real delta() const noexcept { return raw.delta; }
  /* [N] thrust demand along +z_B, Eq. (24) */
  real T() const noexcept { return raw.T; }
  /* [N m] body torque demand, Eq. (15) */
  const field<3>& tau() const noexcept { return raw.tau; }
  /* [rad] reference attitude (phi_d, theta_d from Eq. 24, psi_d) */
  const field<3>& eta_d() const noexcept { return raw.eta_d; }
  /* [rad/s] reference attitude rates */
  const field<3>& eta_d_dot() const noexcept { return raw.eta_d_dot; }
  /* [rad] attitude error eta - eta_d, yaw wrapped to (-pi, pi], Eq. (18) */
  const field<3>& e() const noexcept { return raw.e; }
  /* [rad/s] filtered attitude error, Eq. (30) */
  const field<3>& s() const noexcept { return raw.s; }
  /* [rad/s^2] eta_ddot demand of the inner loop, Eq. (39) */
  const field<3>& u() const noexcept { return raw.u; }
  /* [m/s^2] the observer's estimate of the unmodelled acceleration in {I} (0 when it is off) */
  const field<3>& d_hat() const noexcept { return raw.d_hat; }

  /* the step's status */
  Status status() const noexcept { return static_cast<Status>(raw.status); }
  /* whether the step's allocation met this limit */
  bool saturated(Saturation bit) const noexcept { return (raw.saturation & static_cast<int>(bit)) != 0; }
};

/* Owns a tri_controller, set up by tri_controller_init on construction: a failure disarms it, and then
 * status() and every step return that status (tri_controller_init's contract). */
class Controller {
 public:
  explicit Controller(const Params& p = Params(), const Gains& g = Gains(), Law law = Law::RISE) noexcept : c_() {
    init(p, g, law);
  }
  /* tri_controller_init: copies p and g, resets the state */
  Status init(const Params& p, const Gains& g, Law law = Law::RISE) noexcept {
    return static_cast<Status>(tri_controller_init(&c_, &p.raw, &g.raw, static_cast<int>(law)));
  }
  /* tri_controller_step of period dt [s]: writes cmd, status included */
  Status step(const Measurement& y, const Reference& r, real dt, Command& cmd) noexcept {
    return static_cast<Status>(tri_controller_step(&c_, &y.raw, &r.raw, dt, &cmd.raw));
  }
  /* TRI_OK, or the init failure every step returns */
  Status status() const noexcept { return static_cast<Status>(c_.status); }
  const tri_controller& raw() const noexcept { return c_; }

 private:
  tri_controller c_;
};

}  // namespace tri

#endif /* TRICOPTER_HPP */
