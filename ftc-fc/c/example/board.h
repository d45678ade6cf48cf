/*
 * What the example needs from a board: a 1 kHz tick, the estimator's state, the motors and a
 * log. board_mps2.c implements it on QEMU's mps2-an500 (Cortex-M7), board_host.c on a PC;
 * on a flight controller these are your drivers (docs/flight-controller.md maps the state to
 * PX4's and ArduPilot's estimator outputs).
 */
#ifndef BOARD_H
#define BOARD_H

/* Starts the periodic tick (Hz). */
void board_start_tick(unsigned hz);
/* Sleeps until the next tick. */
void board_wait_tick(void);
/* The state at time t (s), in the controller's order: x y z (m), phi theta psi (rad),
 * their rates: x' y' z' (m/s), p q r (rad/s). */
void board_read_state(double t, double y[12]);
/* Sends the 8 rotor speed commands (rad/s) to the ESCs. */
void board_write_motors(const double omega[8]);
/* Leaves the program with an exit code (semihosting on QEMU). */
void board_exit(int code) __attribute__((noreturn));

#endif
