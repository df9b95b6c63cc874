/* navigator.c: see navigator.h. */
#include "navigator.h"

#include <math.h>

#define PI_F 3.14159265358979f

static float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

/* Angle wrapped into [-pi, pi). */
static float wrapf(float a)
{
    a = fmodf(a + PI_F, 2.0f * PI_F);
    if (a < 0.0f) a += 2.0f * PI_F;
    return a - PI_F;
}

nav_command navigator_step(nav_state *state, const nav_sensors *s)
{
    nav_command c;
    float *in = c.in;
    const float df = clampf(s->front / NAV_RAY_RANGE, 0.0f, 1.0f);
    const float dlf = clampf(s->left / NAV_RAY_RANGE, 0.0f, 1.0f);
    const float drf = clampf(s->right / NAV_RAY_RANGE, 0.0f, 1.0f);
    /* AngleGoal: the goal's bearing relative to the heading, / pi, negative on the left. */
    const float angle_goal = -wrapf(atan2f(s->goal_y - s->y, s->goal_x - s->x) - s->theta) / PI_F;
    float nearest;

    /* Turn: 0 in the open; near an obstacle, the side towards the goal, kept while the front
       reading stays on the same obstacle. */
    if (df >= NAV_TURN_DISTANCE) {
        state->turn = 0.0f;
    } else if (!(state->turn != 0.0f && s->front_obstacle >= 0 && s->front_obstacle == state->turn_obstacle)) {
        if (angle_goal < 0.0f) state->turn = -1.0f;
        else if (angle_goal > 0.0f) state->turn = 1.0f;
        else state->turn = dlf > drf ? -1.0f : 1.0f;
    }
    state->turn_obstacle = s->front_obstacle;

    in[IAOFC_BARN_IN_DISTANCEFRONT] = df;
    in[IAOFC_BARN_IN_DISTANCEFRONTLEFT] = dlf;
    in[IAOFC_BARN_IN_DISTANCEFRONTRIGHT] = drf;
    in[IAOFC_BARN_IN_ANGLEGOAL] = angle_goal;
    in[IAOFC_BARN_IN_TURN] = state->turn;
    in[IAOFC_BARN_IN_DISTANCEGOAL] = clampf(s->goal_fraction, 0.0f, 1.0f);

    c.status = iaofc_barn_evaluate_ws(&state->ws, in, &c.steer);
    if (c.status != 0) { /* a NaN reading: stop rather than act on it */
        c.v = c.omega = 0.0f;
        return c;
    }
    nearest = df < dlf ? df : dlf;
    nearest = nearest < drf ? nearest : drf;
    c.v = NAV_V_MAX * clampf(nearest / NAV_SLOW_DISTANCE, NAV_MIN_FRACTION, 1.0f);
    c.omega = -c.steer * NAV_OMEGA_MAX;
    return c;
}
