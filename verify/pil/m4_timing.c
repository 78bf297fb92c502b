/* The cycle model of verify/pil/insn_count.c: a Thumb-2 / FPv4-SP instruction's class and its cycles
 * on the Cortex-M4F at zero wait states, from the Cortex-M4 Technical Reference Manual's tables
 * (processor instruction timings; FPU instruction timings), with these choices where a table gives a
 * range:
 *   - a single load or store: 2 (the first of a run; neighbours that pipeline take 1, not modelled);
 *   - LDM/STM/PUSH/POP, VLDM/VSTM/VPUSH/VPOP: 1 + the number of registers (words); LDRD/STRD: 3;
 *   - SDIV/UDIV: 12, the bound (2 to 12, by the operands);
 *   - MLA/MLS: 2; VMLA/VMLS/VNMLA/VNMLS and the fused VFMA family: 3; VDIV, VSQRT: 14;
 *   - a branch: 1 here, and the pipeline refill of a taken one (1 to 3) is added by the plugin, which
 *     sees where execution goes next (M4_REFILL).
 * Everything else (data processing, moves, compares, IT, VADD, VMUL, VCVT, VMOV, ...) takes 1.
 * Built into the plugin and, for its test, alone (verify/checks/test_embedded.py). */
#include <stddef.h>

#include "m4_timing.h"

static int popcount(unsigned x) {
  int n = 0;
  for (; x; x &= x - 1) ++n;
  return n;
}

static int fpu(unsigned hw1, unsigned hw2, int *klass) {
  if ((hw1 & 0xFE00u) == 0xEC00u) { /* load/store and two-register moves */
    if ((hw1 & 0xFFE0u) == 0xEC40u) return *klass = M4_FP_MOVE, 2;
    if ((hw1 & 0x0120u) == 0x0100u) return *klass = (hw1 & 0x0010u) ? M4_FP_LOAD : M4_FP_STORE, 2; /* VLDR/VSTR */
    *klass = (hw1 & 0x0010u) ? M4_FP_LOAD : M4_FP_STORE;
    return 1 + (int)(hw2 & 0xFFu); /* VLDM/VSTM/VPUSH/VPOP: imm8 words */
  }
  if (hw2 & 0x0010u) return *klass = M4_FP_MOVE, 1; /* VMOV core <-> single, VMRS, VMSR */
  switch (((hw1 >> 5) & 4u) | ((hw1 >> 4) & 3u)) { /* opc1 = bits 23, 21, 20 */
    case 0: case 1: case 5: case 6: return *klass = M4_FP_MAC, 3; /* VMLA, VNMLA, VFNMA, VFMA and their minus forms */
    case 4: return *klass = M4_FP_DIV_SQRT, 14;                   /* VDIV */
    case 7:
      if ((hw1 & 0xFu) == 1u && (hw2 & 0x00C0u) == 0x00C0u) return *klass = M4_FP_DIV_SQRT, 14; /* VSQRT */
      return *klass = M4_FP_OTHER, 1;                                                          /* VMOV, VABS, VCMP, VCVT ... */
    default: return *klass = M4_FP_ARITH, 1; /* VMUL, VNMUL, VADD, VSUB */
  }
}

static int thumb32(unsigned hw1, unsigned hw2, int *klass) {
  switch (hw1 >> 11) {
    case 0x1D: /* 11101 */
      if (((hw1 >> 9) & 3u) == 0u) {
        if (!(hw1 & 0x0040u)) return *klass = (hw1 & 0x0010u) ? M4_LOAD : M4_STORE, 1 + popcount(hw2); /* LDM, STM */
        if ((hw1 & 0xFFF0u) == 0xE8D0u && (hw2 & 0xFFE0u) == 0xF000u) return *klass = M4_BRANCH, 2; /* TBB, TBH */
        return *klass = (hw1 & 0x0010u) ? M4_LOAD : M4_STORE, 3; /* LDRD, STRD, exclusives */
      }
      if (((hw1 >> 9) & 3u) == 1u) return *klass = M4_ALU, 1; /* data processing, shifted register */
      if (((hw2 >> 9) & 7u) == 5u) return fpu(hw1, hw2, klass);
      return *klass = M4_ALU, 1;
    case 0x1E: /* 11110: data processing (immediate), or branches and control */
      return *klass = (hw2 & 0x8000u) ? M4_BRANCH : M4_ALU, 1;
    default: /* 11111 */
      if ((hw1 & 0xFE00u) == 0xF800u) return *klass = (hw1 & 0x0010u) ? M4_LOAD : M4_STORE, 2; /* single */
      if ((hw1 & 0xFF80u) == 0xFB00u) /* MUL, MLA, MLS, SMUL..., 32-bit results */
        return (hw1 & 0x0070u) == 0u && (hw2 & 0xF0F0u) == 0xF000u ? (*klass = M4_MUL, 1) : (*klass = M4_MUL, 2);
      if ((hw1 & 0xFF80u) == 0xFB80u) { /* long multiplies and divides */
        if (((hw1 & 0xFFF0u) == 0xFB90u || (hw1 & 0xFFF0u) == 0xFBB0u) && (hw2 & 0x00F0u) == 0x00F0u)
          return *klass = M4_DIV, 12;
        return *klass = M4_MUL, 1;
      }
      return *klass = M4_ALU, 1;
  }
}

static int thumb16(unsigned hw, int *klass) {
  const unsigned op = hw >> 12;
  if ((hw & 0xF800u) == 0x4800u) return *klass = M4_LOAD, 2; /* LDR (literal) */
  if (op == 0x5u) return *klass = ((hw >> 9) & 7u) < 3u ? M4_STORE : M4_LOAD, 2;
  if (op == 0x6u || op == 0x7u || op == 0x8u || op == 0x9u) return *klass = (hw & 0x0800u) ? M4_LOAD : M4_STORE, 2;
  if ((hw & 0xF600u) == 0xB400u) return *klass = (hw & 0x0800u) ? M4_LOAD : M4_STORE, 1 + popcount(hw & 0x1FFu);
  if (op == 0xCu) return *klass = (hw & 0x0800u) ? M4_LOAD : M4_STORE, 1 + popcount(hw & 0xFFu);
  if ((hw & 0xFFC0u) == 0x4340u) return *klass = M4_MUL, 1;
  if ((op == 0xDu && ((hw >> 8) & 0xFu) < 0xEu) || (hw & 0xF800u) == 0xE000u || (hw & 0xFF00u) == 0x4700u ||
      (hw & 0xF500u) == 0xB100u)
    return *klass = M4_BRANCH, 1; /* B<c>, B, BX, BLX, CBZ, CBNZ */
  return *klass = M4_ALU, 1;
}

int m4_cycles(const unsigned char *bytes, size_t size, int *klass) {
  const unsigned hw1 = (unsigned)bytes[0] | (unsigned)bytes[1] << 8;
  if (size < 4) return thumb16(hw1, klass);
  return thumb32(hw1, (unsigned)bytes[2] | (unsigned)bytes[3] << 8, klass);
}
