// C++ exceptions -> Python: std::invalid_argument and std::domain_error become
// ValueError (nanobind's default), iaofc::ParseError becomes ValueError with the
// line number in its message. Nothing else is needed here yet.
#include "common.hpp"

namespace iaofc::bind {
void init_errors(nb::module_) {}
}  // namespace iaofc::bind
