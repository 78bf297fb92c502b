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
  for (i = 0; i < 3; ++i) c->w[i] = TRI_C(0.0);
  (void)tri_allocation_inverse(p, c->A_inv);
  return TRI_OK;
}

int tri_controller_step(tri_controller *c, const tri_measurement *y, const tri_reference *r,
                        tri_real dt, tri_command *cmd) {
  tri_real w_next[3], side_force_next;
  /* RISE starts bumpless: its first step sets w = (k_s + 1) s, so u(0) = 0; PD keeps w = 0. */
  const tri_real first = (c && c->law == TRI_LAW_RISE && !c->started) ? TRI_C(1.0) : TRI_C(0.0);
  if (!c || !y || !r || !cmd) return TRI_ERR_NULL;
  if (!(dt > TRI_C(0.0))) {
    cmd->status = TRI_ERR_ARG;
    return TRI_ERR_ARG;
  }
  (void)tri_controller_update(&c->params, &c->gains, y, r, c->A_inv, c->side_force, c->w, first, dt, &cmd->T,
                              cmd->eta_d, cmd->eta_d_dot, cmd->e, cmd->s, cmd->u, cmd->tau, cmd->f,
                              &cmd->delta, w_next, &side_force_next);
  if (c->law == TRI_LAW_RISE) {
    for (int i = 0; i < 3; ++i) c->w[i] = w_next[i];
  }
  c->side_force = side_force_next;
  c->started = 1;
  cmd->status = TRI_OK;
  return TRI_OK;
}
