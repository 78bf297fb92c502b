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
