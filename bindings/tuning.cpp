#include "common.hpp"

namespace iaofc::bind {
void init_tuning(nb::module_ m) { (void)m; }
}  // namespace iaofc::bind
