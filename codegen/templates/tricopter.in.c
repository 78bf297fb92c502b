{{ banner }}
#include "tricopter.h"

#include <math.h>

/* Literals and maths in the precision of tri_real, so float builds do no double arithmetic. */
#ifdef TRI_SINGLE_PRECISION
#define TRI_C(x) x##f
#define TRI_SQRT sqrtf
#define TRI_SIN sinf
#define TRI_COS cosf
#define TRI_TAN tanf
#define TRI_ASIN asinf
#define TRI_ACOS acosf
#define TRI_ATAN atanf
#define TRI_ATAN2 atan2f
#define TRI_EXP expf
#define TRI_LOG logf
#define TRI_POW powf
#define TRI_FABS fabsf
#define TRI_FMIN fminf
#define TRI_FMAX fmaxf
#define TRI_FLOOR floorf
#define TRI_CEIL ceilf
#define TRI_TANH tanhf
#else
#define TRI_C(x) x
#define TRI_SQRT sqrt
#define TRI_SIN sin
#define TRI_COS cos
#define TRI_TAN tan
#define TRI_ASIN asin
#define TRI_ACOS acos
#define TRI_ATAN atan
#define TRI_ATAN2 atan2
#define TRI_EXP exp
#define TRI_LOG log
#define TRI_POW pow
#define TRI_FABS fabs
#define TRI_FMIN fmin
#define TRI_FMAX fmax
#define TRI_FLOOR floor
#define TRI_CEIL ceil
#define TRI_TANH tanh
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
