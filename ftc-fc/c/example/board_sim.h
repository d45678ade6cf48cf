/* The example's stand-in for an estimator (shared by both boards): a vehicle at rest, with a
 * +0.25 rad roll-sensor bias from t = 1 s and one NaN sample at t = 1.5 s. */
#ifndef BOARD_SIM_H
#define BOARD_SIM_H

static inline void board_sim_state(double t, double y[12]) {
    for (int i = 0; i < 12; i++) {
        y[i] = 0.0;
    }
    if (t >= 1.0) {
        y[3] = 0.25;
    }
    if (t == 1.5) {
        y[4] = __builtin_nan("");
    }
}

#endif
