/* iaofc_barn.c: interval type-2 Mamdani system 'IAO-tuned Table 1, BARN', exported by iaofc 0.1.0.
   Methods: AND min, OR max, implication min, aggregation max,
   101-point output grid, type reduction karnikmendel.
   The steps follow cpp/iaofc/fuzzy/fuzzy_system.cpp (see docs/fuzzy.md). */
#include "iaofc_barn.h"

#include <math.h>

typedef iaofc_barn_real real;

#define R_EXP(v) expf(v)
#define R_POW(a, b) powf(a, b)
#define R_FABS(v) fabsf(v)
#define ZERO ((real)0)
#define ONE ((real)1)
#define TWO ((real)2)
#define HALF ((real)0.5)
#define MIN(a, b) ((b) < (a) ? (b) : (a))
#define MAX(a, b) ((a) < (b) ? (b) : (a))

const char *const iaofc_barn_input_names[6] = {"DistanceFront", "DistanceFrontLeft", "DistanceFrontRight", "AngleGoal", "Turn", "DistanceGoal"};
const char *const iaofc_barn_output_names[1] = {"Steer"};

/* ---- Inputs: membership functions ---- */

enum shape { SHAPE_GAUSS, SHAPE_TRI, SHAPE_SIG };

/* An input term: its upper MF (shape, MATLAB-order parameters), and the lower MF
   LMF = scale * max(0, (UMF - lag) * inv_lag) with lag_left left of the core [core_left,
   core_right] and lag_right right of it; inv = 1 / (1 - lag). */
typedef struct {
    enum shape shape;
    real p[4];
    real scale, lag_left, lag_right, core_left, core_right, inv_left, inv_right;
} input_term;

/* Input term indices (mu_lo[], mu_up[]), input by input. */
enum input_term_index {
    T_DISTANCEFRONT_LOW = 0,           /* DistanceFront is Low */
    T_DISTANCEFRONT_MEDIUM = 1,        /* DistanceFront is Medium */
    T_DISTANCEFRONT_LARGE = 2,         /* DistanceFront is Large */
    T_DISTANCEFRONTLEFT_SMALL = 3,     /* DistanceFrontLeft is Small */
    T_DISTANCEFRONTLEFT_MEDIUM = 4,    /* DistanceFrontLeft is Medium */
    T_DISTANCEFRONTRIGHT_SMALL = 5,    /* DistanceFrontRight is Small */
    T_DISTANCEFRONTRIGHT_MEDIUM = 6,   /* DistanceFrontRight is Medium */
    T_ANGLEGOAL_NEGATIVE = 7,          /* AngleGoal is Negative */
    T_ANGLEGOAL_NO = 8,                /* AngleGoal is No */
    T_ANGLEGOAL_POSITIVE = 9,          /* AngleGoal is Positive */
    T_ANGLEGOAL_MORENEGATIVE = 10,     /* AngleGoal is MoreNegative */
    T_ANGLEGOAL_MOREPOSITIVE = 11,     /* AngleGoal is MorePositive */
    T_TURN_LEFT = 12,                  /* Turn is Left */
    T_TURN_RIGHT = 13,                 /* Turn is Right */
    T_DISTANCEGOAL_LOW = 14,           /* DistanceGoal is Low */
    T_DISTANCEGOAL_MEDIUM = 15,        /* DistanceGoal is Medium */
    T_DISTANCEGOAL_HIGH = 16,          /* DistanceGoal is High */
    NUM_INPUT_TERMS = 17
};

