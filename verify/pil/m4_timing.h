/* The Cortex-M4F cycle model of verify/pil/m4_timing.c: instruction classes, and the pipeline refill
 * a taken branch adds (the Technical Reference Manual's P, 1 to 3 by the target's alignment and width). */
#ifndef M4_TIMING_H
#define M4_TIMING_H

#include <stddef.h>

enum m4_class {
  M4_ALU, M4_MUL, M4_DIV, M4_LOAD, M4_STORE, M4_BRANCH,
  M4_FP_ARITH, M4_FP_MAC, M4_FP_DIV_SQRT, M4_FP_LOAD, M4_FP_STORE, M4_FP_MOVE, M4_FP_OTHER,
  M4_N_CLASSES
};

#define M4_REFILL 2

/* The cycles of the instruction in bytes[0 .. size) (2 or 4, little-endian halfwords), without the
 * refill of a taken branch; *klass gets its class. */
int m4_cycles(const unsigned char *bytes, size_t size, int *klass);

#endif
