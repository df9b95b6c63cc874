// Shared by the binding files: nanobind includes and the per-area init functions.
// Bindings only convert arguments, release the GIL and map exceptions; logic lives in cpp/.
#pragma once
#include <nanobind/nanobind.h>
#include <nanobind/eigen/dense.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/array.h>

#include <chrono>
#include <functional>
#include <variant>

#include "iaofc/core/interrupt.hpp"
#include "iaofc/core/options.hpp"

namespace iaofc::bind {
namespace nb = nanobind;
void init_fuzzy(nb::module_ m);
void init_optim(nb::module_ m);
void init_sim(nb::module_ m);
void init_tuning(nb::module_ m);

// An option's spec as Python sees it (optim.methods(), sim.controller_kinds()).
inline nb::dict spec_dict(const core::OptionSpec& o) {
  nb::dict d;
  d["name"] = o.name;
  if (std::holds_alternative<double>(o.default_value))
    d["default"] = std::get<double>(o.default_value);
  else
    d["default"] = std::get<std::string>(o.default_value);
  d["description"] = o.description;
  d["choices"] = o.choices;
  d["min"] = o.min;
  d["max"] = o.max;
  return d;
}

// Declared options (the optimizers', sensors' and controllers' registries) as a list of dicts.
inline nb::list option_specs(const std::vector<core::OptionSpec>& specs) {
  nb::list opts;
  for (const auto& o : specs) opts.append(spec_dict(o));
  return opts;
}

// For a native loop running with the GIL released on the thread that released it: cheap to
// call often; about every 0.1 s it takes the GIL and runs Python's signal handlers, throwing
// nb::python_error (KeyboardInterrupt after Ctrl-C) if one raised.
inline std::function<void()> signal_check() {
  using Clock = std::chrono::steady_clock;
  return [next = Clock::now() + std::chrono::milliseconds(100)]() mutable {
    const Clock::time_point now = Clock::now();
    if (now < next) return;
    next = now + std::chrono::milliseconds(100);
    nb::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw nb::python_error();
  };
}

// Runs f() with a core::Interrupt installed that checks Python's signals about every 0.1 s, so
// that the native loops f runs (batches, episodes, tuning steps) stop within a fraction of a
// second of Ctrl-C, on every thread, and the KeyboardInterrupt is raised. Call it with the GIL
// released, on the thread that released it.
template <class F>
decltype(auto) interruptible(F&& f) {
  core::Interrupt interrupt([] {
    nb::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw nb::python_error();
  });
  const core::Interrupt::Scope scope(interrupt);
  try {
    return f();
  } catch (const core::Interrupted&) {
    interrupt.rethrow_cause();
    throw;
  }
}
}  // namespace iaofc::bind