static const input_term INPUT_TERMS[NUM_INPUT_TERMS] = {
    /* T_DISTANCEFRONT_LOW: gaussmf [0.03777779925714189, -0.03446307397639817], lower scale 1, lag [0.239252, 0.239252] */
    {SHAPE_GAUSS, {0.0377778001f, -0.0344630741f, 0.0f, 0.0f}, 1.0f, 0.239251867f, 0.239251867f,
     -0.0344630741f, -0.0344630741f, 1.31449556f, 1.31449556f},
    /* T_DISTANCEFRONT_MEDIUM: gaussmf [0.052738307644928234, 0.17968100488654182], lower scale 0.995253, lag [0.200849, 0.200849] */
    {SHAPE_GAUSS, {0.0527383089f, 0.179681003f, 0.0f, 0.0f}, 0.995253026f, 0.200849384f, 0.200849384f,
     0.179681003f, 0.179681003f, 1.25132859f, 1.25132859f},
    /* T_DISTANCEFRONT_LARGE: sigmf [22.39016301602914, 0.3747214777060094], lower scale 1, lag [0.230188, 0.230188] */
    {SHAPE_SIG, {22.3901634f, 0.374721467f, 0.0f, 0.0f}, 1.0f, 0.230187938f, 0.230187938f,
     INFINITY, INFINITY, 1.29901838f, 1.29901838f},
    /* T_DISTANCEFRONTLEFT_SMALL: gaussmf [0.026195678158620648, 0.026800731641259328], lower scale 1, lag [0.254413, 0.254413] */
    {SHAPE_GAUSS, {0.0261956789f, 0.0268007312f, 0.0f, 0.0f}, 1.0f, 0.254412889f, 0.254412889f,
     0.0268007312f, 0.0268007312f, 1.34122491f, 1.34122491f},
    /* T_DISTANCEFRONTLEFT_MEDIUM: gaussmf [0.03339427265360629, 0.026410975529930977], lower scale 0.988506, lag [0.214886, 0.214886] */
    {SHAPE_GAUSS, {0.0333942734f, 0.0264109764f, 0.0f, 0.0f}, 0.988505542f, 0.214885503f, 0.214885503f,
     0.0264109764f, 0.0264109764f, 1.27369952f, 1.27369952f},
    /* T_DISTANCEFRONTRIGHT_SMALL: gaussmf [0.022211763338485284, -0.0020796942174706973], lower scale 1, lag [0.193048, 0.193048] */
    {SHAPE_GAUSS, {0.022211764f, -0.0020796943f, 0.0f, 0.0f}, 1.0f, 0.193047896f, 0.193047896f,
     -0.0020796943f, -0.0020796943f, 1.23923087f, 1.23923087f},
    /* T_DISTANCEFRONTRIGHT_MEDIUM: gaussmf [0.03710032930753838, 0.06255391027587179], lower scale 0.958598, lag [0.214533, 0.214533] */
    {SHAPE_GAUSS, {0.03710033f, 0.0625539124f, 0.0f, 0.0f}, 0.958598018f, 0.214532778f, 0.214532778f,
     0.0625539124f, 0.0625539124f, 1.27312756f, 1.27312756f},
    /* T_ANGLEGOAL_NEGATIVE: gaussmf [0.07976371960355697, -0.15852440230294493], lower scale 0.97232, lag [0.149386, 0.149386] */
    {SHAPE_GAUSS, {0.0797637179f, -0.158524409f, 0.0f, 0.0f}, 0.972320437f, 0.149386361f, 0.149386361f,
     -0.158524409f, -0.158524409f, 1.17562187f, 1.17562187f},
    /* T_ANGLEGOAL_NO: gaussmf [0.03768879936633554, 0.08701486764409652], lower scale 0.986785, lag [0.222726, 0.222726] */
    {SHAPE_GAUSS, {0.0376887992f, 0.0870148689f, 0.0f, 0.0f}, 0.986785173f, 0.222725973f, 0.222725973f,
     0.0870148689f, 0.0870148689f, 1.28654754f, 1.28654754f},
    /* T_ANGLEGOAL_POSITIVE: gaussmf [0.06991281025900377, 0.2626283361959483], lower scale 0.988779, lag [0.233615, 0.233615] */
    {SHAPE_GAUSS, {0.0699128136f, 0.262628347f, 0.0f, 0.0f}, 0.988779306f, 0.233614966f, 0.233614966f,
     0.262628347f, 0.262628347f, 1.30482721f, 1.30482721f},
    /* T_ANGLEGOAL_MORENEGATIVE: sigmf [-25.672469658068117, -0.47856043533804193], lower scale 0.994686, lag [0.188513, 0.188513] */
    {SHAPE_SIG, {-25.6724701f, -0.478560448f, 0.0f, 0.0f}, 0.99468565f, 0.188512683f, 0.188512683f,
     -INFINITY, -INFINITY, 1.23230517f, 1.23230517f},
    /* T_ANGLEGOAL_MOREPOSITIVE: sigmf [28.000701968069, 0.39001056433586306], lower scale 1, lag [0.192423, 0.192423] */
    {SHAPE_SIG, {28.0007019f, 0.390010566f, 0.0f, 0.0f}, 1.0f, 0.192423299f, 0.192423299f,
     INFINITY, INFINITY, 1.23827243f, 1.23827243f},
    /* T_TURN_LEFT: trimf [-1.8056474133300167, -0.961468924018988, -0.7411713690785727], lower scale 0.965167, lag [0.227462, 0.227462] */
    {SHAPE_TRI, {-1.80564737f, -0.961468935f, -0.74117136f, 0.0f}, 0.965167284f, 0.227462351f, 0.227462351f,
     -0.961468935f, -0.961468935f, 1.29443526f, 1.29443526f},
    /* T_TURN_RIGHT: trimf [0.5825358659976072, 1.1242875593777761, 1.6431606888033807], lower scale 0.972932, lag [0.246047, 0.246047] */
    {SHAPE_TRI, {0.582535863f, 1.12428761f, 1.6431607f, 0.0f}, 0.972931564f, 0.246047467f, 0.246047467f,
     1.12428761f, 1.12428761f, 1.32634342f, 1.32634342f},
    /* T_DISTANCEGOAL_LOW: gaussmf [0.03544578180142833, 0.13092975019369327], lower scale 0.98501, lag [0.183102, 0.183102] */
    {SHAPE_GAUSS, {0.0354457833f, 0.130929753f, 0.0f, 0.0f}, 0.985009611f, 0.18310228f, 0.18310228f,
     0.130929753f, 0.130929753f, 1.22414351f, 1.22414351f},
    /* T_DISTANCEGOAL_MEDIUM: gaussmf [0.03217224142230197, 0.18667692823725285], lower scale 0.998795, lag [0.165832, 0.165832] */
    {SHAPE_GAUSS, {0.0321722403f, 0.186676934f, 0.0f, 0.0f}, 0.998795033f, 0.165832296f, 0.165832296f,
     0.186676934f, 0.186676934f, 1.19879973f, 1.19879973f},
    /* T_DISTANCEGOAL_HIGH: sigmf [24.871946907550733, 0.31846770300136895], lower scale 0.993972, lag [0.213304, 0.213304] */
    {SHAPE_SIG, {24.8719463f, 0.318467706f, 0.0f, 0.0f}, 0.993972063f, 0.213304222f, 0.213304222f,
     INFINITY, INFINITY, 1.27113938f, 1.27113938f},
};

/* Input i's terms are [INPUT_FIRST_TERM[i], INPUT_FIRST_TERM[i + 1]). */
static const int INPUT_FIRST_TERM[7] = {0, 3, 5, 7, 12, 14, 17};

/* gaussmf: exp(-((x - c) / sigma)^2 / 2). */
static real gauss(real x, real sigma, real c)
{
    const real d = (x - c) / sigma;
    return R_EXP(-HALF * d * d);
}

/* sigmf: 1 / (1 + exp(-a (x - c))). */
static real sig(real x, real a, real c)
{
    return ONE / (ONE + R_EXP(-a * (x - c)));
}

/* Upper membership of x in shape s with parameters p. */
static real upper_membership(enum shape s, const real *p, real x)
{
    switch (s) {
    case SHAPE_GAUSS: return gauss(x, p[0], p[1]);
    case SHAPE_TRI:
        if (x < p[1]) return x <= p[0] ? ZERO : (x - p[0]) / (p[1] - p[0]);
        if (x > p[1]) return x >= p[2] ? ZERO : (p[2] - x) / (p[2] - p[1]);
        return ONE;
    case SHAPE_SIG: return sig(x, p[0], p[1]);
    }
    return ZERO;
}

