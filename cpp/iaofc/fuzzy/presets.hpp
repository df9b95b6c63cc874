// Presets: the paper's controller (Tables 1, 2 and 7), exactly as printed.
#pragma once
#include "iaofc/fuzzy/fuzzy_system.hpp"

namespace iaofc::fuzzy {

// table = 1 (initial MFs) or 7 (tuned MFs); the 25 rules of Table 2 either way.
// Inputs: DistanceFront, DistanceFrontLeft, DistanceFrontRight, AngleGoal, Turn,
// DistanceGoal; output Steer. Throws std::invalid_argument for another table.
FuzzySystem paper_controller(int table);

}  // namespace iaofc::fuzzy
