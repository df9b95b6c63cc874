/* iaofc_barn.c: interval type-2 Mamdani system 'IAOFC_Table1', exported by iaofc 0.1.0.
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
    /* T_DISTANCEFRONT_LOW: gaussmf [0.031750161699613824, -0.0017813640450897346], lower scale 1, lag [0.192879, 0.192879] */
    {SHAPE_GAUSS, {0.0317501612f, -0.00178136409f, 0.0f, 0.0f}, 1.0f, 0.19287917f, 0.19287917f,
     -0.00178136409f, -0.00178136409f, 1.23897183f, 1.23897183f},
    /* T_DISTANCEFRONT_MEDIUM: gaussmf [0.053722823230842515, 0.21048623311036213], lower scale 1, lag [0.183021, 0.183021] */
    {SHAPE_GAUSS, {0.0537228249f, 0.210486233f, 0.0f, 0.0f}, 1.0f, 0.183021277f, 0.183021277f,
     0.210486233f, 0.210486233f, 1.22402203f, 1.22402203f},
    /* T_DISTANCEFRONT_LARGE: sigmf [25.045282831310807, 0.37648153311290494], lower scale 1, lag [0.189966, 0.189966] */
    {SHAPE_SIG, {25.0452824f, 0.376481533f, 0.0f, 0.0f}, 1.0f, 0.189965844f, 0.189965844f,
     INFINITY, INFINITY, 1.23451579f, 1.23451579f},
    /* T_DISTANCEFRONTLEFT_SMALL: gaussmf [0.02801098392382709, 0.012692607953774436], lower scale 1, lag [0.195657, 0.195657] */
    {SHAPE_GAUSS, {0.028010983f, 0.0126926079f, 0.0f, 0.0f}, 1.0f, 0.195657209f, 0.195657209f,
     0.0126926079f, 0.0126926079f, 1.24325109f, 1.24325109f},
    /* T_DISTANCEFRONTLEFT_MEDIUM: gaussmf [0.03159766593193711, 0.13363678947702526], lower scale 0.986233, lag [0.207289, 0.207289] */
    {SHAPE_GAUSS, {0.0315976664f, 0.133636788f, 0.0f, 0.0f}, 0.986233175f, 0.207288742f, 0.207288742f,
     0.133636788f, 0.133636788f, 1.26149333f, 1.26149333f},
    /* T_DISTANCEFRONTRIGHT_SMALL: gaussmf [0.023980976297822556, 0.002333340779941721], lower scale 1, lag [0.182328, 0.182328] */
    {SHAPE_GAUSS, {0.023980977f, 0.0023333407f, 0.0f, 0.0f}, 1.0f, 0.182327807f, 0.182327807f,
     0.0023333407f, 0.0023333407f, 1.22298396f, 1.22298396f},
    /* T_DISTANCEFRONTRIGHT_MEDIUM: gaussmf [0.03674537695300535, 0.1099183839823985], lower scale 0.965878, lag [0.207212, 0.207212] */
    {SHAPE_GAUSS, {0.0367453769f, 0.109918386f, 0.0f, 0.0f}, 0.965877831f, 0.207212269f, 0.207212269f,
     0.109918386f, 0.109918386f, 1.26137173f, 1.26137173f},
    /* T_ANGLEGOAL_NEGATIVE: gaussmf [0.07600746946531911, -0.21256290562686506], lower scale 0.993509, lag [0.175192, 0.175192] */
    {SHAPE_GAUSS, {0.0760074705f, -0.212562904f, 0.0f, 0.0f}, 0.993509293f, 0.175191909f, 0.175191909f,
     -0.212562904f, -0.212562904f, 1.2124033f, 1.2124033f},
    /* T_ANGLEGOAL_NO: gaussmf [0.040157378300976626, 0.016405902626411572], lower scale 1, lag [0.186468, 0.186468] */
    {SHAPE_GAUSS, {0.0401573777f, 0.0164059028f, 0.0f, 0.0f}, 1.0f, 0.186468348f, 0.186468348f,
     0.0164059028f, 0.0164059028f, 1.22920847f, 1.22920847f},
    /* T_ANGLEGOAL_POSITIVE: gaussmf [0.06542345297694334, 0.24858413391638143], lower scale 1, lag [0.189403, 0.189403] */
    {SHAPE_GAUSS, {0.0654234514f, 0.248584136f, 0.0f, 0.0f}, 1.0f, 0.189403147f, 0.189403147f,
     0.248584136f, 0.248584136f, 1.23365891f, 1.23365891f},
    /* T_ANGLEGOAL_MORENEGATIVE: sigmf [-26.987359203162825, -0.4095112882131762], lower scale 0.997855, lag [0.184532, 0.184532] */
    {SHAPE_SIG, {-26.98736f, -0.409511298f, 0.0f, 0.0f}, 0.997854829f, 0.184531882f, 0.184531882f,
     -INFINITY, -INFINITY, 1.22628951f, 1.22628951f},
    /* T_ANGLEGOAL_MOREPOSITIVE: sigmf [28.30565758778375, 0.3943514755402124], lower scale 1, lag [0.193681, 0.193681] */
    {SHAPE_SIG, {28.3056583f, 0.394351482f, 0.0f, 0.0f}, 1.0f, 0.193681479f, 0.193681479f,
     INFINITY, INFINITY, 1.24020469f, 1.24020469f},
    /* T_TURN_LEFT: trimf [-1.830117994210618, -1.0839698848667365, -0.8110031275335562], lower scale 1, lag [0.195395, 0.195395] */
    {SHAPE_TRI, {-1.83011794f, -1.08396983f, -0.811003149f, 0.0f}, 1.0f, 0.195395246f, 0.195395246f,
     -1.08396983f, -1.08396983f, 1.24284625f, 1.24284625f},
    /* T_TURN_RIGHT: trimf [0.593218766767928, 1.010376228622361, 1.8086650648759204], lower scale 0.982362, lag [0.187327, 0.187327] */
    {SHAPE_TRI, {0.593218744f, 1.01037621f, 1.80866504f, 0.0f}, 0.982362449f, 0.187327266f, 0.187327266f,
     1.01037621f, 1.01037621f, 1.23050761f, 1.23050761f},
    /* T_DISTANCEGOAL_LOW: gaussmf [0.03164385855788161, -0.013903117707717502], lower scale 0.989858, lag [0.178495, 0.178495] */
    {SHAPE_GAUSS, {0.03164386f, -0.0139031177f, 0.0f, 0.0f}, 0.989858091f, 0.178495288f, 0.178495288f,
     -0.0139031177f, -0.0139031177f, 1.21727848f, 1.21727848f},
    /* T_DISTANCEGOAL_MEDIUM: gaussmf [0.043452844116021766, 0.2233585406474604], lower scale 1, lag [0.178707, 0.178707] */
    {SHAPE_GAUSS, {0.043452844f, 0.223358542f, 0.0f, 0.0f}, 1.0f, 0.178706586f, 0.178706586f,
     0.223358542f, 0.223358542f, 1.21759164f, 1.21759164f},
    /* T_DISTANCEGOAL_HIGH: sigmf [23.29911569466087, 0.36522307592194514], lower scale 1, lag [0.203844, 0.203844] */
    {SHAPE_SIG, {23.2991161f, 0.36522308f, 0.0f, 0.0f}, 1.0f, 0.203843981f, 0.203843981f,
     INFINITY, INFINITY, 1.25603521f, 1.25603521f},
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
    /* Left: gaussmf [0.07283132155824454, -0.20921723773341105], lower scale 1, lag [0.177157, 0.177157] */
    {2.51449352e-26f, 4.77498837e-25f, 8.40900087e-24f, 1.37330409e-22f, 2.07988486e-21f, 2.92120578e-20f,
    3.80482971e-19f, 4.5957733e-18f, 5.14792479e-17f, 5.34756464e-16f, 5.15145787e-15f, 4.60208382e-14f,
    3.81266931e-13f, 2.92923368e-12f, 2.08703211e-11f, 1.37896902e-10f, 8.44948334e-10f, 4.80126916e-09f,
    2.53006807e-08f, 1.23639893e-07f, 5.60318938e-07f, 2.35484436e-06f, 9.17781654e-06f, 3.31716292e-05f,
    0.000111184556f, 0.000345598964f, 0.000996209332f, 0.00266304845f, 0.0066017299f, 0.0151770273f,
    0.0323568285f, 0.0639728084f, 0.11729382f, 0.199436709f, 0.314474434f, 0.459849596f,
    0.623586297f, 0.784201324f, 0.914552867f, 0.989100277f, 0.992023766f, 0.922686338f,
    0.795859456f, 0.636603296f, 0.472227931f, 0.324851394f, 0.207237348f, 0.122603133f,
    0.0672644153f, 0.0342231058f, 0.0161474422f, 0.00706542516f, 0.00286696991f, 0.00107884291f,
    0.000376481417f, 0.000121836987f, 3.65649503e-05f, 1.01765618e-05f, 2.62656067e-06f, 6.28671899e-07f,
    1.39543914e-07f, 2.87242052e-08f, 5.48321655e-09f, 9.70673208e-10f, 1.59353253e-10f, 2.42604617e-11f,
    3.42521194e-12f, 4.48462475e-13f, 5.44521466e-14f, 6.13132295e-15f, 6.40241182e-16f, 6.19987949e-17f,
    5.56766626e-18f, 4.63674645e-19f, 3.58099573e-20f, 2.5647468e-21f, 1.70347369e-22f, 1.04924441e-23f,
    5.99332882e-25f, 3.17475192e-26f, 1.55955894e-27f, 7.10467131e-29f, 3.00148715e-30f, 1.17592388e-31f,
    4.27240291e-33f, 1.43951245e-34f, 4.49789095e-36f, 1.30332494e-37f, 3.50224704e-39f, 8.7275671e-41f,
    2.01646849e-42f, 4.34402524e-44f, 1.40129846e-45f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* No: gaussmf [0.05263314546009927, 0.033704166104346546], lower scale 0.987183, lag [0.199245, 0.199245] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 2.80259693e-45f, 6.36189503e-43f, 1.18167296e-40f, 1.90067023e-38f,
    2.64609938e-36f, 3.18857871e-34f, 3.32567453e-32f, 3.00229909e-30f, 2.34595552e-28f, 1.58663563e-26f,
    9.28808676e-25f, 4.70616241e-23f, 2.06395013e-21f, 7.83471226e-20f, 2.57417779e-18f, 7.32058217e-17f,
    1.8019565e-15f, 3.839146e-14f, 7.07972743e-13f, 1.13003027e-11f, 1.56118812e-10f, 1.86686089e-09f,
    1.93223677e-08f, 1.73101284e-07f, 1.34224524e-06f, 9.00855321e-06f, 5.23323033e-05f, 0.000263133581f,
    0.00114518136f, 0.00431383867f, 0.0140651753f, 0.0396933705f, 0.0969577357f, 0.204992756f,
    0.375133783f, 0.59419018f, 0.814622462f, 0.966671407f, 0.992871404f, 0.882670701f,
    0.679197431f, 0.452360839f, 0.260774761f, 0.130118102f, 0.0561954938f, 0.0210066531f,
    0.00679679029f, 0.00190345431f, 0.000461394782f, 9.68042659e-05f, 1.75795576e-05f, 2.76320407e-06f,
    3.75932274e-07f, 4.42688126e-08f, 4.51208981e-09f, 3.9806064e-10f, 3.03957137e-11f, 2.00894032e-12f,
    1.14924685e-13f, 5.69051091e-15f, 2.4388257e-16f, 9.04694467e-18f, 2.90478948e-19f, 8.07270359e-21f,
    1.94184688e-22f, 4.04298905e-24f, 7.28587556e-26f, 1.13645582e-27f, 1.53431647e-29f, 1.79295332e-31f,
    1.81348766e-33f, 1.58763929e-35f, 1.20304175e-37f, 7.89044541e-40f, 4.47995119e-42f, 2.24207754e-44f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* Right: gaussmf [0.09160242102995338, 0.2663786406195397], lower scale 1, lag [0.188412, 0.188412] */
    {3.14871765e-42f, 6.29028868e-41f, 1.19812e-39f, 2.17583606e-38f, 3.76746558e-37f, 6.21970175e-36f,
    9.79009552e-35f, 1.46926958e-33f, 2.10238943e-32f, 2.86828286e-31f, 3.73102321e-30f, 4.62733588e-29f,
    5.47181301e-28f, 6.16919658e-27f, 6.63167321e-26f, 6.79696065e-25f, 6.64207156e-24f, 6.18855763e-23f,
    5.4975921e-22f, 4.65642585e-21f, 3.760365e-20f, 2.8953728e-19f, 2.12557314e-18f, 1.48780096e-17f,
    9.92911807e-17f, 6.31791393e-16f, 3.83295622e-15f, 2.21712992e-14f, 1.22277229e-13f, 6.42979485e-13f,
    3.22363468e-12f, 1.54096111e-11f, 7.02319383e-11f, 3.05193121e-10f, 1.26448008e-09f, 4.9951252e-09f,
    1.88138607e-08f, 6.75626382e-08f, 2.31330233e-07f, 7.5518841e-07f, 2.35058201e-06f, 6.97577752e-06f,
    1.97381742e-05f, 5.32498561e-05f, 0.000136970513f, 0.000335917663f, 0.000785481127f, 0.00175120006f,
    0.00372248492f, 0.00754444441f, 0.0145786973f, 0.0268600807f, 0.0471838117f, 0.0790270716f,
    0.126198992f, 0.192146748f, 0.278937757f, 0.386081249f, 0.509503603f, 0.641081095f,
    0.769087553f, 0.87970233f, 0.959384799f, 0.997578502f, 0.98900491f, 0.934860826f,
    0.842544019f, 0.723994732f, 0.593164742f, 0.463353425f, 0.345101297f, 0.245063096f,
    0.165922925f, 0.107110493f, 0.0659257025f, 0.038687855f, 0.0216466989f, 0.0115479752f,
    0.00587377278f, 0.00284856139f, 0.00131713762f, 0.000580675958f, 0.000244080846f, 9.78206808e-05f,
    3.73787552e-05f, 1.36180861e-05f, 4.73047203e-06f, 1.56671501e-06f, 4.94735048e-07f, 1.48954115e-07f,
    4.27591864e-08f, 1.17031709e-08f, 3.05404035e-09f, 7.59876662e-10f, 1.80263846e-10f, 4.07728677e-11f,
    8.79287788e-12f, 1.80795635e-12f, 3.54439405e-13f, 6.62511089e-14f, 1.18070523e-14f},
    /* MoreLeft: gaussmf [0.1363375551727946, -0.6869311541669142], lower scale 0.996757, lag [0.197815, 0.197815] */
    {0.0716154128f, 0.0992262363f, 0.134555295f, 0.17857857f, 0.231959492f, 0.294882655f,
    0.366893947f, 0.446772218f, 0.532458842f, 0.621069491f, 0.709003925f, 0.792157114f,
    0.866220117f, 0.927042186f, 0.97101289f, 0.995416284f, 0.998708546f, 0.980679452f,
    0.942474604f, 0.886474967f, 0.816051543f, 0.735229552f, 0.648309827f, 0.559495389f,
    0.472568423f, 0.390649378f, 0.316055864f, 0.250261962f, 0.193945676f, 0.147102356f,
    0.109197676f, 0.0793343857f, 0.0564109981f, 0.0392572954f, 0.0267381426f, 0.0178236384f,
    0.0116282878f, 0.00742488028f, 0.00463999342f, 0.00283791637f, 0.0016987758f, 0.00099523773f,
    0.000570652599f, 0.000320236693f, 0.000175883324f, 9.45436695e-05f, 4.97387155e-05f, 2.56100775e-05f,
    1.29056989e-05f, 6.36511731e-06f, 3.07245546e-06f, 1.45150659e-06f, 6.71130067e-07f, 3.03702706e-07f,
    1.34507005e-07f, 5.83036055e-08f, 2.47343319e-08f, 1.02697344e-08f, 4.17323198e-09f, 1.65974012e-09f,
    6.46043774e-10f, 2.46114989e-10f, 9.17631804e-11f, 3.34852146e-11f, 1.19589217e-11f, 4.18008596e-12f,
    1.42998894e-12f, 4.78778204e-13f, 1.56888242e-13f, 5.03153664e-14f, 1.57930191e-14f, 4.85158873e-15f,
    1.45866993e-15f, 4.29224364e-16f, 1.23613527e-16f, 3.48419029e-17f, 9.6115186e-18f, 2.59499421e-18f,
    6.8570145e-19f, 1.77332376e-19f, 4.48843807e-20f, 1.11187695e-20f, 2.69570568e-21f, 6.39650124e-22f,
    1.48547999e-22f, 3.37633351e-23f, 7.51066106e-24f, 1.63517889e-24f, 3.48422852e-25f, 7.26611521e-26f,
    1.4830377e-26f, 2.96248624e-27f, 5.79181638e-28f, 1.10822378e-28f, 2.0753648e-29f, 3.80378273e-30f,
    6.82324912e-31f, 1.19790115e-31f, 2.05828282e-32f, 3.46133275e-33f, 5.69686531e-34f},
    /* MoreRight: gaussmf [0.09549480486750683, 0.6393069930698666], lower scale 1, lag [0.169051, 0.169051] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 9.80908925e-45f, 1.93379188e-43f, 3.57751498e-42f, 6.31985607e-41f,
    1.06843122e-39f, 1.72875459e-38f, 2.67713587e-37f, 3.96787422e-36f, 5.62854131e-35f, 7.64159857e-34f,
    9.92940152e-33f, 1.23484471e-31f, 1.46977908e-30f, 1.67433458e-29f, 1.82550425e-28f, 1.90490765e-27f,
    1.90245948e-26f, 1.81847526e-25f, 1.66360332e-24f, 1.45660784e-23f, 1.22063528e-22f, 9.78993196e-22f,
    7.51491163e-21f, 5.52100924e-20f, 3.88207184e-19f, 2.61251679e-18f, 1.68269365e-17f, 1.03729309e-16f,
    6.11995651e-16f, 3.45577648e-15f, 1.86764107e-14f, 9.66032199e-14f, 4.78233772e-13f, 2.26589277e-12f,
    1.0275167e-11f, 4.45952754e-11f, 1.85241933e-10f, 7.36444739e-10f, 2.80215073e-09f, 1.02045359e-08f,
    3.55668561e-08f, 1.18644643e-07f, 3.78792379e-07f, 1.15745684e-06f, 3.38500081e-06f, 9.47465105e-06f,
    2.53815488e-05f, 6.50763905e-05f, 0.000159690564f, 0.000375046802f, 0.000843028305f, 0.00181363244f,
    0.00373427966f, 0.00735893287f, 0.0138794836f, 0.0250542965f, 0.0432854109f, 0.0715733543f,
    0.113269143f, 0.171562463f, 0.248704374f, 0.345060319f, 0.458202064f, 0.582330465f,
    0.70832479f, 0.82460469f, 0.918775916f, 0.979769349f, 0.999973655f, 0.976795614f,
    0.913207173f, 0.817119062f, 0.699764371f, 0.573546708f, 0.449920893f, 0.337795585f,
    0.242729321f, 0.166932523f, 0.109877847f, 0.069219701f, 0.0417349413f, 0.024083538f,
    0.0133012133f, 0.00703092758f, 0.00355700497f, 0.00172229193f, 0.000798140769f},
};
static const real OUT_STEER_LOWER[5][101] = {
    /* Left: gaussmf [0.07283132155824454, -0.20921723773341105], lower scale 1, lag [0.177157, 0.177157] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0270759575f, 0.166881219f, 0.34355557f,
    0.542544663f, 0.73773998f, 0.896156132f, 0.986753583f, 0.990306497f, 0.906040788f,
    0.751908123f, 0.558364272f, 0.358598977f, 0.179492339f, 0.0365560651f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* No: gaussmf [0.05263314546009927, 0.033704166104346546], lower scale 0.987183, lag [0.199245, 0.199245] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.00708594266f,
    0.21683839f, 0.486894429f, 0.758646667f, 0.94609493f, 0.978394628f, 0.842537582f,
    0.591692686f, 0.312045038f, 0.0758548379f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* Right: gaussmf [0.09160242102995338, 0.2663786406195397], lower scale 1, lag [0.188412, 0.188412] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.00460186042f, 0.111541592f, 0.24355869f, 0.395633817f, 0.557757258f,
    0.715480745f, 0.851774931f, 0.949955881f, 0.997016311f, 0.986452401f, 0.91973865f,
    0.805990279f, 0.6599195f, 0.49871704f, 0.338769764f, 0.193065137f, 0.0698028654f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* MoreLeft: gaussmf [0.1363375551727946, -0.6869311541669142], lower scale 0.996757, lag [0.197815, 0.197815] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.042425856f, 0.120611198f,
    0.210089058f, 0.309342027f, 0.415812165f, 0.525915563f, 0.635178685f, 0.738500953f,
    0.83052814f, 0.906102777f, 0.960738659f, 0.991061211f, 0.995152056f, 0.972749889f,
    0.925278366f, 0.855695903f, 0.76819104f, 0.667765498f, 0.559763134f, 0.449406505f,
    0.34139514f, 0.23960641f, 0.14692004f, 0.0651676431f, 0.0f, 0.0f,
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
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* MoreRight: gaussmf [0.09549480486750683, 0.6393069930698666], lower scale 1, lag [0.169051, 0.169051] */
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
    0.0f, 0.00302235433f, 0.0958582684f, 0.211817175f, 0.347976863f, 0.497358352f,
    0.648985386f, 0.788921654f, 0.902251422f, 0.975653589f, 0.99996829f, 0.972074866f,
    0.895549715f, 0.779913187f, 0.638683438f, 0.486787587f, 0.338010937f, 0.2030745f,
    0.0886676311f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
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
