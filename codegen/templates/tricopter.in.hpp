{{ banner }}
/*
 * Header-only C++ wrapper of tricopter.h: the C structs as classes with named accessors, the C enums as
 * scoped enums, and tri::Controller owning a tri_controller.  C++11 or later; every member is noexcept,
 * nothing allocates, throws or needs RTTI (it builds with -fno-exceptions -fno-rtti), and each call is the
 * C function's, so a step gives the C API's command bit for bit.  Include it instead of tricopter.h and
 * link tricopter.c compiled as C (the CMake target `tricopter`).
 */
{% macro accessors(fields, writable) %}
{% for f in fields %}
  /* [{{ f.unit }}] {{ f.doc }} */
{% if f.size > 1 %}
{% if writable %}
  field<{{ f.size }}>& {{ f.name }}() noexcept { return raw.{{ f.name }}; }
{% endif %}
  const field<{{ f.size }}>& {{ f.name }}() const noexcept { return raw.{{ f.name }}; }
{% else %}
{% if writable %}
  real& {{ f.name }}() noexcept { return raw.{{ f.name }}; }
{% endif %}
  real {{ f.name }}() const noexcept { return raw.{{ f.name }}; }
{% endif %}
{% endfor %}
{% endmacro %}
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
{% for e in cpp_enums %}

/* enum {{ e.c }} */
enum class {{ e.name }} : int {
{% for c in e.codes %}
  {{ c.name }} = {{ c.c }}{{ "," if not loop.last }} /* {{ c.doc }} */
{% endfor %}
};
{% endfor %}

/* struct tri_params, filled by tri_params_default: the vehicle. */
class Params {
 public:
  tri_params raw; /* the C struct, for the C API */
  Params() noexcept : raw() { tri_params_default(&raw); }
{{ accessors(param_fields, true) }}};

/* struct tri_gains, filled by tri_gains_default: the controller's gains. */
class Gains {
 public:
  tri_gains raw;
  Gains() noexcept : raw() { tri_gains_default(&raw); }
{{ accessors(gain_fields, true) }}};

/* struct tri_measurement, all 0 until set: what the controller measures. */
class Measurement {
 public:
  tri_measurement raw;
  Measurement() noexcept : raw() {}
{{ accessors(measurement_fields, true) }}};

/* struct tri_reference, all 0 until set: the position and yaw reference. */
class Reference {
 public:
  tri_reference raw;
  Reference() noexcept : raw() {}
{{ accessors(reference_fields, true) }}};

/* struct tri_command, read only: what a step returns. */
class Command {
 public:
  tri_command raw;
  Command() noexcept : raw() {}
{{ accessors(command_fields, false) }}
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
