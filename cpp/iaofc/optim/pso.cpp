#include "iaofc/optim/pso.hpp"

#include <cmath>
#include <limits>

namespace iaofc::optim {

namespace {
enum : std::uint64_t { kMove = 11, kRunInit = 12 };
}

std::vector<OptionSpec> PSO::option_specs() {
  return {{"w_max", 0.9, "initial inertia weight", {}, 0.0, 10.0},
          {"w_min", 0.4, "final inertia weight", {}, 0.0, 10.0},
          {"c1", 2.0, "cognitive coefficient", {}, 0.0, 10.0},
          {"c2", 2.0, "social coefficient", {}, 0.0, 10.0},
          {"vmax", 0.2, "velocity clamp as a fraction of (ub - lb)", {}, 0.0, 10.0}};
}

PSO::PSO(const Vector& lower, const Vector& upper, const Settings& s, const Options& o)
    : Algorithm("PSO", lower, upper, s) {
  OptionReader r("PSO", option_specs(), o);
  w_max_ = r.number("w_max");
  w_min_ = r.number("w_min");
  c1_ = r.number("c1");
  c2_ = r.number("c2");
  vmax_ = r.number("vmax");
}

void PSO::start() {
  x_ = pop_.X;
  v_.setZero(N_, D_);
}

void PSO::propose(int, RowMatrix& cand) {
  const double w = w_max_ - (w_max_ - w_min_) * (t_ - 1) / std::max(1, T_ - 1);
  const int g = pop_.argbest();
  cand.resize(N_, D_);
  for (int i = 0; i < N_; ++i) {
    Stream r = stream(static_cast<std::uint64_t>(i), kMove);
    for (int j = 0; j < D_; ++j) {
      const double vm = vmax_ * (ub_[j] - lb_[j]);
      double v = w * v_(i, j) + c1_ * r.uniform() * (pop_.X(i, j) - x_(i, j)) +
                 c2_ * r.uniform() * (pop_.X(g, j) - x_(i, j));
      v = std::min(vm, std::max(-vm, v));
      v_(i, j) = v;
      cand(i, j) = x_(i, j) + v;
    }
  }
}

bool PSO::accept(int, const RowMatrix& cand, const Vector& f) {
  x_ = cand;
  for (int i = 0; i < N_; ++i) pop_.greedy(i, cand.row(i), f[i]);
  return false;
}

}  // namespace iaofc::optim
