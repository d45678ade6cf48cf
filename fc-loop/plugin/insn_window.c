/*
 * A TCG plugin that counts the guest instructions executed between two addresses, once per
 * pass: `-plugin libinsn_window.so,begin=0x...,end=0x...,out=FILE` writes one little-endian
 * u64 per window (the instructions from the start of the translation block at `begin` to the
 * start of the block at `end`) to FILE when QEMU exits.
 *
 * Every block adds its instruction count to a counter inline (no call per instruction); the
 * blocks at `begin` and `end` also call back, to read the counter. A block runs to its end
 * unless an exception leaves it, and nothing between the markers raises one (no semihosting,
 * no interrupt is enabled in the firmware), so the count is exact. The blocks at the markers
 * are the marker functions' first blocks (function entries start blocks); their own few
 * instructions are measured once by an empty window and subtracted by the caller.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qemu_plugin_api.h"

QEMU_PLUGIN_EXPORT int qemu_plugin_version = 1;

static uint64_t executed;
static uint64_t window_start;
static int in_window;
static uint64_t begin_address, end_address;
static const char *out_path;
static uint64_t *counts;
static size_t count_len, count_cap;
static int failed;

static void at_begin(unsigned int vcpu, void *userdata) {
    (void)vcpu;
    (void)userdata;
    window_start = executed;
    in_window = 1;
}

static void at_end(unsigned int vcpu, void *userdata) {
    (void)vcpu;
    (void)userdata;
    if (!in_window) {
        return;
    }
    in_window = 0;
    if (count_len == count_cap) {
        size_t cap = count_cap ? 2 * count_cap : 1 << 16;
        uint64_t *grown = realloc(counts, cap * sizeof *counts);
        if (!grown) {
            failed = 1;
            return;
        }
        counts = grown;
        count_cap = cap;
    }
    counts[count_len++] = executed - window_start;
}

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb *tb) {
    (void)id;
    uint64_t vaddr = qemu_plugin_tb_vaddr(tb);
    /* The callbacks first: they read the counter before this block adds to it. */
    if (vaddr == begin_address) {
        qemu_plugin_register_vcpu_tb_exec_cb(tb, at_begin, QEMU_PLUGIN_CB_NO_REGS, NULL);
    } else if (vaddr == end_address) {
        qemu_plugin_register_vcpu_tb_exec_cb(tb, at_end, QEMU_PLUGIN_CB_NO_REGS, NULL);
    }
    qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &executed,
                                             qemu_plugin_tb_n_insns(tb));
}

static void plugin_exit(qemu_plugin_id_t id, void *userdata) {
    (void)id;
    (void)userdata;
    FILE *f = fopen(out_path, "wb");
    int ok = f && !failed;
    for (size_t i = 0; ok && i < count_len; i++) {
        unsigned char le[8];
        for (int b = 0; b < 8; b++) {
            le[b] = (unsigned char)(counts[i] >> (8 * b));
        }
        ok = fwrite(le, 1, 8, f) == 8;
    }
    if (f) {
        ok = (fclose(f) == 0) && ok;
    }
    char line[160];
    snprintf(line, sizeof line, "insn_window: %zu windows, %" PRIu64 " instructions in all%s\n",
             count_len, executed, ok ? "" : " (FAILED to write the counts)");
    qemu_plugin_outs(line);
}

static int parse_address(const char *text, uint64_t *out) {
    char *end;
    unsigned long long v = strtoull(text, &end, 0);
    if (end == text || *end != '\0') {
        return 0;
    }
    /* A Thumb function's symbol has bit 0 set; its code starts at the even address. */
    *out = (uint64_t)v & ~(uint64_t)1;
    return 1;
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc,
                                           char **argv) {
    (void)info;
    int have_begin = 0, have_end = 0;
    for (int i = 0; i < argc; i++) {
        if (strncmp(argv[i], "begin=", 6) == 0) {
            have_begin = parse_address(argv[i] + 6, &begin_address);
        } else if (strncmp(argv[i], "end=", 4) == 0) {
            have_end = parse_address(argv[i] + 4, &end_address);
        } else if (strncmp(argv[i], "out=", 4) == 0) {
            out_path = argv[i] + 4;
        } else {
            fprintf(stderr, "insn_window: unknown argument %s\n", argv[i]);
            return -1;
        }
    }
    if (!have_begin || !have_end || !out_path || begin_address == end_address) {
        fprintf(stderr, "insn_window: needs begin=ADDRESS,end=ADDRESS,out=FILE\n");
        return -1;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
    qemu_plugin_register_atexit_cb(id, plugin_exit, NULL);
    return 0;
}
