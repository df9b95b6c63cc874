/* board.h: what the control loop needs from the board support package. Implement these for
   your robot (timer, sensor drivers, motor driver); host_board.c is a stand-in that reads
   readings from stdin and prints the commands. */
#ifndef BOARD_H_
#define BOARD_H_

#include "navigator.h"

void board_init(void);
/* Blocks until the next control period starts (a 50 ms timer tick: 20 Hz). */
void board_wait_next_period(void);
/* Fills s with this period's readings; non-zero if they are not available (the loop then stops
   the robot for this period). */
int board_read_sensors(nav_sensors *s);
/* Sends the velocity command (m/s, rad/s; omega > 0 turns left) to the motor driver. */
void board_command(float v, float omega);
/* Non-zero when the loop should end (goal reached, stop button, end of input). */
int board_should_stop(void);

#endif
