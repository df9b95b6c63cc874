// Rule: MATLAB's rule-matrix row. One term index per input and per output, 1-based;
// 0 = don't care (input) / no consequent (output), negative = NOT that term.
#pragma once
#include <vector>

namespace iaofc::fuzzy {

enum class Connective { And = 1, Or = 2 };

struct Rule {
  std::vector<int> antecedents;  // one per input
  std::vector<int> consequents;  // one per output
  double weight = 1.0;           // in [0, 1], multiplies the firing interval
  Connective connective = Connective::And;
};

}  // namespace iaofc::fuzzy
