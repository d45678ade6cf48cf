/* board.h on a PC: no timer (the loop runs as fast as it can), stdout, exit(). */
#include <stdlib.h>

#include "../example/board.h"
#include "../example/board_sim.h"

void board_start_tick(unsigned hz) { (void)hz; }
void board_wait_tick(void) {}
void board_read_state(double t, double y[12]) { board_sim_state(t, y); }
void board_write_motors(const double omega[8]) { (void)omega; }
void board_exit(int code) { exit(code); }
