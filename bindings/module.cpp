// The extension module iaofc._core: one init function per area, each in its own file.
#include "common.hpp"

NB_MODULE(_core, m) {
  m.doc() = "iaofc native core (fuzzy engine, optimizers, simulator, tuning)";
  m.attr("__version__") = IAOFC_VERSION_STRING;  // pyproject.toml's, read by CMake
  // C++ exceptions need no translation: std::invalid_argument / std::domain_error (and
  // iaofc::ParseError, whose message names the line) become ValueError by nanobind's default.
  iaofc::bind::init_fuzzy(m.def_submodule("fuzzy", "Interval type-2 fuzzy engine"));
  iaofc::bind::init_optim(m.def_submodule("optim", "Optimizers and benchmark functions"));
  iaofc::bind::init_sim(m.def_submodule("sim", "Navigation simulator"));
  iaofc::bind::init_tuning(m.def_submodule("tuning", "Controller tuning"));
}
