// iaofc._core.optim: argument conversion and GIL release only; the logic lives in
// cpp/iaofc/optim (algorithms, driver) and python/iaofc/optim.py (minimize).
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/variant.h>

#include "common.hpp"
#include "iaofc/optim/ao.hpp"
#include "iaofc/optim/driver.hpp"
#include "iaofc/optim/evaluator.hpp"
#include "iaofc/optim/functions.hpp"
#include "iaofc/optim/registry.hpp"

namespace iaofc::bind {

namespace {
using namespace iaofc::optim;
using namespace nb::literals;
using RowRef = nb::DRef<const RowMatrix>;
using VecRef = nb::DRef<const Eigen::VectorXd>;

Settings settings(int pop_size, int max_iter, long long max_evals, std::uint64_t seed,
                  std::uint64_t run, const std::optional<RowMatrix>& x0 = std::nullopt) {
  Settings s;
  if (x0) s.x0 = *x0;
  s.pop_size = pop_size;
  s.max_iter = max_iter;
  s.max_evals = max_evals;
  s.seed = seed;
  s.run = run;
  return s;
}

Eigen::VectorXd evaluate(const Problem& p, const RowRef& X) {
  if (X.cols() != p.dim())
    throw std::invalid_argument("expected points of dimension " + std::to_string(p.dim()) +
                                ", got " + std::to_string(X.cols()));
  Eigen::VectorXd f(X.rows());
  const BatchEvaluator evaluator(p);
  evaluator(X, f);
  return f;
}
// a, once no other thread is running it (RuntimeError otherwise; docs/threads.md).
template <class T>
T& idle(T& a) {
  a.busy().check_idle("Algorithm");
  return a;
}
}  // namespace

void init_optim(nb::module_ m) {
  nb::class_<Problem>(m, "Problem",
                      "A native problem: box bounds and a thread-safe batch objective.")
      .def_prop_ro("dim", &Problem::dim)
      .def_prop_ro("lower", [](const Problem& p) { return Eigen::VectorXd(p.lower()); })
      .def_prop_ro("upper", [](const Problem& p) { return Eigen::VectorXd(p.upper()); })
      .def_prop_ro("name", &Problem::name)
      .def_prop_ro("parallelises_batch", &Problem::parallelises_batch)
      .def("evaluate", &evaluate, "X"_a.noconvert(), nb::call_guard<nb::gil_scoped_release>(),
           "Objective values of the rows of X (N x D, float64, C order).");

  nb::class_<BenchmarkFunction, Problem>(m, "BenchmarkFunction")
      .def(nb::init<const std::string&, int, std::optional<std::uint64_t>, std::uint64_t, int>(),
           "name"_a, "dim"_a = 0, "shift"_a = nb::none(), "noise_seed"_a = 0, "cost"_a = 1)
      .def_prop_ro("optimum_value", &BenchmarkFunction::optimum)
      .def_prop_ro("x_opt", [](const BenchmarkFunction& f) { return Eigen::VectorXd(f.x_opt()); })
      .def_prop_ro("shift_vector",
                   [](const BenchmarkFunction& f) { return Eigen::VectorXd(f.shift_vector()); })
      .def_prop_ro("shifted", &BenchmarkFunction::shifted)
      .def_static("names", &BenchmarkFunction::names)
      .def_static("default_dim", &BenchmarkFunction::default_dim, "name"_a);

  nb::class_<Algorithm>(m, "Algorithm", "An optimizer driven by ask()/tell().")
      .def("ask", [](Algorithm& a) { return RowMatrix(idle(a).ask()); })
      .def("tell", [](Algorithm& a, const VecRef& f) { idle(a).tell(f); }, "f"_a)
      .def("run",
           [](Algorithm& a, const Problem& p, int iterations) {
             const BusyFlag::Hold hold(a.busy(), "Algorithm");  // taken before the GIL is released
             nb::gil_scoped_release release;
             return run_iterations(a, p, iterations);
           },
           "problem"_a, "iterations"_a,
           "Advance by up to `iterations` iterations on a native problem (GIL released); returns how many ran.")
      .def_prop_ro("done", [](const Algorithm& a) { return idle(a).done(); })
      .def_prop_ro("name", &Algorithm::name)
      .def_prop_ro("dim", &Algorithm::dim)
      .def_prop_ro("pop_size", &Algorithm::pop_size)
      .def_prop_ro("max_iter", &Algorithm::max_iter)
      .def_prop_ro("nit", [](const Algorithm& a) { return idle(a).iterations(); })
      .def_prop_ro("nfev", [](const Algorithm& a) { return idle(a).nfev(); })
      .def_prop_ro("budget_exhausted", [](const Algorithm& a) { return idle(a).budget_exhausted(); })
      .def_prop_ro("best_x", [](const Algorithm& a) { return Eigen::VectorXd(idle(a).best_x()); })
      .def_prop_ro("best_f", [](const Algorithm& a) { return idle(a).best_f(); })
      .def_prop_ro("history", [](const Algorithm& a) { return idle(a).history(); })
      .def_prop_ro("population_x", [](const Algorithm& a) { return RowMatrix(idle(a).population().X); })
      .def_prop_ro("population_f",
                   [](const Algorithm& a) { return Eigen::VectorXd(idle(a).population().f); });

  m.def(
      "make_algorithm",
      [](const std::string& method, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
         int pop_size, int max_iter, long long max_evals, std::uint64_t seed, std::uint64_t run,
         const Options& options, const std::optional<RowMatrix>& x0) {
        return make_algorithm(method, lower, upper,
                              settings(pop_size, max_iter, max_evals, seed, run, x0), options);
      },
      "method"_a, "lower"_a, "upper"_a, "pop_size"_a, "max_iter"_a, "max_evals"_a, "seed"_a,
      "run"_a, "options"_a, "x0"_a = nb::none());

  m.def(
      "run_many",
      [](const Problem& p, const std::string& method, const Options& options, int pop_size,
         int max_iter, long long max_evals, std::uint64_t seed, int runs, int first_run,
         const std::optional<RowMatrix>& x0) {
        std::vector<RunResult> res;
        {
          nb::gil_scoped_release release;
          res = run_many(p, method, options, settings(pop_size, max_iter, max_evals, seed, 0, x0),
                         runs, first_run, signal_check());
        }
        // Pack as arrays; histories shorter than the longest are padded with their last value.
        std::size_t H = 0;
        for (const auto& r : res) H = std::max(H, r.history.size());
        RowMatrix X(runs, p.dim()), hist(runs, static_cast<Eigen::Index>(H));
        Eigen::VectorXd fun(runs), wall(runs);
        Eigen::VectorXd nfev(runs), nit(runs);
        for (int r = 0; r < runs; ++r) {
          X.row(r) = res[r].x.transpose();
          fun[r] = res[r].fun;
          nfev[r] = static_cast<double>(res[r].nfev);
          nit[r] = res[r].nit;
          wall[r] = res[r].wall_time;
          for (std::size_t k = 0; k < H; ++k)
            hist(r, static_cast<Eigen::Index>(k)) =
                res[r].history.empty() ? res[r].fun
                                       : res[r].history[std::min(k, res[r].history.size() - 1)];
        }
        return nb::make_tuple(X, fun, nfev, nit, hist, wall);
      },
      "problem"_a, "method"_a, "options"_a, "pop_size"_a, "max_iter"_a, "max_evals"_a, "seed"_a,
      "runs"_a, "first_run"_a = 0, "x0"_a = nb::none(),
      "Independent runs in parallel (OpenMP over runs); returns (x, fun, nfev, nit, history, "
      "wall_time) arrays.");

  m.def("methods", []() {
    nb::list out;
    for (const auto& mi : methods()) {
      nb::list opts;
      for (const auto& o : mi.options) opts.append(spec_dict(o));
      nb::dict d;
      d["name"] = mi.name;
      d["description"] = mi.description;
      d["options"] = opts;
      out.append(d);
    }
    return out;
  });
  m.def("set_num_threads", &set_num_threads, "n"_a);
  m.def("num_threads", &num_threads);
  m.def("levy_sigma", &levy_sigma, "beta"_a = 1.5);
}

}  // namespace iaofc::bind
