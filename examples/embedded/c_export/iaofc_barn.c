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
    /* T_DISTANCEFRONT_LOW: gaussmf [0.05438286347373282, -0.07671850040368372], lower scale 0.978403, lag [0.270899, 0.270899] */
    {SHAPE_GAUSS, {0.0543828644f, -0.0767185017f, 0.0f, 0.0f}, 0.978403449f, 0.27089873f, 0.27089873f,
     -0.0767185017f, -0.0767185017f, 1.37155163f, 1.37155163f},
    /* T_DISTANCEFRONT_MEDIUM: gaussmf [0.048568842021533325, 0.15746308610598567], lower scale 1, lag [0.199836, 0.199836] */
    {SHAPE_GAUSS, {0.0485688411f, 0.157463089f, 0.0f, 0.0f}, 1.0f, 0.199835688f, 0.199835688f,
     0.157463089f, 0.157463089f, 1.24974334f, 1.24974334f},
    /* T_DISTANCEFRONT_LARGE: sigmf [20.374717802193015, 0.47389469507218634], lower scale 0.986039, lag [0.264472, 0.264472] */
    {SHAPE_SIG, {20.3747177f, 0.473894686f, 0.0f, 0.0f}, 0.986038804f, 0.264471561f, 0.264471561f,
     INFINITY, INFINITY, 1.35956669f, 1.35956669f},
    /* T_DISTANCEFRONTLEFT_SMALL: gaussmf [0.022125156541322914, 0.012163082476615288], lower scale 0.999684, lag [0.41966, 0.41966] */
    {SHAPE_GAUSS, {0.0221251566f, 0.0121630821f, 0.0f, 0.0f}, 0.999683738f, 0.419659585f, 0.419659585f,
     0.0121630821f, 0.0121630821f, 1.72312653f, 1.72312653f},
    /* T_DISTANCEFRONTLEFT_MEDIUM: gaussmf [0.030606375671643593, 0.007723525496123848], lower scale 1, lag [0.204574, 0.204574] */
    {SHAPE_GAUSS, {0.030606376f, 0.00772352563f, 0.0f, 0.0f}, 1.0f, 0.204574212f, 0.204574212f,
     0.00772352563f, 0.00772352563f, 1.25718832f, 1.25718832f},
    /* T_DISTANCEFRONTRIGHT_SMALL: gaussmf [0.0277024975972645, -0.016649157716673517], lower scale 0.99076, lag [0.183911, 0.183911] */
    {SHAPE_GAUSS, {0.0277024973f, -0.0166491568f, 0.0f, 0.0f}, 0.990759909f, 0.183911383f, 0.183911383f,
     -0.0166491568f, -0.0166491568f, 1.22535717f, 1.22535717f},
    /* T_DISTANCEFRONTRIGHT_MEDIUM: gaussmf [0.047409012833026704, 0.043757371873617654], lower scale 0.948318, lag [0.202097, 0.202097] */
    {SHAPE_GAUSS, {0.0474090129f, 0.0437573716f, 0.0f, 0.0f}, 0.948318005f, 0.202097416f, 0.202097416f,
     0.0437573716f, 0.0437573716f, 1.25328577f, 1.25328577f},
    /* T_ANGLEGOAL_NEGATIVE: gaussmf [0.0868670906969528, -0.11926838323503472], lower scale 0.990477, lag [0.127452, 0.127452] */
    {SHAPE_GAUSS, {0.086867094f, -0.11926838f, 0.0f, 0.0f}, 0.990476906f, 0.12745218f, 0.12745218f,
     -0.11926838f, -0.11926838f, 1.14606905f, 1.14606905f},
    /* T_ANGLEGOAL_NO: gaussmf [0.026214251664907075, 0.05151284274942453], lower scale 0.965098, lag [0.230565, 0.230565] */
    {SHAPE_GAUSS, {0.0262142513f, 0.0515128411f, 0.0f, 0.0f}, 0.965098321f, 0.230564579f, 0.230564579f,
     0.0515128411f, 0.0515128411f, 1.29965425f, 1.29965425f},
    /* T_ANGLEGOAL_POSITIVE: gaussmf [0.08405964488441776, 0.23071411576079504], lower scale 0.979854, lag [0.27663, 0.27663] */
    {SHAPE_GAUSS, {0.0840596482f, 0.230714113f, 0.0f, 0.0f}, 0.97985363f, 0.276630223f, 0.276630223f,
     0.230714113f, 0.230714113f, 1.38241887f, 1.38241887f},
    /* T_ANGLEGOAL_MORENEGATIVE: sigmf [-16.733418409540654, -0.48717228578127714], lower scale 0.9889, lag [0.185121, 0.185121] */
    {SHAPE_SIG, {-16.7334175f, -0.487172276f, 0.0f, 0.0f}, 0.988899529f, 0.185121477f, 0.185121477f,
     -INFINITY, -INFINITY, 1.22717679f, 1.22717679f},
    /* T_ANGLEGOAL_MOREPOSITIVE: sigmf [28.552904659259582, 0.4121121044897625], lower scale 0.973789, lag [0.174204, 0.174204] */
    {SHAPE_SIG, {28.5529041f, 0.412112117f, 0.0f, 0.0f}, 0.973788738f, 0.174204201f, 0.174204201f,
     INFINITY, INFINITY, 1.21095312f, 1.21095312f},
    /* T_TURN_LEFT: trimf [-1.727771628198084, -0.8573358498059382, -0.6476553974748617], lower scale 0.972163, lag [0.272654, 0.272654] */
    {SHAPE_TRI, {-1.72777164f, -0.857335865f, -0.647655368f, 0.0f}, 0.972163022f, 0.272654355f, 0.272654355f,
     -0.857335865f, -0.857335865f, 1.37486219f, 1.37486219f},
    /* T_TURN_RIGHT: trimf [0.647303391461435, 1.5860547690165205, 1.7587766529028412], lower scale 0.971559, lag [0.269454, 0.269454] */
    {SHAPE_TRI, {0.647303402f, 1.5860548f, 1.75877666f, 0.0f}, 0.971558809f, 0.269454122f, 0.269454122f,
     1.5860548f, 1.5860548f, 1.36883938f, 1.36883938f},
    /* T_DISTANCEGOAL_LOW: gaussmf [0.0496656344445742, 0.13065742763098465], lower scale 1, lag [0.164078, 0.164078] */
    {SHAPE_GAUSS, {0.0496656336f, 0.130657434f, 0.0f, 0.0f}, 1.0f, 0.16407752f, 0.16407752f,
     0.130657434f, 0.130657434f, 1.19628322f, 1.19628322f},
    /* T_DISTANCEGOAL_MEDIUM: gaussmf [0.023492134801524383, 0.16328711169839485], lower scale 0.991127, lag [0.149727, 0.149727] */
    {SHAPE_GAUSS, {0.0234921351f, 0.163287118f, 0.0f, 0.0f}, 0.991126955f, 0.149727106f, 0.149727106f,
     0.163287118f, 0.163287118f, 1.17609298f, 1.17609298f},
    /* T_DISTANCEGOAL_HIGH: sigmf [28.848084247335475, 0.24551273974815177], lower scale 0.98535, lag [0.218353, 0.218353] */
    {SHAPE_SIG, {28.8480835f, 0.245512739f, 0.0f, 0.0f}, 0.985350132f, 0.218353212f, 0.218353212f,
     INFINITY, INFINITY, 1.27935028f, 1.27935028f},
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
    /* Left: gaussmf [0.08262899374502657, -0.2580435316157195], lower scale 0.998331, lag [0.134571, 0.134571] */
    {3.10176538e-18f, 2.64722628e-17f, 2.13073547e-16f, 1.61742582e-15f, 1.157912e-14f, 7.81777393e-14f,
    4.97790936e-13f, 2.98928438e-12f, 1.69294873e-11f, 9.04225514e-11f, 4.55476601e-10f, 2.16377316e-09f,
    9.69423919e-09f, 4.09611438e-08f, 1.63225039e-07f, 6.13419843e-07f, 2.17412867e-06f, 7.26723192e-06f,
    2.29091584e-05f, 6.81091697e-05f, 0.000190967039f, 0.000504972355f, 0.00125931134f, 0.00296179508f,
    0.00656951359f, 0.0137425652f, 0.0271118246f, 0.0504435934f, 0.0885135308f, 0.146477073f,
    0.228605136f, 0.336479574f, 0.467076212f, 0.611467183f, 0.754944265f, 0.879048824f,
    0.965311408f, 0.999719739f, 0.976439655f, 0.899433255f, 0.781355739f, 0.640154839f,
    0.494626731f, 0.360434622f, 0.247703299f, 0.160543755f, 0.0981321633f, 0.0565699413f,
    0.0307550468f, 0.0157689732f, 0.00762512255f, 0.00347733521f, 0.00149555586f, 0.000606617716f,
    0.000232051243f, 8.37161133e-05f, 2.8483315e-05f, 9.13962504e-06f, 2.76581159e-06f, 7.89356477e-07f,
    2.12461416e-07f, 5.39316041e-08f, 1.29110909e-08f, 2.91500246e-09f, 6.20685003e-10f, 1.24640701e-10f,
    2.36050502e-11f, 4.21605546e-12f, 7.10172806e-13f, 1.12817924e-13f, 1.69024069e-14f, 2.38822549e-15f,
    3.18242719e-16f, 3.99942852e-17f, 4.74016884e-18f, 5.29841494e-19f, 5.58540332e-20f, 5.55289455e-21f,
    5.20643755e-22f, 4.60381938e-23f, 3.83930162e-24f, 3.01955222e-25f, 2.2396966e-26f, 1.56672302e-27f,
    1.03359785e-28f, 6.43083356e-30f, 3.77345653e-31f, 2.08817932e-32f, 1.0898144e-33f, 5.36406082e-35f,
    2.48995303e-36f, 1.09004642e-37f, 4.50044238e-39f, 1.75235176e-40f, 6.43476255e-42f, 2.22806456e-43f,
    7.00649232e-45f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* No: gaussmf [0.05168405073565586, -0.042882447774476994], lower scale 0.99474, lag [0.193946, 0.193946] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 7.00649232e-45f,
    1.56945428e-42f, 3.12530195e-40f, 5.35973962e-38f, 7.91340946e-36f, 1.00589109e-33f, 1.10079298e-31f,
    1.03711696e-29f, 8.4123474e-28f, 5.87454301e-26f, 3.53181784e-24f, 1.82805792e-22f, 8.14608517e-21f,
    3.12518219e-19f, 1.03221255e-17f, 2.93514995e-16f, 7.18553126e-15f, 1.51444951e-13f, 2.74800885e-12f,
    4.29288098e-11f, 5.77360326e-10f, 6.68516975e-09f, 6.66415829e-08f, 5.71933526e-07f, 4.22584162e-06f,
    2.68811727e-05f, 0.000147214509f, 0.000694097427f, 0.00281745894f, 0.00984605309f, 0.0296233464f,
    0.0767314583f, 0.171111897f, 0.328514308f, 0.542994976f, 0.772688925f, 0.946631491f,
    0.998446047f, 0.906641603f, 0.708784223f, 0.477045566f, 0.276422292f, 0.137896627f,
    0.0592245273f, 0.021898631f, 0.0069710738f, 0.0019105121f, 0.000450782769f, 9.15697892e-05f,
    1.60141717e-05f, 2.41114958e-06f, 3.12544017e-07f, 3.48791289e-08f, 3.35110051e-09f, 2.7718941e-10f,
    1.97393681e-11f, 1.21020023e-12f, 6.38776006e-14f, 2.90273448e-15f, 1.13562104e-16f, 3.82496049e-18f,
    1.10914387e-19f, 2.76895681e-21f, 5.95129983e-23f, 1.10122202e-24f, 1.75430601e-26f, 2.40604189e-28f,
    2.84098139e-30f, 2.88802534e-32f, 2.52755714e-34f, 1.9044447e-36f, 1.23538725e-38f, 6.89929299e-41f,
    3.32107736e-43f, 1.40129846e-45f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* Right: gaussmf [0.11285278072785218, 0.2808000435510223], lower scale 0.984432, lag [0.140417, 0.140417] */
    {1.07152134e-28f, 7.88310378e-28f, 5.62022219e-27f, 3.88301928e-26f, 2.59983311e-25f, 1.68686841e-24f,
    1.06066135e-23f, 6.46297016e-23f, 3.8163427e-22f, 2.1838481e-21f, 1.21103668e-20f, 6.50806707e-20f,
    3.38927304e-19f, 1.71049163e-18f, 8.36556208e-18f, 3.96487222e-17f, 1.82105493e-16f, 8.10544303e-16f,
    3.49615178e-15f, 1.46138154e-14f, 5.91966051e-14f, 2.32375236e-13f, 8.83980497e-13f, 3.25878235e-12f,
    1.16420077e-11f, 4.03051204e-11f, 1.35223568e-10f, 4.39647263e-10f, 1.38521195e-09f, 4.22948876e-09f,
    1.25146693e-08f, 3.58848133e-08f, 9.9715308e-08f, 2.68517624e-07f, 7.00718601e-07f, 1.77204311e-06f,
    4.34274898e-06f, 1.03137136e-05f, 2.37369641e-05f, 5.29413664e-05f, 0.00011442606f, 0.000239670495f,
    0.000486478908f, 0.000956914853f, 0.00182407384f, 0.0033695458f, 0.00603198353f, 0.010464265f,
    0.0175920799f, 0.0286606122f, 0.0452494733f, 0.0692311376f, 0.102647699f, 0.147488043f,
    0.205363959f, 0.277109534f, 0.3623586f, 0.45918265f, 0.563887179f, 0.671056032f,
    0.773900628f, 0.86491096f, 0.936736584f, 0.983158112f, 0.999974847f, 0.985631645f,
    0.94145596f, 0.87145555f, 0.781718314f, 0.679540217f, 0.572453022f, 0.467330784f,
    0.369716436f, 0.283447713f, 0.210589617f, 0.151621506f, 0.105789974f, 0.0715299696f,
    0.0468696132f, 0.029761482f, 0.0183137618f, 0.0109209493f, 0.00631107064f, 0.00353431748f,
    0.00191808515f, 0.00100876507f, 0.000514128886f, 0.000253929902f, 0.000121538957f, 5.63737558e-05f,
    2.53395137e-05f, 1.10377214e-05f, 4.65929679e-06f, 1.90599246e-06f, 7.55582391e-07f, 2.90270094e-07f,
    1.08064384e-07f, 3.89872596e-08f, 1.36308405e-08f, 4.61830307e-09f, 1.51635904e-09f},
    /* MoreLeft: gaussmf [0.19594090493875752, -0.41851716162981145], lower scale 0.975074, lag [0.160911, 0.160911] */
    {0.0122349914f, 0.0164776165f, 0.0219614152f, 0.0289668683f, 0.037810985f, 0.0488438308f,
    0.0624419861f, 0.0789985135f, 0.0989091396f, 0.122554466f, 0.150278598f, 0.182364538f,
    0.219007462f, 0.260287106f, 0.306141138f, 0.356341124f, 0.410473824f, 0.467929333f,
    0.527898371f, 0.589380264f, 0.651202619f, 0.712052405f, 0.770518363f, 0.825143218f,
    0.874482036f, 0.917165518f, 0.951962411f, 0.977838516f, 0.994007647f, 0.99997139f,
    0.995544493f, 0.980864525f, 0.956384718f, 0.922850788f, 0.881263196f, 0.832827389f,
    0.778896272f, 0.72090745f, 0.660320342f, 0.598556399f, 0.536946118f, 0.476685137f,
    0.418801069f, 0.364132315f, 0.313318372f, 0.266801208f, 0.22483556f, 0.187506974f,
    0.15475516f, 0.126400292f, 0.102170683f, 0.0817296728f, 0.0647006258f, 0.0506888516f,
    0.0392999202f, 0.0301540848f, 0.0228968579f, 0.0172060374f, 0.0127956141f, 0.00941708777f,
    0.00685878797f, 0.00494371494f, 0.00352642522f, 0.00248938007f, 0.00173909368f, 0.00120234757f,
    0.000822644681f, 0.000557018793f, 0.000373252435f, 0.00024752022f, 0.000162440381f, 0.000105500032f,
    6.78088545e-05f, 4.3131593e-05f, 2.71506233e-05f, 1.69137311e-05f, 1.04273568e-05f, 6.3618636e-06f,
    3.8412245e-06f, 2.29525153e-06f, 1.35726975e-06f, 7.94286677e-07f, 4.60006163e-07f, 2.63648502e-07f,
    1.49541648e-07f, 8.39410319e-08f, 4.66296015e-08f, 2.56344705e-08f, 1.39464049e-08f, 7.50888418e-09f,
    4.00095646e-09f, 2.10973305e-09f, 1.10094711e-09f, 5.68565639e-10f, 2.90582919e-10f, 1.46972046e-10f,
    7.35655842e-11f, 3.64409683e-11f, 1.78640679e-11f, 8.66654665e-12f, 4.16089775e-12f},
    /* MoreRight: gaussmf [0.0525340068816089, 0.9725744036083803], lower scale 0.987756, lag [0.140116, 0.140116] */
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
    0.0f, 2.80259693e-45f, 5.94150549e-43f, 1.11801197e-40f, 1.81815771e-38f, 2.55784242e-36f,
    3.11294001e-34f, 3.27734672e-32f, 2.98489293e-30f, 2.35174294e-28f, 1.6028971e-26f, 9.45096385e-25f,
    4.82060246e-23f, 2.12706728e-21f, 8.11924882e-20f, 2.6810516e-18f, 7.65859662e-17f, 1.89255261e-15f,
    4.0457719e-14f, 7.48185964e-13f, 1.19694012e-11f, 1.65649452e-10f, 1.98318073e-09f, 2.05394723e-08f,
    1.84022525e-07f, 1.42628858e-06f, 9.56309577e-06f, 5.54682338e-05f, 0.000278320309f, 0.00120809232f,
    0.00453638658f, 0.0147358347f, 0.0414089411f, 0.100662611f, 0.211688355f, 0.385106176f,
    0.60606426f, 0.825109482f, 0.971760452f, 0.990060031f, 0.872606754f},
};
static const real OUT_STEER_LOWER[5][101] = {
    /* Left: gaussmf [0.08262899374502657, -0.2580435316157195], lower scale 0.998331, lag [0.134571, 0.134571] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0137348613f,
    0.108475089f, 0.232915461f, 0.383567423f, 0.550132096f, 0.715642512f, 0.858805418f,
    0.958315134f, 0.998007417f, 0.971152306f, 0.882320225f, 0.746109903f, 0.583225191f,
    0.415348828f, 0.260549217f, 0.130506083f, 0.0299617164f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* No: gaussmf [0.05168405073565586, -0.042882447774476994], lower scale 0.99474, lag [0.193946, 0.193946] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.166068718f, 0.43075633f, 0.714218497f, 0.928878605f,
    0.99282223f, 0.879527628f, 0.635354638f, 0.349369079f, 0.101782657f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* Right: gaussmf [0.11285278072785218, 0.2808000435510223], lower scale 0.984432, lag [0.140417, 0.140417] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0080976598f,
    0.0743797496f, 0.156545997f, 0.254177034f, 0.365064263f, 0.48497656f, 0.607711136f,
    0.725493371f, 0.829722524f, 0.911980391f, 0.965144396f, 0.984403729f, 0.967977226f,
    0.91738528f, 0.837217629f, 0.734446526f, 0.617427588f, 0.494786561f, 0.374395877f,
    0.262603551f, 0.16380474f, 0.0803644136f, 0.0128314905f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* MoreLeft: gaussmf [0.19594090493875752, -0.41851716162981145], lower scale 0.975074, lag [0.160911, 0.160911] */
    {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0249306001f,
    0.0675119758f, 0.115481526f, 0.168766782f, 0.227102339f, 0.290007949f, 0.356774837f,
    0.426462591f, 0.497908473f, 0.569749951f, 0.640461147f, 0.708402336f, 0.771879792f,
    0.829214633f, 0.878815532f, 0.91925168f, 0.94932133f, 0.968110919f, 0.975041151f,
    0.969896793f, 0.952837765f, 0.924390733f, 0.88542217f, 0.837094724f, 0.780809343f,
    0.71813798f, 0.650751352f, 0.580345273f, 0.508571684f, 0.436976701f, 0.366949648f,
    0.299684703f, 0.236156166f, 0.1771072f, 0.12305133f, 0.0742845908f, 0.0309064351f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
    /* MoreRight: gaussmf [0.0525340068816089, 0.9725744036083803], lower scale 0.987756, lag [0.140116, 0.140116] */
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
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f,
    0.0f, 0.0f, 0.0f, 0.0f, 0.0822156742f, 0.281422079f,
    0.535238385f, 0.786857426f, 0.955316484f, 0.976337433f, 0.841417909f},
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
