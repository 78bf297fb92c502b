{{ banner }}
/*
 * Three-rotor UAV model (Hao et al., "Modeling and Nonlinear Robust Tracking Control of a
 * Three-Rotor UAV Based on RISE Method").  Conventions: inertial frame z up, body x forward and
 * z up, ZYX Euler angles eta = (phi, theta, psi), R = Rz(psi) Ry(theta) Rx(phi) maps body to
 * inertial; thrust T = f1 + f2 + f3 cos(delta) along +z_B; SI units, angles in radians.
 * Matrices are row-major.  No function allocates, prints or keeps state; all are reentrant.
 */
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
  TRI_ERR_NULL = 1     /* a pointer argument was NULL; nothing was written */
};

/* Vehicle parameters, read at run time: changing them needs no regeneration. */
typedef struct tri_params {
{% for f in param_fields %}
  tri_real {{ f.name }}{% if f.size > 1 %}[{{ f.size }}]{% endif %}; /* [{{ f.unit }}] {{ f.doc }} */
{% endfor %}
} tri_params;

/* Layout of the plant state x[TRI_NX] = [xi, xi_dot, eta, omega_body]. */
enum tri_state_layout {
{% for s in state_fields %}
  TRI_X_{{ s.name }} = {{ s.offset }}, /* {{ s.size }} entries [{{ s.unit }}]: {{ s.doc }} */
{% endfor %}
  TRI_NX = {{ n_state }}
};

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
#ifdef __cplusplus
}
#endif

#endif /* TRICOPTER_H */
