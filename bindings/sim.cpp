#include "common.hpp"

namespace iaofc::bind {
void init_sim(nb::module_ m) { (void)m; }
}  // namespace iaofc::bind
