#include "iaofc/optim/woa.hpp"

#include <cmath>
#include <limits>

#include "iaofc/core/pi.hpp"

namespace iaofc::optim {

namespace {
enum : std::uint64_t { kMove = 11, kRunInit = 12 };
}

std::vector<OptionSpec> WOA::option_specs() {
  return {{"variant", std::string("reference"),
           "'reference' (WOA.m: random whale per dimension, in-place moves) or 'per-whale' "
           "(one random whale per whale from the previous population)",
           {"reference", "per-whale"}}};
}

WOA::WOA(const Vector& lower, const Vector& upper, const Settings& s, const Options& o)
    : Algorithm("WOA", lower, upper, s) {
  OptionReader r("WOA", option_specs(), o);
  reference_ = r.text("variant") == "reference";
}

void WOA::propose(int, RowMatrix& cand) {
  if (reference_) {
    // WOA.m: t = 0 at the first move; Positions is updated in place, so X_rand(j) may
    // already be a moved (unclipped) value.
    const double t = static_cast<double>(t_ - 1);
    const double a = 2.0 - 2.0 * t / T_;
    const double a2 = -1.0 - t / T_;
    const Vector& xb = best_x();
    cand = pop_.X;
    for (int i = 0; i < N_; ++i) {
      Stream r = stream(static_cast<std::uint64_t>(i), kMove);
      const double A = 2.0 * a * r.uniform() - a, C = 2.0 * r.uniform();
      const double l = (a2 - 1.0) * r.uniform() + 1.0, p = r.uniform();
      for (int j = 0; j < D_; ++j) {
        const double x = cand(i, j);
        if (p < 0.5) {
          const double L = std::abs(A) >= 1.0
                               ? cand(static_cast<int>(r.below(static_cast<std::uint64_t>(N_))), j)
                               : xb[j];
          cand(i, j) = L - A * std::abs(C * L - x);
        } else {
          cand(i, j) = std::abs(xb[j] - x) * std::exp(l) * std::cos(2.0 * core::kPi * l) + xb[j];
        }
      }
    }
    return;
  }
  const double a = 2.0 - 2.0 * t_ / T_;
  const double a2 = -1.0 - static_cast<double>(t_) / T_;  // l ~ U[a2, 1], as in WOA.m
  const Vector& xb = best_x();
  cand.resize(N_, D_);
  for (int i = 0; i < N_; ++i) {
    Stream r = stream(static_cast<std::uint64_t>(i), kMove);
    const double A = 2.0 * a * r.uniform() - a, C = 2.0 * r.uniform();
    const double l = (a2 - 1.0) * r.uniform() + 1.0, p = r.uniform();
    const int R = static_cast<int>(r.below(static_cast<std::uint64_t>(N_)));
    for (int j = 0; j < D_; ++j) {
      const double x = pop_.X(i, j);
      if (p < 0.5) {
        const double L = std::abs(A) >= 1.0 ? pop_.X(R, j) : xb[j];
        cand(i, j) = L - A * std::abs(C * L - x);
      } else {
        cand(i, j) = std::abs(xb[j] - x) * std::exp(l) * std::cos(2.0 * core::kPi * l) + xb[j];
      }
    }
  }
}

bool WOA::accept(int, const RowMatrix& cand, const Vector& f) {
  pop_.X = cand;
  pop_.f = f;
  return false;
}

}  // namespace iaofc::optim
