#include "common.hpp"

namespace iaofc::bind {
void init_optim(nb::module_ m) { (void)m; }
}  // namespace iaofc::bind
