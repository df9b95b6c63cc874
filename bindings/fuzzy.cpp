#include "common.hpp"

namespace iaofc::bind {
void init_fuzzy(nb::module_ m) { (void)m; }
}  // namespace iaofc::bind
