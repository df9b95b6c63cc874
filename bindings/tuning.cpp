// iaofc._core.tuning: ParameterSpace, NavigationProblem, TuningRun. Argument conversion
// and GIL release only; the logic is in cpp/iaofc/tuning.
#include <nanobind/stl/map.h>
#include <nanobind/stl/shared_ptr.h>
#include <nanobind/stl/variant.h>

#include "common.hpp"
#include "iaofc/tuning/navigation_problem.hpp"
#include "iaofc/tuning/parameter_space.hpp"
#include "iaofc/tuning/tuning_run.hpp"

namespace iaofc::bind {
namespace {

using tuning::NavigationProblem;
using tuning::ParameterSpace;
using tuning::TuningRun;
using RowMatrix = optim::RowMatrix;
using CMatrix = nb::DRef<const RowMatrix>;

template <class T>
nb::ndarray<nb::numpy, T, nb::ndim<1>> to_numpy(const std::vector<T>& v) {
  auto* data = new std::vector<T>(v);
  nb::capsule owner(data, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T, nb::ndim<1>>(data->data(), {data->size()}, owner);
}

// Episode results as a dict of arrays of shape (rows, maps, seeds).
nb::dict episode_arrays(const std::vector<sim::EpisodeResult>& r, std::size_t rows,
                        std::size_t maps, std::size_t seeds) {
  nb::dict d;
  auto field = [&](const char* name, auto get) {
    using T = decltype(get(r[0]));
    auto* data = new std::vector<T>(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) (*data)[i] = get(r[i]);
    nb::capsule owner(data, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
    d[name] = nb::ndarray<nb::numpy, T, nb::ndim<3>>(data->data(), {rows, maps, seeds}, owner);
  };
  if (r.empty()) return d;
  field("outcome", [](const sim::EpisodeResult& e) { return static_cast<int>(e.outcome); });
  field("steps", [](const sim::EpisodeResult& e) { return e.steps; });
  field("time", [](const sim::EpisodeResult& e) { return e.time; });
  field("path_length", [](const sim::EpisodeResult& e) { return e.path_length; });
  field("min_clearance", [](const sim::EpisodeResult& e) { return e.min_clearance; });
  field("mean_clearance", [](const sim::EpisodeResult& e) { return e.mean_clearance; });
  field("heading_smoothness", [](const sim::EpisodeResult& e) { return e.heading_smoothness; });
  field("omega_smoothness", [](const sim::EpisodeResult& e) { return e.omega_smoothness; });
  field("compute_time_per_step", [](const sim::EpisodeResult& e) { return e.compute_time_per_step; });
  field("final_distance", [](const sim::EpisodeResult& e) { return e.final_distance; });
  field("cost", [](const sim::EpisodeResult& e) { return e.cost; });
  return d;
}

// r, once no other thread is stepping it (RuntimeError otherwise).
template <class T>
T& idle(T& r) {
  r.busy().check_idle("TuningRun");
  return r;
}

}  // namespace

void init_tuning(nb::module_ m) {
  nb::class_<ParameterSpace>(m, "ParameterSpace")
      .def("__init__",
           [](ParameterSpace* self, const fuzzy::FuzzySystem& sys, const std::string& tune,
              const std::vector<std::string>& freeze, bool split_lag, double radius) {
             new (self) ParameterSpace(sys, tuning::Selection::parse(tune, freeze, split_lag, radius));
           },
           nb::arg("system"), nb::arg("tune") = "all", nb::arg("freeze") = std::vector<std::string>{},
           nb::arg("split_lag") = false, nb::arg("radius") = 0.0)
      .def_prop_ro("dim", &ParameterSpace::dim)
      .def_prop_ro("names", &ParameterSpace::names)
      .def_prop_ro("lower", [](const ParameterSpace& s) { return optim::Vector(s.lower()); })
      .def_prop_ro("upper", [](const ParameterSpace& s) { return optim::Vector(s.upper()); })
      .def_prop_ro("hard_lower", [](const ParameterSpace& s) { return optim::Vector(s.hard_lower()); })
      .def_prop_ro("hard_upper", [](const ParameterSpace& s) { return optim::Vector(s.hard_upper()); })
      .def_prop_ro("base", &ParameterSpace::base)
      .def("encode", &ParameterSpace::encode, nb::arg("system"))
      .def("decode",
           [](const ParameterSpace& s, const Eigen::Ref<const optim::Vector>& x) {
             if (x.size() != s.dim())
               throw std::invalid_argument("x has length " + std::to_string(x.size()) +
                                           ", expected " + std::to_string(s.dim()));
             return s.decode(x.data());
           },
           nb::arg("x"))
      .def("repair",
           [](const ParameterSpace& s, const Eigen::Ref<const optim::Vector>& x) {
             if (x.size() != s.dim())
               throw std::invalid_argument("x has length " + std::to_string(x.size()) +
                                           ", expected " + std::to_string(s.dim()));
             return s.repair(x.data());
           },
           nb::arg("x"));

  nb::class_<tuning::NavigationOptions>(m, "NavigationOptions",
                                        "Everything a NavigationProblem runs besides its space and maps.")
      .def(nb::init<>())
      .def_rw("episode", &tuning::NavigationOptions::episode,
              "The episodes' options (robot, noise, tolerance, timeout; the seed is replaced per episode).")
      .def_rw("seeds", &tuning::NavigationOptions::seeds, "Episode (sensor-noise) seeds run on every map.")
      .def_rw("speed", &tuning::NavigationOptions::speed, "The fuzzy controller's speed law.")
      .def_rw("type1", &tuning::NavigationOptions::type1,
              "Drive with the decoded system made type-1 (lag 0, scale 1).")
      .def_rw("threads", &tuning::NavigationOptions::threads, "OpenMP threads; <= 0: OpenMP's default.");

  nb::class_<tuning::LaneUse>(m, "LaneUse",
                              "Where a NavigationProblem's threads spent its batches (summed since it was made).")
      .def_ro("batches", &tuning::LaneUse::batches)
      .def_ro("batch_seconds", &tuning::LaneUse::batch_seconds, "Wall time of the batches.")
      .def_ro("lane_seconds", &tuning::LaneUse::lane_seconds, "Per thread, the wall time inside episodes.")
      .def_prop_ro("busy_fraction", &tuning::LaneUse::busy_fraction,
                   "sum(lane_seconds) / (threads * batch_seconds).");

  nb::class_<NavigationProblem>(m, "NavigationProblem")
      .def("__init__",
           [](NavigationProblem* self, std::shared_ptr<ParameterSpace> space, std::vector<sim::Map> maps,
              tuning::NavigationOptions options) {
             new (self) NavigationProblem(std::move(space), std::move(maps), std::move(options));
           },
           nb::arg("space"), nb::arg("maps"), nb::arg("options") = tuning::NavigationOptions{},
           "The mean episode cost of a candidate over every (map, seed) episode of `options`.")
      .def("__init__",
           [](NavigationProblem* self, std::shared_ptr<ParameterSpace> space,
              std::vector<sim::Map> maps, std::vector<std::uint64_t> seeds, int max_steps,
              double goal_tolerance, double noise_sigma, double noise_dropout, bool clearance,
              bool type1, int threads) {
             if (PyErr_WarnEx(PyExc_DeprecationWarning,
                              "NavigationProblem(space, maps, seeds, max_steps, ...) is deprecated; "
                              "pass options=NavigationOptions()", 1) != 0)
               throw nb::python_error();
             tuning::NavigationOptions o;
             o.seeds = std::move(seeds);
             o.episode.max_steps = max_steps;
             o.episode.goal_tolerance = goal_tolerance;
             o.episode.noise.sigma = noise_sigma;
             o.episode.noise.dropout = noise_dropout;
             o.episode.clearance = clearance;
             o.type1 = type1;
             o.threads = threads;
             new (self) NavigationProblem(std::move(space), std::move(maps), std::move(o));
           },
           nb::arg("space"), nb::arg("maps"), nb::arg("seeds"), nb::arg("max_steps"),
           nb::arg("goal_tolerance"), nb::arg("noise_sigma"), nb::arg("noise_dropout"),
           nb::arg("clearance"), nb::arg("type1"), nb::arg("threads"),
           "Deprecated (DeprecationWarning): the positional form; use options=NavigationOptions().")
      .def_prop_ro("options", [](const NavigationProblem& p) { return p.options(); },
                   "A copy of the problem's options.")
      .def_prop_ro("dim", &NavigationProblem::dim)
      .def_prop_ro("threads", &NavigationProblem::threads)
      .def_prop_ro("episodes_per_candidate", &NavigationProblem::episodes_per_candidate)
      .def("lane_use",
           [](const NavigationProblem& p) {
             nb::gil_scoped_release release;  // waits for a batch another thread is running
             return p.lane_use();
           },
           "Where the threads spent the batches so far (a copy).")
      .def("reset_lane_use", &NavigationProblem::reset_lane_use, nb::call_guard<nb::gil_scoped_release>())
      .def("evaluate",
           [](const NavigationProblem& p, CMatrix X) {
             optim::Vector f(X.rows());
             {
               nb::gil_scoped_release release;
               interruptible([&] { p.evaluate_batch(X, f); });
             }
             return f;
           },
           nb::arg("X"),
           "Mean episode cost of every row of X (N x dim).")
      .def("episodes",
           [](const NavigationProblem& p, CMatrix X) {
             std::vector<sim::EpisodeResult> r;
             {
               nb::gil_scoped_release release;
               r = interruptible([&] { return p.episodes(X); });
             }
             return episode_arrays(r, X.rows(), p.maps().size(), p.options().seeds.size());
           },
           nb::arg("X"), "Every episode's metrics, arrays of shape (rows, maps, seeds).");

  nb::class_<TuningRun>(m, "TuningRun")
      .def("__init__",
           [](TuningRun* self, std::shared_ptr<NavigationProblem> problem, const std::string& method,
              int pop_size, int max_iter, std::uint64_t seed, std::uint64_t run,
              long long max_evals, const optim::Options& options,
              const std::optional<optim::RowMatrix>& x0) {
             optim::Settings s;
             if (x0) s.x0 = *x0;
             s.pop_size = pop_size;
             s.max_iter = max_iter;
             s.seed = seed;
             s.run = run;
             s.max_evals = max_evals;
             new (self) TuningRun(std::move(problem), method, s, options);
           },
           nb::arg("problem"), nb::arg("method"), nb::arg("pop_size"), nb::arg("max_iter"),
           nb::arg("seed"), nb::arg("run") = 0, nb::arg("max_evals") = -1,
           nb::arg("options") = optim::Options{}, nb::arg("x0") = nb::none())
      .def("step",
           [](TuningRun& r, int iterations) {
             const optim::BusyFlag::Hold hold(r.busy(), "TuningRun");  // taken before the GIL is released
             nb::gil_scoped_release release;
             return interruptible([&] { return r.step(iterations); });
           },
           nb::arg("iterations"))
      .def_prop_ro("done", [](const TuningRun& r) { return idle(r).done(); })
      .def_prop_ro("iterations", [](const TuningRun& r) { return idle(r).iterations(); })
      .def_prop_ro("max_iter", [](const TuningRun& r) { return idle(r).max_iter(); })
      .def_prop_ro("nfev", [](const TuningRun& r) { return idle(r).nfev(); })
      .def_prop_ro("evaluated", [](const TuningRun& r) { return idle(r).evaluated(); })
      .def_prop_ro("replaying", [](const TuningRun& r) { return idle(r).replaying(); })
      .def_prop_ro("best_x", [](const TuningRun& r) { return optim::Vector(idle(r).best_x()); })
      .def_prop_ro("best_f", [](const TuningRun& r) { return idle(r).best_f(); })
      .def_prop_ro("history", [](const TuningRun& r) { return idle(r).history(); })
      .def_prop_rw(
          "log_hashes", [](const TuningRun& r) { return idle(r).log_hashes(); },
          [](TuningRun& r, bool on) { idle(r).set_log_hashes(on); },
          "Whether the log keeps each batch's hash (a checkpoint needs them); set before the first step.")
      .def("get_log",
           [](const TuningRun& r) {
             const auto& l = idle(r).log();
             return nb::make_tuple(to_numpy(l.batch_sizes), to_numpy(l.batch_hashes),
                                   to_numpy(l.values), l.iterations);
           },
           "(batch sizes, batch hashes, values, iterations) of every batch evaluated so far.")
      .def("set_replay",
           [](TuningRun& r, std::vector<std::int64_t> sizes, std::vector<std::uint64_t> hashes,
              std::vector<double> values) {
             idle(r);
             tuning::EvaluationLog l;
             l.batch_sizes = std::move(sizes);
             l.batch_hashes = std::move(hashes);
             l.values = std::move(values);
             r.set_replay(std::move(l));
           },
           nb::arg("sizes"), nb::arg("hashes"), nb::arg("values"));
}

}  // namespace iaofc::bind