/* ---- Rules ---- */

/* A rule: its antecedents as input term indices (NOT(k): the complement [1 - UMF, 1 - LMF]),
   AND or OR, its weight, and per output the consequent in MATLAB's notation (t > 0: term t - 1,
   -t: NOT term t - 1, 0: none). */
#define NOT(k) (-(k) - 1)
#define MAX_ANTECEDENTS 2
typedef struct {
    int num_antecedents;
    int antecedent[MAX_ANTECEDENTS];
    int is_and;
    real weight;
    int consequent[1];
} rule;

static const rule RULES[25] = {
    /* 1. IF DistanceFrontLeft is Small THEN Steer is MoreRight (weight 1) */
    {1, {T_DISTANCEFRONTLEFT_SMALL}, 1, 1.0f, {5}},
    /* 2. IF DistanceFrontLeft is Medium THEN Steer is Right (weight 1) */
    {1, {T_DISTANCEFRONTLEFT_MEDIUM}, 1, 1.0f, {3}},
    /* 3. IF DistanceFrontRight is Small THEN Steer is MoreLeft (weight 1) */
    {1, {T_DISTANCEFRONTRIGHT_SMALL}, 1, 1.0f, {4}},
    /* 4. IF DistanceFrontRight is Medium THEN Steer is Left (weight 1) */
    {1, {T_DISTANCEFRONTRIGHT_MEDIUM}, 1, 1.0f, {1}},
    /* 5. IF DistanceFront is Low AND Turn is Left THEN Steer is MoreLeft (weight 1) */
    {2, {T_DISTANCEFRONT_LOW, T_TURN_LEFT}, 1, 1.0f, {4}},
    /* 6. IF DistanceFront is Medium AND Turn is Left THEN Steer is Left (weight 1) */
    {2, {T_DISTANCEFRONT_MEDIUM, T_TURN_LEFT}, 1, 1.0f, {1}},
    /* 7. IF DistanceFront is Large AND Turn is Left THEN Steer is Left (weight 1) */
    {2, {T_DISTANCEFRONT_LARGE, T_TURN_LEFT}, 1, 1.0f, {1}},
    /* 8. IF DistanceFront is Low AND Turn is Right THEN Steer is MoreRight (weight 1) */
    {2, {T_DISTANCEFRONT_LOW, T_TURN_RIGHT}, 1, 1.0f, {5}},
    /* 9. IF DistanceFront is Medium AND Turn is Right THEN Steer is Right (weight 1) */
    {2, {T_DISTANCEFRONT_MEDIUM, T_TURN_RIGHT}, 1, 1.0f, {3}},
    /* 10. IF DistanceFront is Large AND Turn is Right THEN Steer is Right (weight 1) */
    {2, {T_DISTANCEFRONT_LARGE, T_TURN_RIGHT}, 1, 1.0f, {3}},
    /* 11. IF AngleGoal is Negative AND DistanceGoal is Low THEN Steer is MoreLeft (weight 1) */
    {2, {T_ANGLEGOAL_NEGATIVE, T_DISTANCEGOAL_LOW}, 1, 1.0f, {4}},
    /* 12. IF AngleGoal is MoreNegative AND DistanceGoal is Low THEN Steer is MoreLeft (weight 1) */
    {2, {T_ANGLEGOAL_MORENEGATIVE, T_DISTANCEGOAL_LOW}, 1, 1.0f, {4}},
    /* 13. IF AngleGoal is No AND DistanceGoal is Low THEN Steer is No (weight 1) */
    {2, {T_ANGLEGOAL_NO, T_DISTANCEGOAL_LOW}, 1, 1.0f, {2}},
    /* 14. IF AngleGoal is Positive AND DistanceGoal is Low THEN Steer is MoreRight (weight 1) */
    {2, {T_ANGLEGOAL_POSITIVE, T_DISTANCEGOAL_LOW}, 1, 1.0f, {5}},
    /* 15. IF AngleGoal is MorePositive AND DistanceGoal is Low THEN Steer is MoreRight (weight 1) */
    {2, {T_ANGLEGOAL_MOREPOSITIVE, T_DISTANCEGOAL_LOW}, 1, 1.0f, {5}},
    /* 16. IF AngleGoal is Negative AND DistanceGoal is Medium THEN Steer is Left (weight 1) */
    {2, {T_ANGLEGOAL_NEGATIVE, T_DISTANCEGOAL_MEDIUM}, 1, 1.0f, {1}},
    /* 17. IF AngleGoal is MoreNegative AND DistanceGoal is Medium THEN Steer is No (weight 1) */
    {2, {T_ANGLEGOAL_MORENEGATIVE, T_DISTANCEGOAL_MEDIUM}, 1, 1.0f, {2}},
    /* 18. IF AngleGoal is No AND DistanceGoal is Medium THEN Steer is Right (weight 1) */
    {2, {T_ANGLEGOAL_NO, T_DISTANCEGOAL_MEDIUM}, 1, 1.0f, {3}},
    /* 19. IF AngleGoal is Positive AND DistanceGoal is Medium THEN Steer is MoreRight (weight 1) */
    {2, {T_ANGLEGOAL_POSITIVE, T_DISTANCEGOAL_MEDIUM}, 1, 1.0f, {5}},
    /* 20. IF AngleGoal is MorePositive AND DistanceGoal is High THEN Steer is Left (weight 1) */
    {2, {T_ANGLEGOAL_MOREPOSITIVE, T_DISTANCEGOAL_HIGH}, 1, 1.0f, {1}},
    /* 21. IF AngleGoal is Negative AND DistanceGoal is High THEN Steer is Left (weight 1) */
    {2, {T_ANGLEGOAL_NEGATIVE, T_DISTANCEGOAL_HIGH}, 1, 1.0f, {1}},
    /* 22. IF AngleGoal is MoreNegative AND DistanceGoal is High THEN Steer is No (weight 1) */
    {2, {T_ANGLEGOAL_MORENEGATIVE, T_DISTANCEGOAL_HIGH}, 1, 1.0f, {2}},
    /* 23. IF AngleGoal is No AND DistanceGoal is High THEN Steer is Right (weight 1) */
    {2, {T_ANGLEGOAL_NO, T_DISTANCEGOAL_HIGH}, 1, 1.0f, {3}},
    /* 24. IF AngleGoal is Positive AND DistanceGoal is High THEN Steer is Right (weight 1) */
    {2, {T_ANGLEGOAL_POSITIVE, T_DISTANCEGOAL_HIGH}, 1, 1.0f, {3}},
    /* 25. IF AngleGoal is MorePositive AND DistanceGoal is Medium THEN Steer is MoreLeft (weight 1) */
    {2, {T_ANGLEGOAL_MOREPOSITIVE, T_DISTANCEGOAL_MEDIUM}, 1, 1.0f, {4}},
};

