// Variable: a named input or output with a range and its terms (named MFs).
#pragma once
#include <string>
#include <vector>

#include "iaofc/fuzzy/membership.hpp"

namespace iaofc::fuzzy {

struct Term {
  std::string name;
  Membership mf;
};

struct Variable {
  std::string name;
  double min = 0.0;
  double max = 1.0;
  std::vector<Term> terms;

  // Index of the term with this name, or -1.
  int find_term(const std::string& term_name) const {
    for (std::size_t i = 0; i < terms.size(); ++i)
      if (terms[i].name == term_name) return static_cast<int>(i);
    return -1;
  }
};

}  // namespace iaofc::fuzzy
