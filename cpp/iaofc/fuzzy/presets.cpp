#include "iaofc/fuzzy/presets.hpp"

#include <stdexcept>

namespace iaofc::fuzzy {

namespace {
struct MfRow {
  const char* variable;
  const char* term;
  Shape shape;
  double p[3];
  int n;
  double scale, lag_left, lag_right;
};

// Table 1 (initial parameters). The DistanceGoal "Low" row is printed twice: one MF.
constexpr MfRow kTable1[] = {
    {"DistanceFront", "Low", Shape::Gauss, {0.03635, 6.94e-18}, 2, 1, 0.2, 0.2},
    {"DistanceFront", "Medium", Shape::Gauss, {0.0641, 0.194}, 2, 1, 0.2, 0.2},
    {"DistanceFront", "Large", Shape::Sig, {24.9, 0.3694}, 2, 1, 0.2, 0.2},
    {"DistanceFrontLeft", "Small", Shape::Gauss, {0.028, 6.94e-18}, 2, 1, 0.2, 0.2},
    {"DistanceFrontLeft", "Medium", Shape::Gauss, {0.043, 0.14822}, 2, 1, 0.2, 0.2},
    {"DistanceFrontRight", "Small", Shape::Gauss, {0.028, 6.94e-18}, 2, 1, 0.2, 0.2},
    {"DistanceFrontRight", "Medium", Shape::Gauss, {0.043, 0.1482}, 2, 1, 0.2, 0.2},
    {"AngleGoal", "Negative", Shape::Gauss, {0.0766, -0.224}, 2, 1, 0.2, 0.2},
    {"AngleGoal", "No", Shape::Gauss, {0.0441, 1.39e-17}, 2, 1, 0.2, 0.2},
    {"AngleGoal", "Positive", Shape::Gauss, {0.0766, 0.2501}, 2, 1, 0.2, 0.2},
    {"AngleGoal", "MoreNegative", Shape::Sig, {-26, -0.3921}, 2, 1, 0.2, 0.2},
    {"AngleGoal", "MorePositive", Shape::Sig, {28.8, 0.395}, 2, 1, 0.2, 0.2},
    {"Turn", "Left", Shape::Tri, {-1.8, -1, -0.795}, 3, 1, 0.2, 0.2},
    {"Turn", "Right", Shape::Tri, {0.595, 1, 1.8}, 3, 1, 0.2, 0.2},
    {"DistanceGoal", "Low", Shape::Gauss, {0.036, 6.94e-18}, 2, 1, 0.2, 0.2},
    {"DistanceGoal", "Medium", Shape::Gauss, {0.064, 0.194}, 2, 1, 0.2, 0.2},
    {"DistanceGoal", "High", Shape::Sig, {24.9, 0.3694}, 2, 1, 0.2, 0.2},
    {"Steer", "Left", Shape::Gauss, {0.0821, -0.24782}, 2, 1, 0.2, 0.2},
    {"Steer", "No", Shape::Gauss, {0.0692, 0}, 2, 1, 0.2, 0.2},
    {"Steer", "Right", Shape::Gauss, {0.0857, 0.260}, 2, 1, 0.2, 0.2},
    {"Steer", "MoreLeft", Shape::Gauss, {0.135, -0.608}, 2, 1, 0.2, 0.2},
    {"Steer", "MoreRight", Shape::Gauss, {0.134, 0.646}, 2, 1, 0.2, 0.2},
};

// Table 7 (after tuning). Turn/Right's lag bracket is unclosed in print: [0.454 0.454].
constexpr MfRow kTable7[] = {
    {"DistanceFront", "Low", Shape::Gauss, {0.081, 0.123}, 2, 0.9175, 0.449, 0.4492},
    {"DistanceFront", "Medium", Shape::Gauss, {0.4004, 0.2991}, 2, 0.963, 0.2539, 0.2539},
    {"DistanceFront", "Large", Shape::Sig, {20.294, 0.452}, 2, 0.804, 0.9295, 0.9295},
    {"DistanceFrontLeft", "Small", Shape::Gauss, {0.0323, 0.138723}, 2, 0.7624, 0.93, 0.93},
    {"DistanceFrontLeft", "Medium", Shape::Gauss, {0.0268, 0.1532}, 2, 0.6830, 0.795, 0.795},
    {"DistanceFrontRight", "Small", Shape::Gauss, {0.0907, 0.030}, 2, 0.6084, 0.6602, 0.6602},
    {"DistanceFrontRight", "Medium", Shape::Gauss, {0.0335, 0.1958}, 2, 0.779, 0.97, 0.97},
    {"AngleGoal", "Negative", Shape::Gauss, {0.0103, -0.34}, 2, 0.448, 0.36, 0.36},
    {"AngleGoal", "No", Shape::Gauss, {0.06177, 0.1529}, 2, 0.57, 0.575, 0.575},
    {"AngleGoal", "Positive", Shape::Gauss, {0.6675, 0.5721}, 2, 0.4081, 0.28, 0.28},
    {"AngleGoal", "MoreNegative", Shape::Sig, {-23.24, -0.413}, 2, 0.943, 0.32, 0.32},
    {"AngleGoal", "MorePositive", Shape::Sig, {30, 0.8}, 2, 0.812, 0.8608, 0.8608},
    {"Turn", "Left", Shape::Tri, {-2.5, -1.186, -0.6}, 3, 0.39, 0.28, 0.28},
    {"Turn", "Right", Shape::Tri, {0.381, 1.158, 1.846}, 3, 0.872, 0.454, 0.454},
    {"DistanceGoal", "Low", Shape::Gauss, {0.0568, 0.1624}, 2, 0.738, 0.89, 0.89},
    {"DistanceGoal", "Medium", Shape::Gauss, {0.0504, 0.2441}, 2, 0.951, 0.303, 0.303},
    {"DistanceGoal", "High", Shape::Sig, {22.01, 0.533}, 2, 0.967, 0.237, 0.237},
    {"Steer", "Left", Shape::Gauss, {0.03, -0.26}, 2, 0.74, 0.87, 0.87},
    {"Steer", "No", Shape::Gauss, {0.039, 0.027}, 2, 0.832, 0.6272, 0.6272},
    {"Steer", "Right", Shape::Gauss, {0.0379, 0.262}, 2, 0.7972, 0.738, 0.738},
    {"Steer", "MoreLeft", Shape::Gauss, {0.566, -0.476}, 2, 0.67, 0.87, 0.87},
    {"Steer", "MoreRight", Shape::Gauss, {0.04312, 0.6464}, 2, 0.916, 0.439, 0.439},
};

// Table 2, columns reordered to the input order DF, DLF, DRF, AG, Turn, DG.
// Term indices: DF Low 1 Medium 2 Large 3; DLF/DRF Small 1 Medium 2; AG Negative 1 No 2
// Positive 3 MoreNegative 4 MorePositive 5; Turn Left 1 Right 2; DG Low 1 Medium 2 High 3;
// Steer Left 1 No 2 Right 3 MoreLeft 4 MoreRight 5. Row "129" is rule 19.
constexpr int kRules[25][7] = {
    {0, 1, 0, 0, 0, 0, 5},  // 1  DLF Small -> MoreRight
    {0, 2, 0, 0, 0, 0, 3},  // 2  DLF Medium -> Right
    {0, 0, 1, 0, 0, 0, 4},  // 3  DRF Small -> MoreLeft
    {0, 0, 2, 0, 0, 0, 1},  // 4  DRF Medium -> Left
    {1, 0, 0, 0, 1, 0, 4},  // 5  DF Low, Turn Left -> MoreLeft
    {2, 0, 0, 0, 1, 0, 1},  // 6  DF Medium, Turn Left -> Left
    {3, 0, 0, 0, 1, 0, 1},  // 7  DF Large, Turn Left -> Left
    {1, 0, 0, 0, 2, 0, 5},  // 8  DF Low, Turn Right -> MoreRight
    {2, 0, 0, 0, 2, 0, 3},  // 9  DF Medium, Turn Right -> Right
    {3, 0, 0, 0, 2, 0, 3},  // 10 DF Large, Turn Right -> Right
    {0, 0, 0, 1, 0, 1, 4},  // 11 AG Negative, DG Low -> MoreLeft
    {0, 0, 0, 4, 0, 1, 4},  // 12 AG MoreNegative, DG Low -> MoreLeft
    {0, 0, 0, 2, 0, 1, 2},  // 13 AG No, DG Low -> No
    {0, 0, 0, 3, 0, 1, 5},  // 14 AG Positive, DG Low -> MoreRight
    {0, 0, 0, 5, 0, 1, 5},  // 15 AG MorePositive, DG Low -> MoreRight
    {0, 0, 0, 1, 0, 2, 1},  // 16 AG Negative, DG Medium -> Left
    {0, 0, 0, 4, 0, 2, 2},  // 17 AG MoreNegative, DG Medium -> No
    {0, 0, 0, 2, 0, 2, 3},  // 18 AG No, DG Medium -> Right
    {0, 0, 0, 3, 0, 2, 5},  // 19 AG Positive, DG Medium -> MoreRight
    {0, 0, 0, 5, 0, 3, 1},  // 20 AG MorePositive, DG High -> Left
    {0, 0, 0, 1, 0, 3, 1},  // 21 AG Negative, DG High -> Left
    {0, 0, 0, 4, 0, 3, 2},  // 22 AG MoreNegative, DG High -> No
    {0, 0, 0, 2, 0, 3, 3},  // 23 AG No, DG High -> Right
    {0, 0, 0, 3, 0, 3, 3},  // 24 AG Positive, DG High -> Right
    {0, 0, 0, 5, 0, 2, 4},  // 25 AG MorePositive, DG Medium -> MoreLeft
};
}  // namespace

FuzzySystem paper_controller(int table) {
  const MfRow* rows;
  std::size_t count;
  if (table == 1) {
    rows = kTable1;
    count = sizeof kTable1 / sizeof kTable1[0];
  } else if (table == 7) {
    rows = kTable7;
    count = sizeof kTable7 / sizeof kTable7[0];
  } else {
    throw std::invalid_argument("paper_controller: table must be 1 or 7, got " + std::to_string(table));
  }
  FuzzySystem fis(table == 1 ? "IAOFC_Table1" : "IAOFC_Table7", SystemType::Mamdani, true);
  fis.add_input("DistanceFront", 0, 1);
  fis.add_input("DistanceFrontLeft", 0, 1);
  fis.add_input("DistanceFrontRight", 0, 1);
  fis.add_input("AngleGoal", -1, 1);
  fis.add_input("Turn", -1, 1);
  fis.add_input("DistanceGoal", 0, 1);
  fis.add_output("Steer", -1, 1);
  for (std::size_t k = 0; k < count; ++k) {
    const MfRow& r = rows[k];
    int var = fis.find_input(r.variable);
    const VariableKind kind = var >= 0 ? VariableKind::Input : VariableKind::Output;
    if (var < 0) var = fis.find_output(r.variable);
    fis.add_term(kind, var, r.term,
                 Membership(r.shape, std::vector<double>(r.p, r.p + r.n), r.scale, r.lag_left, r.lag_right));
  }
  for (const auto& row : kRules) {
    Rule r;
    r.antecedents.assign(row, row + 6);
    r.consequents = {row[6]};
    fis.add_rule(r);
  }
  return fis;
}

}  // namespace iaofc::fuzzy
