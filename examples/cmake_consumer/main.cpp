/* examples/cmake_consumer/main.cpp: main.c's step through the C++ wrapper tricopter.hpp: one controller
 * step from a level hover 10 cm below the setpoint.  Exits 0 when the step succeeds, its thrusts lie
 * within the motor limits and its servo angle within delta_max.  No heap, no exceptions, no RTTI. */
#include "tricopter.hpp"

int main() {
  const tri::Params p; /* tri_params_default */
  tri::Controller c(p, tri::Gains(), tri::Law::RISE);
  tri::Measurement y;
  tri::Reference r;
  tri::Command cmd;
  y.xi()[2] = TRI_C(1.9);
  tri::assign(r.xi_d(), std::array<tri::real, 3>{{0, 0, 2}});
  if (c.status() != tri::Status::OK) return 1;
  if (c.step(y, r, TRI_DT_MAX / 100, cmd) != tri::Status::OK) return 3; /* 1 kHz */
  for (tri::real f : tri::to_array(cmd.f())) {
    if (!(f >= p.f_min() && f <= p.f_max())) return 4;
  }
  return cmd.delta() >= -p.delta_max() && cmd.delta() <= p.delta_max() ? 0 : 5;
}
