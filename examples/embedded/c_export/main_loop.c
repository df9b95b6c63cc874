/* main_loop.c: a 20 Hz control loop skeleton: read sensors -> evaluate the exported controller
   -> command. Everything robot-specific is behind board.h. */
#include "board.h"

int main(void)
{
    static nav_state state; /* zeroed: Turn 0, no obstacle; holds the controller's workspace */
    nav_sensors s;
    nav_command c;
    board_init();
    while (!board_should_stop()) {
        board_wait_next_period();
        if (board_read_sensors(&s) != 0) {
            board_command(0.0f, 0.0f);
            continue;
        }
        c = navigator_step(&state, &s); /* well under a millisecond on a Cortex-M4F */
        board_command(c.v, c.omega);
    }
    board_command(0.0f, 0.0f);
    return 0;
}
