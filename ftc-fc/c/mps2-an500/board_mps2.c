/* board.h on QEMU's mps2-an500: SysTick for the tick (25 MHz core clock), semihosting exit. */
#include <stdint.h>
#include <stdlib.h>

#include "../example/board.h"
#include "../example/board_sim.h"

#define CORE_CLOCK_HZ 25000000u
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

static volatile uint32_t ticks;

void SysTick_Handler(void) { ticks++; }

void board_start_tick(unsigned hz) {
    SYST_RVR = CORE_CLOCK_HZ / hz - 1u;
    SYST_CVR = 0;
    SYST_CSR = 7u; /* core clock, interrupt, enable */
}

void board_wait_tick(void) {
    uint32_t seen = ticks;
    while (ticks == seen) {
        __asm volatile("wfi");
    }
}

void board_read_state(double t, double y[12]) { board_sim_state(t, y); }
void board_write_motors(const double omega[8]) { (void)omega; }
void board_exit(int code) { exit(code); }
