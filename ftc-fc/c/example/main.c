/*
 * The octoftc controller in a 1 kHz loop: what a flight controller's rate task does with
 * libftc_fc.a. Start here: replace the board_* functions (board.h) with your drivers.
 *
 *   init once from the gains blob `synth export` wrote (octoftc_gains.c), for this airframe;
 *   every tick: read the state, octoftc_step, write the motors (on a refusal the library has
 *   written the last command: decide whether to hand over to your own controller);
 *   every 250 ms: log the fault estimates.
 *
 * On QEMU the "board" is a vehicle at rest whose roll sensor gets a +0.25 rad bias at 1 s
 * (a miscalibrated attitude estimate) and which sends one NaN sample at 1.5 s; the program
 * exits 0 when the estimated roll-sensor fault has converged to the bias within 10 %.
 */
#include <math.h>
#include <stdio.h>

#include "board.h"
#include "octoftc_fc.h"
#include "octoftc_gains.h"

#define RATE_HZ 1000
#define STEPS 4000

/* The controller's whole state: static storage, no heap. */
static octoftc_ctx controller;

/* The airframe this firmware flies (SPEC section 2's octorotor): octoftc_init refuses gains
 * designed for any other. */
static const octoftc_airframe AIRFRAME = {
    .m = 1.64, .g = 9.81, .ixx = 0.044, .iyy = 0.044, .izz = 0.088, .jr = 9e-5,
    .b = 1e-5, .d = 3e-7, .l = 0.4, .omega_max = 800.0, .tau_motor = 0.0, .geometry = 0,
};

int main(void) {
    if (octoftc_abi_version() != OCTOFTC_ABI_VERSION) {
        printf("libftc_fc.a is ABI %u, the header %u\n", (unsigned)octoftc_abi_version(),
               (unsigned)OCTOFTC_ABI_VERSION);
        board_exit(1);
    }
    /* Gains for another airframe are refused: a 1.8 kg frame is not this one. */
    octoftc_airframe heavier = AIRFRAME;
    heavier.m = 1.8;
    octoftc_status status = octoftc_init(&controller, octoftc_gains, octoftc_gains_len, &heavier,
                                         0, 1.0 / RATE_HZ, NULL);
    printf("init for a 1.8 kg airframe: %s\n", octoftc_status_name(status));

    octoftc_tunables tunables;
    octoftc_tunables_default(&tunables);
    tunables.use_builtin_reference = 0; /* the flight stack's setpoints, below */
    status = octoftc_init(&controller, octoftc_gains, octoftc_gains_len, &AIRFRAME,
                          0 /* proposed FTC */, 1.0 / RATE_HZ, &tunables);
    if (status != OCTOFTC_STATUS_OK) {
        printf("init: %s\n", octoftc_status_name(status));
        board_exit(1);
    }
    printf("controller ready: %u-byte context, %u-byte gains blob\n",
           (unsigned)sizeof controller, (unsigned)octoftc_gains_len);

    board_start_tick(RATE_HZ);
    const double reference[4] = {0.0, 0.0, 0.0, 0.0}; /* hold x, y, z, psi */
    unsigned refused = 0;
    octoftc_outputs out;
    for (unsigned k = 0; k < STEPS; k++) {
        board_wait_tick();
        double t = (double)k / RATE_HZ;
        double y[12], omega[8];
        board_read_state(t, y);
        status = octoftc_step(&controller, t, y, reference, omega);
        board_write_motors(omega);
        if (status != OCTOFTC_STATUS_OK) {
            refused++;
            printf("t = %.3f s: %s (input %u), rotor commands held\n", t,
                   octoftc_status_name(status), (unsigned)octoftc_last_input(&controller));
        }
        if (k % 250 == 0 && octoftc_get_outputs(&controller, &out) == OCTOFTC_STATUS_OK) {
            printf("t = %.3f s  thrust %.3f N  fa_hat = [%+.4f %+.4f %+.4f %+.4f]  "
                   "fs_hat = [%+.4f %+.4f %+.4f %+.4f]\n",
                   out.t, out.thrust, out.fa_hat[0], out.fa_hat[1], out.fa_hat[2], out.fa_hat[3],
                   out.fs_hat[0], out.fs_hat[1], out.fs_hat[2], out.fs_hat[3]);
        }
    }
    octoftc_get_outputs(&controller, &out);
    double roll_fault = out.fs_hat[1];
    int converged = fabs(roll_fault - 0.25) < 0.025 && refused == 1;
    printf("estimated roll-sensor fault %.4f rad (injected 0.25), %u step(s) refused: %s\n",
           roll_fault, refused, converged ? "ok" : "FAILED");
    board_exit(converged ? 0 : 1);
}
