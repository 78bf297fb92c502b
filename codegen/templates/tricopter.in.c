{{ banner }}
#include "tricopter.h"

#include <math.h>

/* Literals and maths in the precision of tri_real, so float builds do no double arithmetic. */
#ifdef TRI_SINGLE_PRECISION
#define TRI_C(x) x##f
{% for fn in math_functions %}
#define TRI_{{ fn|upper }} {{ fn }}f
{% endfor %}
#else
#define TRI_C(x) x
{% for fn in math_functions %}
#define TRI_{{ fn|upper }} {{ fn }}
{% endfor %}
#endif

void tri_params_default(tri_params *p) {
  if (!p) return;
{% for lhs, rhs in param_defaults %}
  {{ lhs }} = {{ rhs }};
{% endfor %}
}
{% for fn in functions %}

/* {{ fn.eq }}: {{ fn.doc }}.  CasADi: {{ fn.n_instructions }} instructions, {{ fn.n_operations }} operations. */
int {{ fn.name }}({{ fn.c_params }}) {
  if ({{ fn.null_check }}) return TRI_ERR_NULL;
  {
{% for line in fn.body %}
  {{ line }}
{% endfor %}
  }
  return TRI_OK;
}
{% endfor %}

int tri_controller_init(tri_controller *c, const tri_params *p, const tri_gains *g, int law) {
  int i;
  if (!c || !p || !g) return TRI_ERR_NULL;
  if (law != TRI_LAW_RISE && law != TRI_LAW_PD) return TRI_ERR_ARG;
{% for check in invalid_params + invalid_gains %}
  {{ check }}
{% endfor %}
  c->params = *p;
  c->gains = *g;
  c->law = law;
  c->started = 0;
  c->side_force = TRI_C(0.0);
  for (i = 0; i < 3; ++i) {
    c->s0[i] = TRI_C(0.0);
    c->nu[i] = TRI_C(0.0);
  }
  return TRI_OK;
}

int tri_controller_step(tri_controller *c, const tri_measurement *y, const tri_reference *r,
                        tri_real dt, tri_command *cmd) {
  tri_real nu_dot[3];
  int i;
  if (!c || !y || !r || !cmd) return TRI_ERR_NULL;
  if (!(dt > TRI_C(0.0))) {
    cmd->status = TRI_ERR_ARG;
    return TRI_ERR_ARG;
  }
  (void)tri_position_loop(&c->params, &c->gains, y, r, c->side_force, &cmd->T, cmd->eta_d, cmd->eta_d_dot);
  (void)tri_attitude_error(&c->params, &c->gains, y, cmd->eta_d, cmd->eta_d_dot, cmd->e, cmd->s);
  if (!c->started) {
    /* RISE starts bumpless, u(0) = 0; PD has no offset. */
    if (c->law == TRI_LAW_RISE) {
      for (i = 0; i < 3; ++i) c->s0[i] = cmd->s[i];
    }
    c->started = 1;
  }
  (void)tri_attitude_loop(&c->params, &c->gains, y, cmd->s, c->s0, c->nu, cmd->T, cmd->u, cmd->tau,
                          cmd->f, &cmd->delta, nu_dot, &c->side_force);
  if (c->law == TRI_LAW_RISE) {
    for (i = 0; i < 3; ++i) c->nu[i] += dt * nu_dot[i];
  }
  cmd->status = TRI_OK;
  return TRI_OK;
}
