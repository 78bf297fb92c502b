/* Bare-metal start-up for the processor-in-the-loop program on QEMU's mps2-an386 (Cortex-M4F):
 * vector table, FPU enable, .data copy, .bss clear, then main(); output and exit by ARM
 * semihosting (QEMU: -semihosting-config enable=on). */
#include "pil_io.h"

extern unsigned int _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);
void Reset_Handler(void);
void Fault_Handler(void);

static int semihost(int op, const void *arg) {
  register int r0 __asm__("r0") = op;
  register const void *r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void pil_write(const char *text) { (void)semihost(0x04, text); } /* SYS_WRITE0 */

void pil_exit(int code) {
  /* SYS_EXIT: ADP_Stopped_ApplicationExit ends QEMU with status 0, RunTimeErrorUnknown with 1 */
  (void)semihost(0x18, (const void *)(code == 0 ? 0x20026u : 0x20023u));
  for (;;) {
  }
}

void Reset_Handler(void) {
  unsigned int *src = &_sidata, *dst = &_sdata;
  /* CPACR: full access to CP10 and CP11, the single-precision FPU */
  *(volatile unsigned int *)0xE000ED88u |= 0xFu << 20;
  __asm__ volatile("dsb\n isb");
  while (dst < &_edata) *dst++ = *src++;
  for (dst = &_sbss; dst < &_ebss; ++dst) *dst = 0u;
  pil_exit(main());
}

void Fault_Handler(void) {
  pil_write("FAULT\n");
  pil_exit(1);
}

/* Entry 0 is the initial stack pointer, the rest are handlers: a union keeps both in ISO C. */
typedef union {
  const void *stack;
  void (*handler)(void);
} vector;

__attribute__((section(".vectors"), used)) static const vector vectors[16] = {
    {.stack = &_estack}, {.handler = Reset_Handler}, {.handler = Fault_Handler},
    {.handler = Fault_Handler}, {.handler = Fault_Handler}, {.handler = Fault_Handler},
    {.handler = Fault_Handler}, {0}, {0}, {0}, {0}, {.handler = Fault_Handler},
    {.handler = Fault_Handler}, {0}, {.handler = Fault_Handler}, {.handler = Fault_Handler}};
