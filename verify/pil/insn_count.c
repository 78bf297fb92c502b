/* A QEMU TCG plugin for tririse embedded's cost measurement: it counts the instructions the emulated
 * Cortex-M4F executes, their cycles under the model of m4_timing.c, taken branches' pipeline refills
 * (M4_REFILL cycles each) included, and the taken branches.  Every execution of the marker's first instruction (plugin
 * argument marker=<hex address>, the guest's pil_mark) takes a snapshot; at exit each snapshot is one
 * line through qemu_plugin_outs (run QEMU with -d plugin -D <file>):
 *     mark <instructions> <cycles> <taken branches> <instructions of each m4_class ...>
 * The guest calls the marker before and after each measured call, so the differences of consecutive
 * snapshots count the call (and the marker's own few instructions, which an empty pair measures).
 *
 * Built against qemu-system-arm 7.2's plugin API (version 1), a plain C ABI; Debian ships the
 * emulator with plugins enabled but not the header, so the few declarations used are written here. */
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "m4_timing.h"

/* --- the QEMU plugin API, version 1: the part this plugin uses -------------------------------- */
typedef uint64_t qemu_plugin_id_t;
typedef struct {
  const char *target_name;
  struct {
    int min, cur;
  } version;
  int system_emulation; /* a C bool: only read through target_name here */
} qemu_info_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum { QEMU_PLUGIN_CB_NO_REGS = 0 };
enum { QEMU_PLUGIN_INLINE_ADD_U64 = 0 };
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, void (*cb)(qemu_plugin_id_t, struct qemu_plugin_tb *));
void qemu_plugin_register_vcpu_tb_exec_cb(struct qemu_plugin_tb *tb, void (*cb)(unsigned int, void *), int flags,
                                          void *userdata);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn *insn, void (*cb)(unsigned int, void *), int flags,
                                            void *userdata);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn *insn, int op, void *ptr, uint64_t imm);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, void (*cb)(qemu_plugin_id_t, void *), void *userdata);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
uint64_t qemu_plugin_tb_vaddr(const struct qemu_plugin_tb *tb);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *tb, size_t idx);
const void *qemu_plugin_insn_data(const struct qemu_plugin_insn *insn);
size_t qemu_plugin_insn_size(const struct qemu_plugin_insn *insn);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *insn);
void qemu_plugin_outs(const char *string);
__attribute__((visibility("default"))) int qemu_plugin_version = 1;
/* ------------------------------------------------------------------------------------------------ */

enum { INSNS, CYCLES, TAKEN, N_TOTALS };
static uint64_t totals[N_TOTALS], per_class[M4_N_CLASSES];
static uint64_t marker = UINT64_MAX;
static uint64_t *snapshots;
static size_t n_snapshots, room;

/* What a translation block's execution needs to tell whether control reached it by a jump. */
typedef struct block {
  uint64_t start, next; /* its first address, and the address after its last instruction */
  struct block *chain;  /* every block, to free them at exit */
} block;
static block *blocks;
static uint64_t expected = UINT64_MAX; /* where the last block falls through to */

static void on_block(unsigned int vcpu, void *data) {
  const block *b = data;
  (void)vcpu;
  if (expected != UINT64_MAX && b->start != expected) ++totals[TAKEN], totals[CYCLES] += M4_REFILL;
  expected = b->next;
}

static void on_marker(unsigned int vcpu, void *data) {
  (void)vcpu, (void)data;
  if (n_snapshots == room) {
    room = room ? 2 * room : 4096;
    snapshots = realloc(snapshots, room * (N_TOTALS + M4_N_CLASSES) * sizeof *snapshots);
    if (!snapshots) abort();
  }
  memcpy(snapshots + n_snapshots * (N_TOTALS + M4_N_CLASSES), totals, sizeof totals);
  memcpy(snapshots + n_snapshots * (N_TOTALS + M4_N_CLASSES) + N_TOTALS, per_class, sizeof per_class);
  ++n_snapshots;
}

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb *tb) {
  const size_t n = qemu_plugin_tb_n_insns(tb);
  block *b = malloc(sizeof *b);
  size_t i;
  (void)id;
  if (!b) abort();
  b->start = qemu_plugin_tb_vaddr(tb);
  b->next = b->start;
  b->chain = blocks;
  blocks = b;
  qemu_plugin_register_vcpu_tb_exec_cb(tb, on_block, QEMU_PLUGIN_CB_NO_REGS, b);
  for (i = 0; i < n; ++i) {
    struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
    const size_t size = qemu_plugin_insn_size(insn);
    int klass = M4_ALU;
    const int cycles = m4_cycles(qemu_plugin_insn_data(insn), size, &klass);
    qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &totals[INSNS], 1);
    qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &totals[CYCLES], (uint64_t)cycles);
    qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &per_class[klass], 1);
    if (qemu_plugin_insn_vaddr(insn) == marker)
      qemu_plugin_register_vcpu_insn_exec_cb(insn, on_marker, QEMU_PLUGIN_CB_NO_REGS, NULL);
    b->next = qemu_plugin_insn_vaddr(insn) + size;
  }
}

static void at_exit(qemu_plugin_id_t id, void *data) {
  char line[64 + 24 * (N_TOTALS + M4_N_CLASSES)];
  size_t k, j;
  (void)id, (void)data;
  for (k = 0; k < n_snapshots; ++k) {
    int used = snprintf(line, sizeof line, "mark");
    for (j = 0; j < N_TOTALS + M4_N_CLASSES; ++j)
      used += snprintf(line + used, sizeof line - (size_t)used, " %" PRIu64, snapshots[k * (N_TOTALS + M4_N_CLASSES) + j]);
    snprintf(line + used, sizeof line - (size_t)used, "\n");
    qemu_plugin_outs(line);
  }
  free(snapshots);
  while (blocks) {
    block *next = blocks->chain;
    free(blocks);
    blocks = next;
  }
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc,
                                                                char **argv) {
  int i;
  if (!info || strcmp(info->target_name, "arm") != 0) return 1;
  for (i = 0; i < argc; ++i)
    if (strncmp(argv[i], "marker=", 7) == 0) marker = strtoull(argv[i] + 7, NULL, 16) & ~(uint64_t)1; /* Thumb bit */
  if (marker == UINT64_MAX) return 1;
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
  qemu_plugin_register_atexit_cb(id, at_exit, NULL);
  return 0;
}
