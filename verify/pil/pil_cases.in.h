/* pil_cases.h: rendered by verify/checks/embedded.py from pil_cases.in.h; the inputs of the PIL program. */
#include <math.h> /* NAN, INFINITY: the inputs of the failure cases */
#define PIL_N_MODEL {{ model_params|length }}
#define PIL_N_STEPS {{ measurements|length }}
static const tri_params MODEL_P[PIL_N_MODEL] = {
  {{ model_params|join(",\n  ") }}};
{% for array in model_arrays %}
{{ array }}
{% endfor %}
static const tri_params CTRL_P = {{ params }};
static const tri_gains CTRL_GAINS = {{ gains }};
static const int CTRL_LAW = {{ law }};
static const tri_measurement CTRL_Y[PIL_N_STEPS] = {
  {{ measurements|join(",\n  ") }}};
static const tri_reference CTRL_R[PIL_N_STEPS] = {
  {{ references|join(",\n  ") }}};
{{ dt }}
#define PIL_EMIT_COMMAND(c) do { {% for f in command_fields %}emit({{ "&" if f.size == 1 else "" }}c.{{ f.name }}, {{ f.size }});{{ " " if not loop.last }}{% endfor %} } while (0)
#ifdef __arm__ /* the cost measurement's inputs (pil_main.c measure_cost) */
#define COST_N_ALLOCATE {{ alloc_w|length }}
#define COST_N_STEPS {{ step_y|length }}
{{ alloc_arrays }}
static const tri_measurement STEP_Y[COST_N_STEPS] = {
  {{ step_y|join(",\n  ") }}};
static const tri_reference STEP_R[COST_N_STEPS] = {
  {{ step_r|join(",\n  ") }}};
{{ step_dt }}
/* the controller each step starts from (verify/checks/embedded.py CONTROLLERS) */
enum { {% for name in controllers %}COST_{{ name|upper }}, {% endfor %}COST_N_CONTROLLERS };
static const unsigned char STEP_LAW[COST_N_STEPS] = { {{ step_law|join(", ") }} };
#define COST_N_FLIGHT {{ flight_y|length }}
static const tri_measurement FLIGHT_Y[COST_N_FLIGHT] = {
  {{ flight_y|join(",\n  ") }}};
static const tri_reference FLIGHT_R[COST_N_FLIGHT] = {
  {{ flight_r|join(",\n  ") }}};
#endif