/* ---- Outputs ---- */

/* Output 'Steer': its grid linspace(-1, 1, 101) and its terms' upper and lower MFs sampled on it. */
static const real OUT_STEER_GRID[101] = {
    -1.0f, -0.980000019f, -0.959999979f, -0.939999998f, -0.920000017f, -0.899999976f,
    -0.879999995f, -0.860000014f, -0.839999974f, -0.819999993f, -0.800000012f, -0.779999971f,
    -0.75999999f, -0.74000001f, -0.720000029f, -0.699999988f, -0.680000007f, -0.660000026f,
    -0.639999986f, -0.620000005f, -0.600000024f, -0.579999983f, -0.560000002f, -0.540000021f,
    -0.519999981f, -0.5f, -0.479999989f, -0.460000008f, -0.439999998f, -0.419999987f,
    -0.400000006f, -0.379999995f, -0.360000014f, -0.340000004f, -0.319999993f, -0.300000012f,
    -0.280000001f, -0.25999999f, -0.239999995f, -0.219999999f, -0.200000003f, -0.180000007f,
    -0.159999996f, -0.140000001f, -0.119999997f, -0.100000001f, -0.0799999982f, -0.0599999987f,
    -0.0399999991f, -0.0199999996f, 0.0f, 0.0199999996f, 0.0399999991f, 0.0599999987f,
    0.0799999982f, 0.100000001f, 0.119999997f, 0.140000001f, 0.159999996f, 0.180000007f,
    0.200000003f, 0.219999999f, 0.239999995f, 0.25999999f, 0.280000001f, 0.300000012f,
    0.319999993f, 0.340000004f, 0.360000014f, 0.379999995f, 0.400000006f, 0.419999987f,
    0.439999998f, 0.460000008f, 0.479999989f, 0.5f, 0.519999981f, 0.540000021f,
    0.560000002f, 0.579999983f, 0.600000024f, 0.620000005f, 0.639999986f, 0.660000026f,
    0.680000007f, 0.699999988f, 0.720000029f, 0.74000001f, 0.75999999f, 0.779999971f,
    0.800000012f, 0.819999993f, 0.839999974f, 0.860000014f, 0.879999995f, 0.899999976f,
    0.920000017f, 0.939999998f, 0.959999979f, 0.980000019f, 1.0f
};
static const real OUT_STEER_UPPER[5][101] = {
    /* Left: gaussmf [0.07928072218067865, -0.2139870750514225], lower scale 0.998749, lag [0.158606, 0.158606] */
    {4.52760065e-22f, 5.34867909e-21f, 5.92907295e-20f, 6.16721256e-19f, 6.01939539e-18f, 5.51288151e-17f,
    4.73768609e-16f, 3.82046079e-15f, 2.89086009e-14f, 2.05258052e-13f, 1.3675248e-12f, 8.54932878e-12f,
    5.01522816e-11f, 2.76064921e-10f, 1.42591483e-09f, 6.91095048e-09f, 3.14299591e-08f, 1.34125614e-07f,
    5.37082997e-07f, 2.01805506e-06f, 7.11518805e-06f, 2.35397383e-05f, 7.30766697e-05f, 0.000212871571f,
    0.000581859902f, 0.00149238552f, 0.00359174493f, 0.00811132416f, 0.017188577f, 0.034178257f,
    0.0637707785f, 0.111649133f, 0.183421761f, 0.282753646f, 0.409003854f, 0.555147529f,
    0.707051873f, 0.844998598f, 0.947594523f, 0.99712801f, 0.984557629f, 0.91220659f,
    0.793061972f, 0.646968126f, 0.495245427f, 0.35572952f, 0.239762455f, 0.15163669f,
    0.0899889693f, 0.0501113459f, 0.0261845253f, 0.0128385266f, 0.00590673555f, 0.00255000871f,
    0.00103299378f, 0.000392658985f, 0.000140053904f, 4.68745129e-05f, 1.47210949e-05f, 4.33815785e-06f,
    1.19958872e-06f, 3.1125856e-07f, 7.57830421e-08f, 1.73134893e-08f, 3.71158171e-09f, 7.4661255e-10f,
    1.40926729e-10f, 2.49605024e-11f, 4.14834746e-12f, 6.46932161e-13f, 9.46682172e-14f, 1.2999047e-14f,
    1.67486821e-15f, 2.02493761e-16f, 2.29722995e-17f, 2.44545195e-18f, 2.44273104e-19f, 2.2895705e-20f,
    2.01369729e-21f, 1.66186689e-22f, 1.28694539e-23f, 9.35159795e-25f, 6.37636824e-26f, 4.07964887e-27f,
    2.44925518e-28f, 1.37977142e-29f, 7.29360202e-31f, 3.61775225e-32f, 1.68382678e-33f, 7.35390242e-35f,
    3.01370091e-36f, 1.15889558e-37f, 4.181675e-39f, 1.41585796e-40f, 4.49816807e-42f, 1.34524653e-43f,
    4.20389539e-45f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* No: gaussmf [0.04737187654593243, 0.010447063596442516], lower scale 0.984252, lag [0.200369, 0.200369] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 3.22298647e-44f,
    1.15088643e-41f, 3.46658399e-39f, 8.73726498e-37f, 1.84263056e-34f, 3.25154638e-32f, 4.80098751e-30f,
    5.93143956e-28f, 6.13166729e-26f, 5.3037856e-24f, 3.83868299e-22f, 2.3247029e-20f, 1.17798998e-18f,
    4.99464558e-17f, 1.77197111e-15f, 5.26014304e-14f, 1.30655404e-12f, 2.7154768e-11f, 4.72230199e-10f,
    6.87148072e-09f, 8.36634655e-08f, 8.52334892e-07f, 7.2656353e-06f, 5.18233937e-05f, 0.00030929083f,
    0.00154453283f, 0.00645380979f, 0.0225644168f, 0.0660117045f, 0.161587119f, 0.330964535f,
    0.567211568f, 0.813387752f, 0.975975871f, 0.979872286f, 0.823168576f, 0.578624725f,
    0.340325236f, 0.167486653f, 0.0689691976f, 0.0237639751f, 0.00685128337f, 0.00165277475f,
    0.000333614065f, 5.63461072e-05f, 7.9629217e-06f, 9.41607368e-07f, 9.31657311e-08f, 7.71314479e-09f,
    5.34312872e-10f, 3.09705386e-11f, 1.50207212e-12f, 6.09567396e-14f, 2.06986307e-15f, 5.88098946e-17f,
    1.39813179e-18f, 2.78121613e-20f, 4.62924632e-22f, 6.44725368e-24f, 7.51325547e-26f, 7.32605984e-28f,
    5.97725373e-30f, 4.08057964e-32f, 2.33093895e-34f, 1.11411219e-36f, 4.45569892e-39f, 1.49098157e-41f,
    4.20389539e-44f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* Right: gaussmf [0.1035508429429302, 0.2997372288740229], lower scale 1, lag [0.165751, 0.165751] */
    {6.16026941e-35f, 6.8287277e-34f, 7.29254434e-33f, 7.50269908e-32f, 7.43627036e-31f, 7.10055012e-30f,
    6.53172641e-29f, 5.78846189e-28f, 4.94194086e-27f, 4.06472414e-26f, 3.22080025e-25f, 2.45864416e-24f,
    1.80811795e-23f, 1.28102315e-22f, 8.74352223e-22f, 5.74930067e-21f, 3.64202422e-20f, 2.22264335e-19f,
    1.30676029e-18f, 7.40152609e-18f, 4.03873879e-17f, 2.1230951e-16f, 1.07520753e-15f, 5.24583174e-15f,
    2.46567344e-14f, 1.1164929e-13f, 4.87052239e-13f, 2.04688892e-12f, 8.28728405e-12f, 3.23243168e-11f,
    1.2146345e-10f, 4.39704689e-10f, 1.53347168e-09f, 5.1521627e-09f, 1.66764114e-08f, 5.20013685e-08f,
    1.56216231e-07f, 4.52102284e-07f, 1.26051032e-06f, 3.38575342e-06f, 8.76119611e-06f, 2.18409059e-05f,
    5.24538191e-05f, 0.000121361998f, 0.000270512624f, 0.000580886786f, 0.00120169611f, 0.00239495304f,
    0.00459831255f, 0.00850548688f, 0.0151565047f, 0.0260194503f, 0.0430324748f, 0.0685636252f,
    0.105242305f, 0.155627415f, 0.221707836f, 0.304281235f, 0.402317077f, 0.512461185f,
    0.62885803f, 0.7434358f, 0.846707642f, 0.929014862f, 0.98199898f, 0.999996781f,
    0.981036901f, 0.92719537f, 0.844221354f, 0.740526497f, 0.625783443f, 0.509456038f,
    0.399565965f, 0.30190444f, 0.219760507f, 0.154109359f, 0.104113616f, 0.0677618459f,
    0.0424875915f, 0.0256648157f, 0.0149352811f, 0.00837313011f, 0.00452232128f, 0.00235306635f,
    0.00117952225f, 0.000569609576f, 0.000265001057f, 0.000118772827f, 5.12844563e-05f, 2.13330823e-05f,
    8.54910468e-06f, 3.300554e-06f, 1.22758684e-06f, 4.39862362e-07f, 1.51838023e-07f, 5.04944282e-08f,
    1.61772817e-08f, 4.99306063e-09f, 1.48466095e-09f, 4.25291719e-10f, 1.17366936e-10f},
    /* MoreLeft: gaussmf [0.20173867389430394, -0.5665160828092038], lower scale 0.994215, lag [0.180046, 0.180046] */
    {0.0994061455f, 0.122403361f, 0.149246812f, 0.180197328f, 0.21543847f, 0.255052596f,
    0.29899767f, 0.34708631f, 0.398968607f, 0.454120994f, 0.511842132f, 0.57125771f,
    0.631334722f, 0.690905869f, 0.748703241f, 0.803400517f, 0.853662312f, 0.898197174f,
    0.935812533f, 0.965467393f, 0.986320317f, 0.997768819f, 0.999478519f, 0.991399229f,
    0.973767579f, 0.947095156f, 0.912144244f, 0.869891405f, 0.821482122f, 0.768179655f,
    0.711310267f, 0.652209222f, 0.59216994f, 0.532399237f, 0.473980039f, 0.417844117f,
    0.364754051f, 0.315295309f, 0.269877404f, 0.228742629f, 0.191981465f, 0.159552306f,
    0.131304145f, 0.107000403f, 0.086342372f, 0.0689912662f, 0.0545878299f, 0.0427690074f,
    0.0331813507f, 0.025491219f, 0.0193918254f, 0.0146075832f, 0.0108960643f, 0.00804808456f,
    0.0058863624f, 0.00426317425f, 0.00305738905f, 0.0021712007f, 0.00152679521f, 0.00106314674f,
    0.000733056106f, 0.000500510097f, 0.000338391954f, 0.000226547258f, 0.000150185908f, 9.85896113e-05f,
    6.40862345e-05f, 4.12505651e-05f, 2.62921822e-05f, 1.65941492e-05f, 1.03708635e-05f, 6.41809902e-06f,
    3.93305072e-06f, 2.38662528e-06f, 1.43407055e-06f, 8.53273832e-07f, 5.02733599e-07f, 2.93304652e-07f,
    1.69446125e-07f, 9.69339453e-08f, 5.49100356e-08f, 3.08005994e-08f, 1.71079595e-08f, 9.4095487e-09f,
    5.12473042e-09f, 2.76378853e-09f, 1.47594514e-09f, 7.80489728e-10f, 4.08691664e-10f, 2.11912196e-10f,
    1.08804715e-10f, 5.5318583e-11f, 2.78500504e-11f, 1.38839339e-11f, 6.85378794e-12f, 3.35027427e-12f,
    1.62166699e-12f, 7.77274783e-13f, 3.68908842e-13f, 1.73378469e-13f, 8.0686861e-14f},
    /* MoreRight: gaussmf [0.06926275284731784, 0.7273140517234707], lower scale 1, lag [0.164637, 0.164637] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 7.00649232e-45f, 4.42810315e-43f, 2.39734141e-41f, 1.19344807e-39f, 5.4659132e-38f,
    2.30308914e-36f, 8.92786008e-35f, 3.1839969e-33f, 1.04468793e-31f, 3.15347312e-30f, 8.75750378e-29f,
    2.23748532e-27f, 5.25930915e-26f, 1.13732818e-24f, 2.26272397e-23f, 4.14157958e-22f, 6.97411484e-21f,
    1.08044031e-19f, 1.53993051e-18f, 2.01925011e-17f, 2.43594658e-16f, 2.70354748e-15f, 2.76050748e-14f,
    2.59317904e-13f, 2.24111788e-12f, 1.781909e-11f, 1.30345193e-10f, 8.77188988e-10f, 5.43100143e-09f,
    3.09353716e-08f, 1.62113579e-07f, 7.81577569e-07f, 3.46667753e-06f, 1.41463188e-05f, 5.31082587e-05f,
    0.000183429554f, 0.000582861307f, 0.00170392229f, 0.00458271662f, 0.0113392631f, 0.0258128121f,
    0.0540597998f, 0.104160294f, 0.18463695f, 0.301108956f, 0.451769978f, 0.623590827f,
    0.791900635f, 0.925188661f, 0.99443996f, 0.983366668f, 0.894625008f, 0.748781741f,
    0.576578021f, 0.408460021f, 0.266213238f, 0.159624085f, 0.0880553648f, 0.04468913f,
    0.0208658744f, 0.00896313414f, 0.00354219018f, 0.00128787139f, 0.000430786196f},
};
static const real OUT_STEER_LOWER[5][101] = {
    /* Left: gaussmf [0.07928072218067865, -0.2139870750514225], lower scale 0.998749, lag [0.158606, 0.158606] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0294564366f, 0.147365138f, 0.297226369f, 0.470701545f,
    0.651014686f, 0.81475991f, 0.936543047f, 0.995340228f, 0.98041898f, 0.894537032f,
    0.75311023f, 0.579694211f, 0.399596661f, 0.233988807f, 0.0963338464f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* No: gaussmf [0.04737187654593243, 0.010447063596442516], lower scale 0.984252, lag [0.200369, 0.200369] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.160748005f,
    0.451540142f, 0.754553914f, 0.954680681f, 0.95947665f, 0.76659292f, 0.465588421f,
    0.172269911f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* Right: gaussmf [0.1035508429429302, 0.2997372288740229], lower scale 1, lag [0.165751, 0.165751] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0670743957f, 0.166053727f, 0.283567637f, 0.415595472f,
    0.555118442f, 0.692460835f, 0.81625104f, 0.91491133f, 0.978422523f, 0.999996126f,
    0.977269232f, 0.912730336f, 0.813270807f, 0.688973546f, 0.551432967f, 0.411993235f,
    0.280269921f, 0.163204685f, 0.0647401661f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* MoreLeft: gaussmf [0.20173867389430394, -0.5665160828092038], lower scale 0.994215, lag [0.180046, 0.180046] */
    {0.0f, 0.0f, 0.0f, 0.000183568656f, 0.0429143459f, 0.090947479f,
    0.14423202f, 0.202540711f, 0.265449345f, 0.332323015f, 0.402311355f, 0.474354267f,
    0.54719919f, 0.61943078f, 0.689511538f, 0.755833387f, 0.81677705f, 0.870776713f,
    0.916386306f, 0.952343643f, 0.977628291f, 0.991509855f, 0.993582964f, 0.983786643f,
    0.962407768f, 0.930066824f, 0.887687922f, 0.836455226f, 0.777757764f, 0.713127136f,
    0.644171536f, 0.572510064f, 0.499710917f, 0.427237391f, 0.356402636f, 0.288336366f,
    0.22396329f, 0.163993329f, 0.108922951f, 0.0590459891f, 0.0144721325f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* MoreRight: gaussmf [0.06926275284731784, 0.7273140517234707], lower scale 1, lag [0.164637, 0.164637] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0239421111f, 0.163368866f, 0.343722731f, 0.549406648f,
    0.750887632f, 0.910444558f, 0.993344188f, 0.980088532f, 0.873857319f, 0.699270666f,
    0.493128389f, 0.291877061f, 0.12159577f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
};

/* ---- Evaluation ---- */

/* 1. Fuzzify: [LMF, UMF] of every input term. */
static void fuzzify(const real *in, iaofc_barn_workspace *ws)
{
    int i, k;
    for (i = 0; i < IAOFC_BARN_NUM_INPUTS; ++i) {
        const real x = in[i];
        for (k = INPUT_FIRST_TERM[i]; k < INPUT_FIRST_TERM[i + 1]; ++k) {
            const input_term *t = &INPUT_TERMS[k];
            const real u = upper_membership(t->shape, t->p, x);
            const int right = x > t->core_right && !(x < t->core_left);
            const real v = right ? (u - t->lag_right) * t->inv_right : (u - t->lag_left) * t->inv_left;
            ws->mu_up[k] = u;
            ws->mu_lo[k] = v > ZERO ? t->scale * v : ZERO;
        }
    }
}

/* 2-3. Firing interval of every rule: AND (min) or OR (max) on the lower and
   upper ends separately (a rule with no antecedent: 1 under AND, 0 under OR), times the weight. */
static void fire(iaofc_barn_workspace *ws)
{
    int r, q, k;
    real l, u, fl, fu;
    for (r = 0; r < IAOFC_BARN_NUM_RULES; ++r) {
        const rule *ru = &RULES[r];
        fl = fu = ru->is_and ? ONE : ZERO;
        for (q = 0; q < ru->num_antecedents; ++q) {
            k = ru->antecedent[q];
            if (k >= 0) {
                l = ws->mu_lo[k];
                u = ws->mu_up[k];
            } else {
                l = ONE - ws->mu_up[NOT(k)];
                u = ONE - ws->mu_lo[NOT(k)];
            }
            if (ru->is_and) {
                fl = MIN(fl, l); fu = MIN(fu, u);
            } else {
                fl = MAX(fl, l); fu = MAX(fu, u);
            }
        }
        ws->fire_lo[r] = fl * ru->weight;
        ws->fire_up[r] = fu * ru->weight;
    }
}

/* Totals over the points of a set: sum x L, sum L, sum x U, sum U. */
typedef struct { real xl, l, xu, u; } sums;

/* Rounding can put y_l a step above y_r, or a Mamdani result a few ulps outside a tiny
   range: y_l > y_r become their mean; clamp: into [lo, hi]. */
static void settle(real *y_l, real *y_r, real lo, real hi, int clamp)
{
    if (*y_l > *y_r) *y_l = *y_r = HALF * (*y_l + *y_r);
    if (clamp) {
        *y_l = MIN(MAX(*y_l, lo), hi);
        *y_r = MIN(MAX(*y_r, lo), hi);
    }
}

/* Sums of x U, U, x L, L over a range of points. */
typedef struct { real xu, u, xl, l; } part;

/* Adds points [b, e) to s. */
static void part_add(part *s, const real *x, const real *L, const real *U, int b, int e)
{
    int i;
    for (i = b; i < e; ++i) {
        s->xu += x[i] * U[i];
        s->u += U[i];
        s->xl += x[i] * L[i];
        s->l += L[i];
    }
}

/* The sums over points [b, e). */
static part part_of(const real *x, const real *L, const real *U, int b, int e)
{
    part s = {0, 0, 0, 0};
    part_add(&s, x, L, U, b, e);
    return s;
}

/* y_l when the prefix (sums pre) takes U and the rest L; t: totals. Only L is subtracted
   from totals, so no denominator is formed by cancellation. */
static real left_value(const part *pre, const sums *t)
{
    return (pre->xu + (t->xl - pre->xl)) / (pre->u + (t->l - pre->l));
}

/* y_r when the suffix (sums suf) takes U and the head L. */
static real right_value(const part *suf, const sums *t)
{
    return ((t->xl - suf->xl) + suf->xu) / ((t->l - suf->l) + suf->u);
}

/* Switch index: the largest k in [1, n-1] with x[k-1] <= c, from an interpolated guess. */
static int switch_index(const real *x, int n, real c)
{
    int k;
    if (!(c >= x[0])) {
        k = 0;
    } else if (c >= x[n - 1]) {
        k = n;
    } else {
        const real g = (c - x[0]) / (x[n - 1] - x[0]) * (real)(n - 1);
        k = (int)g + 1;
        if (k > n - 1) k = n - 1;
        while (k < n && x[k] <= c) ++k;
        while (k > 0 && x[k - 1] > c) --k;
    }
    return k < 1 ? 1 : (k > n - 1 ? n - 1 : k);
}

/* The Karnik-Mendel iteration for y_l from switch point k (at most n + 1 steps). */
static real km_left(const real *x, const real *L, const real *U, int n, int k, const sums *t)
{
    part pre = part_of(x, L, U, 0, k);
    real y = left_value(&pre, t);
    int it, k2;
    for (it = 0; it <= n; ++it) {
        k2 = switch_index(x, n, y);
        if (k2 == k) break;
        if (k2 > k) part_add(&pre, x, L, U, k, k2);
        else pre = part_of(x, L, U, 0, k2);
        k = k2;
        y = left_value(&pre, t);
    }
    return y;
}

/* The same for y_r. */
static real km_right(const real *x, const real *L, const real *U, int n, int k, const sums *t)
{
    part suf = part_of(x, L, U, k, n);
    real y = right_value(&suf, t);
    int it, k2;
    for (it = 0; it <= n; ++it) {
        k2 = switch_index(x, n, y);
        if (k2 == k) break;
        if (k2 < k) part_add(&suf, x, L, U, k2, k);
        else suf = part_of(x, L, U, k2, n);
        k = k2;
        y = right_value(&suf, t);
    }
    return y;
}

/* Karnik-Mendel (2001), started at the centroid of the mean weights (L + U) / 2. */
static void type_reduce(const real *x, const real *L, const real *U, int n, const sums *t,
                        real *y_l, real *y_r)
{
    int k0;
    if (n == 1) {
        *y_l = *y_r = x[0];
        return;
    }
    k0 = switch_index(x, n, (t->xl + t->xu) / (t->l + t->u));
    *y_l = km_left(x, L, U, n, k0, t);
    *y_r = km_right(x, L, U, n, k0, t);
}

/* Type reduction of n points x (non-decreasing) with weights [L, U] and their totals t
   (type_reduce in type_reducer.cpp): leading and trailing points with U = 0 are dropped; no
   point left: returns 0 (nothing fired); no lower weight: [first, last] point with U > 0. */
static int reduce(const real *x, const real *L, const real *U, int n, const sums *t,
                  real *y_l, real *y_r)
{
    int first = 0, last = n;
    while (first < n && !(U[first] > ZERO)) ++first;
    while (last > first && !(U[last - 1] > ZERO)) --last;
    if (first == last) return 0;
    if (!(t->l > ZERO) && !0) {
        *y_l = x[first];
        *y_r = x[last - 1];
        return 1;
    }
    type_reduce(x + first, L + first, U + first, last - first, t, y_l, y_r);
    return 1;
}

/* Implication (min) of a sample s at firing f; aggregation (max) of a and b. */
#define IMP(f, s) MIN((f), (s))
#define AGG(a, b) MAX(a, b)

/* The curve of consequent c (t: term t - 1, -t: NOT term t - 1): 2 (t - 1), NOT: 2 (t - 1) + 1. */
static int curve_index(int c)
{
    return c > 0 ? 2 * (c - 1) : 2 * (-c - 1) + 1;
}

/* 4-8. Mamdani output o (grouped): the fired curves clipped at their
   firing, aggregated on the grid, then type-reduced.
   up/lo: the terms' samples (NOT t: upper 1 - LMF, lower 1 - UMF). */
static void mamdani_output(iaofc_barn_workspace *ws, int o, const real *grid, const real *up, const real *lo,
                           int num_terms, real omin, real omax, real *y_l, real *y_r)
{
    const int curves = 2 * num_terms;
    const real middle = HALF * (omin + omax);
    int r, j, q, k, items = 0;
    sums t = {0, 0, 0, 0};
    /* Rules sharing a consequent: max their firing first (imp(f, m) commutes with it),
       then clip each curve once. */
    for (k = 0; k < curves; ++k) ws->group_lo[k] = ws->group_up[k] = ZERO;
    for (r = 0; r < IAOFC_BARN_NUM_RULES; ++r) {
        const int c = RULES[r].consequent[o];
        if (c == 0) continue;
        k = curve_index(c);
        ws->group_lo[k] = MAX(ws->group_lo[k], ws->fire_lo[r]);
        ws->group_up[k] = MAX(ws->group_up[k], ws->fire_up[r]);
    }
    for (k = 0; k < curves; ++k)
        if (ws->group_up[k] > ZERO) {
            ws->item_curve[items] = k;
            ws->item_lo[items] = ws->group_lo[k];
            ws->item_up[items] = ws->group_up[k];
            ++items;
        }
    for (j = 0; j < 101; ++j) ws->agg_lo[j] = ws->agg_up[j] = ZERO;
    /* Curve by curve (the same order of operations at every point as the engine's). */
    for (q = 0; q < items; ++q) {
        const int curve = ws->item_curve[q];
        const real *restrict su = up + (curve >> 1) * 101, *restrict sl = lo + (curve >> 1) * 101;
        const real fu = ws->item_up[q], fl = ws->item_lo[q];
        real *restrict AU = ws->agg_up, *restrict AL = ws->agg_lo;
        if (curve & 1) { /* NOT term: upper 1 - LMF, lower 1 - UMF */
            for (j = 0; j < 101; ++j) {
                AU[j] = AGG(AU[j], IMP(fu, ONE - sl[j]));
                AL[j] = AGG(AL[j], IMP(fl, ONE - su[j]));
            }
        } else {
            for (j = 0; j < 101; ++j) {
                AU[j] = AGG(AU[j], IMP(fu, su[j]));
                AL[j] = AGG(AL[j], IMP(fl, sl[j]));
            }
        }
    }
    for (j = 0; j < 101; ++j) {
        t.xl += grid[j] * ws->agg_lo[j];
        t.l += ws->agg_lo[j];
        t.xu += grid[j] * ws->agg_up[j];
        t.u += ws->agg_up[j];
    }
    (void)lo;
    if (!reduce(grid, ws->agg_lo, ws->agg_up, 101, &t, y_l, y_r)) {
        *y_l = *y_r = middle;  /* no rule fired */
        return;
    }
    settle(y_l, y_r, omin, omax, 1);
}

/* Output ranges [min, max]. */
static const real OUTPUT_RANGE[1][2] = {{-1.0f, 1.0f}};

int iaofc_barn_evaluate_interval_ws(iaofc_barn_workspace *ws, const real in[IAOFC_BARN_NUM_INPUTS], real y_l[IAOFC_BARN_NUM_OUTPUTS],
                                    real y_r[IAOFC_BARN_NUM_OUTPUTS])
{
    int i, o;
    for (i = 0; i < IAOFC_BARN_NUM_INPUTS; ++i)
        if (!isfinite(in[i])) {
            for (o = 0; o < IAOFC_BARN_NUM_OUTPUTS; ++o)
                y_l[o] = y_r[o] = HALF * (OUTPUT_RANGE[o][0] + OUTPUT_RANGE[o][1]);
            return i + 1;
        }
    fuzzify(in, ws);
    fire(ws);
    mamdani_output(ws, 0, OUT_STEER_GRID, &OUT_STEER_UPPER[0][0], &OUT_STEER_LOWER[0][0], 5, OUTPUT_RANGE[0][0], OUTPUT_RANGE[0][1], &y_l[0], &y_r[0]);
    return 0;
}

int iaofc_barn_evaluate_ws(iaofc_barn_workspace *ws, const real in[IAOFC_BARN_NUM_INPUTS], real out[IAOFC_BARN_NUM_OUTPUTS])
{
    real y_l[IAOFC_BARN_NUM_OUTPUTS], y_r[IAOFC_BARN_NUM_OUTPUTS];
    const int status = iaofc_barn_evaluate_interval_ws(ws, in, y_l, y_r);
    int o;
    for (o = 0; o < IAOFC_BARN_NUM_OUTPUTS; ++o) out[o] = HALF * (y_l[o] + y_r[o]);
    return status;
}

int iaofc_barn_evaluate(const real in[IAOFC_BARN_NUM_INPUTS], real out[IAOFC_BARN_NUM_OUTPUTS])
{
    iaofc_barn_workspace ws;
    return iaofc_barn_evaluate_ws(&ws, in, out);
}

int iaofc_barn_evaluate_interval(const real in[IAOFC_BARN_NUM_INPUTS], real y_l[IAOFC_BARN_NUM_OUTPUTS], real y_r[IAOFC_BARN_NUM_OUTPUTS])
{
    iaofc_barn_workspace ws;
    return iaofc_barn_evaluate_interval_ws(&ws, in, y_l, y_r);
}
