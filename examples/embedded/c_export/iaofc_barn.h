/* iaofc_barn.h: interval type-2 Mamdani system 'IAO-tuned Table 1, BARN', exported by iaofc 0.1.0
   (FuzzySystem.export_c / `iaofc export-c`). Generated code: regenerate rather than edit.

   Plain C99, no dependency beyond <math.h> (link with -lm), no heap, no global mutable state,
   no recursion: every call is reentrant and thread-safe.

   Return value of every evaluate function:
     0       success;
     i (> 0) input i - 1 (0-based index IAOFC_BARN_IN_...) is NaN or infinite: nothing is evaluated
             and every output is set to the middle of its range (the value for "no rule fired");
             the library raises ValueError for such inputs instead.
   Inputs outside their range are used as given (not clipped), as in the library.
   Computation is in float. */
#ifndef IAOFC_BARN_H_
#define IAOFC_BARN_H_

#ifdef __cplusplus
extern "C" {
#endif

typedef float iaofc_barn_real;

#define IAOFC_BARN_NUM_INPUTS 6
#define IAOFC_BARN_NUM_OUTPUTS 1
#define IAOFC_BARN_NUM_RULES 25

/* Input indices (in[]), with each input's range. */
#define IAOFC_BARN_IN_DISTANCEFRONT 0 /* 'DistanceFront' in [0, 1] */
#define IAOFC_BARN_IN_DISTANCEFRONTLEFT 1 /* 'DistanceFrontLeft' in [0, 1] */
#define IAOFC_BARN_IN_DISTANCEFRONTRIGHT 2 /* 'DistanceFrontRight' in [0, 1] */
#define IAOFC_BARN_IN_ANGLEGOAL 3 /* 'AngleGoal' in [-1, 1] */
#define IAOFC_BARN_IN_TURN 4 /* 'Turn' in [-1, 1] */
#define IAOFC_BARN_IN_DISTANCEGOAL 5 /* 'DistanceGoal' in [0, 1] */
/* Output indices (out[], y_l[], y_r[]). */
#define IAOFC_BARN_OUT_STEER 0 /* 'Steer' in [-1, 1] */

/* Scratch memory of one evaluation (its size is a compile-time constant). The plain entry
   points keep one on the stack; the _ws variants take one the caller owns (static storage
   on a small stack, or one per thread). After an evaluation it holds the intermediate results. */
typedef struct {
    iaofc_barn_real mu_lo[17], mu_up[17]; /* lower/upper membership of each input term */
    iaofc_barn_real fire_lo[25], fire_up[25]; /* firing interval of each rule */
    iaofc_barn_real group_lo[10], group_up[10]; /* firing per output curve (term, NOT term) */
    int item_curve[25]; /* the clipped curves of one output ... */
    iaofc_barn_real item_lo[25], item_up[25]; /* ... and their firing */
    iaofc_barn_real agg_lo[101], agg_up[101]; /* aggregated lower/upper set on the grid */
} iaofc_barn_workspace;

/* out[o] = the crisp output o for the inputs in[] ((y_l + y_r) / 2 after type reduction). */
int iaofc_barn_evaluate(const iaofc_barn_real in[IAOFC_BARN_NUM_INPUTS], iaofc_barn_real out[IAOFC_BARN_NUM_OUTPUTS]);
/* [y_l[o], y_r[o]]: the type-reduced interval of output o. */
int iaofc_barn_evaluate_interval(const iaofc_barn_real in[IAOFC_BARN_NUM_INPUTS], iaofc_barn_real y_l[IAOFC_BARN_NUM_OUTPUTS],
                                 iaofc_barn_real y_r[IAOFC_BARN_NUM_OUTPUTS]);
/* The same with a caller-owned workspace. */
int iaofc_barn_evaluate_ws(iaofc_barn_workspace *ws, const iaofc_barn_real in[IAOFC_BARN_NUM_INPUTS], iaofc_barn_real out[IAOFC_BARN_NUM_OUTPUTS]);
int iaofc_barn_evaluate_interval_ws(iaofc_barn_workspace *ws, const iaofc_barn_real in[IAOFC_BARN_NUM_INPUTS],
                                    iaofc_barn_real y_l[IAOFC_BARN_NUM_OUTPUTS], iaofc_barn_real y_r[IAOFC_BARN_NUM_OUTPUTS]);

/* Names, for logs: iaofc_barn_input_names[i], iaofc_barn_output_names[o]. */
extern const char *const iaofc_barn_input_names[6];
extern const char *const iaofc_barn_output_names[1];

#ifdef __cplusplus
}
#endif

#endif /* IAOFC_BARN_H_ */
