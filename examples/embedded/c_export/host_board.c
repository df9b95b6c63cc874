/* host_board.c: board.h on a computer, to try the loop without a robot. Each line of stdin is
   one period's readings: front left right front_obstacle x y theta goal_x goal_y goal_fraction;
   each command is printed as "v omega". */
#include <stdio.h>

#include "board.h"

static int done;

void board_init(void) {}
void board_wait_next_period(void) {} /* a real board waits for its 50 ms timer here */

int board_read_sensors(nav_sensors *s)
{
    if (scanf("%f %f %f %d %f %f %f %f %f %f", &s->front, &s->left, &s->right, &s->front_obstacle, &s->x,
              &s->y, &s->theta, &s->goal_x, &s->goal_y, &s->goal_fraction) != 10) {
        done = 1;
        return 1;
    }
    return 0;
}

void board_command(float v, float omega)
{
    if (!done) printf("%.9g %.9g\n", v, omega);
}

int board_should_stop(void) { return done; }
