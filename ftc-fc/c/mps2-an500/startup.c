/*
 * Reset and vectors for QEMU's mps2-an500 (Cortex-M7 with a double-precision FPU): enable the
 * FPU, copy .data, zero .bss, run newlib's constructors, call main. Semihosting (newlib's
 * librdimon) carries printf and exit to QEMU.
 */
#include <stdint.h>
#include <stdlib.h>

extern uint32_t __etext, __data_start__, __data_end__, __bss_start__, __bss_end__;
extern uint32_t __stack_top;
extern int main(void);
extern void __libc_init_array(void);
extern void initialise_monitor_handles(void);
void Reset_Handler(void);
void SysTick_Handler(void);

/* A fault is a bug: leave QEMU with a code the test sees. */
static void Fault_Handler(void) { exit(3); }

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(&__stack_top),
    Reset_Handler,
    Fault_Handler, /* NMI */
    Fault_Handler, /* HardFault */
    Fault_Handler, /* MemManage */
    Fault_Handler, /* BusFault */
    Fault_Handler, /* UsageFault */
    0, 0, 0, 0,
    Fault_Handler, /* SVCall */
    Fault_Handler, /* DebugMon */
    0,
    Fault_Handler, /* PendSV */
    SysTick_Handler,
};

#define CPACR (*(volatile uint32_t *)0xE000ED88u)

void Reset_Handler(void) {
    /* CP10 and CP11 (the FPU) full access, before any floating-point instruction. */
    CPACR |= 0xFu << 20;
    __asm volatile("dsb\n isb" ::: "memory");
    uint32_t *src = &__etext, *dst = &__data_start__;
    while (dst < &__data_end__) {
        *dst++ = *src++;
    }
    for (dst = &__bss_start__; dst < &__bss_end__; dst++) {
        *dst = 0;
    }
    initialise_monitor_handles();
    __libc_init_array();
    exit(main());
}

/* What crti.o would define (no start files here): newlib's __libc_init_array calls them. */
void _init(void) {}
void _fini(void) {}
