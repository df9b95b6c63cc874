// FuzzySystem: conversions to other systems.
#include "iaofc/fuzzy/fuzzy_system.hpp"

namespace iaofc::fuzzy {

FuzzySystem FuzzySystem::to_type1() const {
  FuzzySystem t = *this;
  t.type2_ = false;
  for (auto* vs : {&t.inputs_, &t.outputs_})
    for (auto& v : *vs)
      for (auto& term : v.terms) {
        term.mf.scale = 1.0;
        term.mf.lag_left = 0.0;
        term.mf.lag_right = 0.0;
      }
  for (std::size_t o = 0; o < t.outputs_.size(); ++o) t.resample(static_cast<int>(o));
  t.compile_inputs();
  return t;
}

}  // namespace iaofc::fuzzy
