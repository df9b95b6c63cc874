/* navigator.h: one control step of the BARN-tuned fuzzy controller on a robot: sensor
   readings in SI units -> the controller's six normalised inputs -> the exported controller
   (iaofc_barn.c) -> a velocity command. Pure C99, no heap, no globals: the caller owns the
   state (Turn's memory) and calls navigator_step at the control rate (20 Hz). The constants are
   the options the controller was tuned and reported with (python/iaofc/data/barn/iaofc_barn.json;
   docs/sim.md, "Controller inputs" and "Fuzzy controller"). */
#ifndef NAVIGATOR_H_
#define NAVIGATOR_H_

#include "iaofc_barn.h"

#define NAV_RAY_RANGE 5.0f      /* m: readings are normalised by it (ray_range) */
#define NAV_SECTOR_DEG 55.0f    /* the left/right sectors are centred at +-55 deg (ray_angle_deg) */
#define NAV_V_MAX 2.0f          /* m/s */
#define NAV_OMEGA_MAX 2.0f      /* rad/s */
#define NAV_SLOW_DISTANCE 0.4f  /* speed law: v = v_max clamp(min(DF, DLF, DRF) / slow, min_fraction, 1) */
#define NAV_MIN_FRACTION 0.0f
#define NAV_TURN_DISTANCE 0.6f  /* Turn is 0 while DistanceFront >= 0.6 */

/* What the robot measures each period. */
typedef struct {
    float front, left, right; /* m: nearest obstacle in the front sector and the sectors centred at
                                 +55 deg (left) and -55 deg (right); >= NAV_RAY_RANGE if none */
    int front_obstacle;       /* an id of the obstacle the front reading hits (-1: none); Turn
                                 keeps its side while it stays the same obstacle */
    float x, y, theta;        /* m, m, rad: the robot's pose */
    float goal_x, goal_y;     /* m: the goal (or the look-ahead point of a global path) */
    float goal_fraction;      /* DistanceGoal in [0, 1]: distance (or path) left / at the start */
} nav_sensors;

/* What navigator_step remembers between periods (zero it once: nav_state s = {0}). */
typedef struct {
    float turn;
    int turn_obstacle;
    iaofc_barn_workspace ws; /* the controller's scratch memory, here rather than on the stack */
} nav_state;

typedef struct {
    float v, omega;  /* m/s, rad/s (omega > 0 turns left) */
    float steer;     /* the controller's output Steer in [-1, 1] (negative = turn left) */
    float in[IAOFC_BARN_NUM_INPUTS];  /* the normalised inputs it was given */
    int status;      /* the controller's return code: 0, or the 1-based index of a NaN input */
} nav_command;

/* One control step. A NaN reading makes status non-zero and commands a stop. */
nav_command navigator_step(nav_state *state, const nav_sensors *s);

#endif
