/* examples/paper_gains.h: the paper's gains (scenarios/paper.toml), for the examples.
 * K_xi is 3x6 row-major on [e_xi, e_xi_dot]: kp = 4 1/s^2 and kd = 4 1/s on each axis. */
#ifndef PAPER_GAINS_H
#define PAPER_GAINS_H
#include "tricopter.h"

static const tri_gains paper_gains = {
    .K_xi = {4, 0, 0, 4, 0, 0,
             0, 4, 0, 0, 4, 0,
             0, 0, 4, 0, 0, 4},
    .alpha = {5, 5, 5},
    .beta = {2, 2, 2},
    .k_s = {19, 19, 19},
    .h = {25, TRI_C(3.5), TRI_C(2.5)},
};
#endif
