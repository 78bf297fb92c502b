{{ banner }}
/*
 * Three-rotor UAV model (Hao et al., "Modeling and Nonlinear Robust Tracking Control of a
 * Three-Rotor UAV Based on RISE Method").  Conventions: inertial frame z up, body x forward and
 * z up, ZYX Euler angles eta = (phi, theta, psi), R = Rz(psi) Ry(theta) Rx(phi) maps body to
 * inertial; thrust T = f1 + f2 + f3 cos(delta) along +z_B; SI units, angles in radians.
 * Matrices are row-major.  No function allocates or prints; apart from tri_controller_step, which
 * updates the tri_controller it is given, none keeps state, and all are reentrant.
 */
{% macro members(fields) %}
{% for f in fields %}
  tri_real {{ f.name }}{% if f.size > 1 %}[{{ f.size }}]{% endif %}; /* [{{ f.unit }}] {{ f.doc }} */
{% endfor %}
{% endmacro %}
#ifndef TRICOPTER_H
#define TRICOPTER_H

#ifdef __cplusplus
extern "C" {
#endif

/* Define TRI_SINGLE_PRECISION to build the whole library in float. */
#ifdef TRI_SINGLE_PRECISION
typedef float tri_real;
#else
typedef double tri_real;
#endif

/* Status returned by every function. */
enum tri_status {
  TRI_OK = 0,          /* success */
  TRI_ERR_NULL = 1,    /* a pointer argument was NULL; nothing was written */
  TRI_ERR_ARG = 2      /* an argument is out of range (see the function); nothing was written */
};

/* Vehicle parameters, read at run time: changing them needs no regeneration. */
typedef struct tri_params {
{{ members(param_fields) }}} tri_params;

/* Layout of the plant state x[TRI_NX] = [xi, xi_dot, eta, omega_body]. */
enum tri_state_layout {
{% for s in state_fields %}
  TRI_X_{{ s.name }} = {{ s.offset }}, /* {{ s.size }} entries [{{ s.unit }}]: {{ s.doc }} */
{% endfor %}
  TRI_NX = {{ n_state }}
};

/* Number of tri_real members of each struct, in declaration order (for flat serialisation). */
enum tri_layout_size {
{% for name, size in layout_sizes %}
  TRI_N_{{ name }} = {{ size }}{{ "," if not loop.last }}
{% endfor %}
};

/* Controller gains (Eqs. 29-39), read at run time. */
typedef struct tri_gains {
{{ members(gain_fields) }}} tri_gains;

/* What the controller measures: the plant state, laid out as x[TRI_NX]. */
typedef struct tri_measurement {
{{ members(measurement_fields) }}} tri_measurement;

/* Position and yaw reference with the derivatives the controller uses. */
typedef struct tri_reference {
{{ members(reference_fields) }}} tri_reference;

/* Output of one controller step. */
typedef struct tri_command {
{{ members(command_fields) }}  int status; /* enum tri_status of the step */
} tri_command;

/* Inner-loop law. */
enum tri_law {
  TRI_LAW_RISE = 0, /* Eq. (39) in integral form: u = -(k_s+1) s + w, w' = -(k_s+1) beta s - h sign(s) */
  TRI_LAW_PD = 1    /* baseline without the integral: u = -(k_s+1) s */
};

/* Controller: a copy of the parameters and gains, and the RISE state.  Set up with
 * tri_controller_init; plain data, so it may live anywhere and be copied. */
typedef struct tri_controller {
  tri_params params;
  tri_gains gains;
  int law;          /* enum tri_law */
  int started;      /* 0 until the first step */
  tri_real w[3];    /* [rad/s^2] RISE integrator state, (k_s+1) s(0) - int of the sign terms; 0 (PD) */
  tri_real side_force; /* [N] f3 sin(delta) of the previous command, for the acceleration estimate */
  tri_real A_inv[16];  /* tri_allocation_inverse of params, computed once */
} tri_controller;

/* Fill *p with the default vehicle ({{ "%.6g"|format(vehicle.m) }} kg, the paper's unless regenerated from another file). */
void tri_params_default(tri_params *p);

{% for fn in functions %}
/* {{ fn.eq }}: {{ fn.doc }}.
{% for a in fn.inputs %}
 *   in  {{ a.name }}{% if not a.scalar %}[{{ a.size }}]{% endif %} [{{ a.unit }}] {{ a.doc }}
{% endfor %}
{% for a in fn.outputs %}
 *   out {{ a.name }}{% if not a.scalar %}[{{ a.size }}]{% endif %} [{{ a.unit }}] {{ a.doc }}
{% endfor %}
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int {{ fn.name }}({{ fn.c_params }});

{% endfor %}
/* Set up *c for law (enum tri_law) with copies of *p and *g, and reset its state.
 * Returns TRI_ERR_NULL if a pointer is NULL, TRI_ERR_ARG (leaving *c unchanged) if a parameter
 * is not positive, alpha is not in (0, pi/2), a gain alpha, beta or k_s is not positive, h is
 * negative, K_xi is not finite, or law is unknown; else TRI_OK. */
int tri_controller_init(tri_controller *c, const tri_params *p, const tri_gains *g, int law);

/* One control step of period dt [s] > 0: tri_controller_update with the controller's state, then
 * the state it returns (the RISE integrator, by forward Euler, and the side force).  Writes *cmd (status
 * included) and returns the status: TRI_ERR_NULL if a pointer is NULL (nothing written),
 * TRI_ERR_ARG if dt is not positive (only cmd->status written, *c unchanged), else TRI_OK. */
int tri_controller_step(tri_controller *c, const tri_measurement *y, const tri_reference *r,
                        tri_real dt, tri_command *cmd);

#ifdef __cplusplus
}
#endif

#endif /* TRICOPTER_H */
