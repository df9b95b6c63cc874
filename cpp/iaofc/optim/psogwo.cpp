#include "iaofc/optim/psogwo.hpp"

#include <cmath>
#include <limits>

namespace iaofc::optim {

namespace {
enum : std::uint64_t { kMove = 11, kRunInit = 12 };
}

PSOGWO::PSOGWO(const Vector& lower, const Vector& upper, const Settings& s, const Options& o)
    : Algorithm("PSOGWO", lower, upper, s) {
  OptionReader("PSOGWO", option_specs(), o);
}

void PSOGWO::start() {
  lead_.reset(D_);
  for (int i = 0; i < N_; ++i) lead_.offer(pop_.X.row(i).transpose(), pop_.f[i]);
  v_.resize(N_, D_);
  Stream r = iteration_stream(kRunInit);  // t_ = 0: drawn once per run
  w_ = 0.5 + r.uniform() / 2.0;
  for (int i = 0; i < N_; ++i)
    for (int j = 0; j < D_; ++j) v_(i, j) = 0.3 * r.normal();
}

void PSOGWO::propose(int, RowMatrix& cand) {
  const double a = 2.0 - 2.0 * t_ / T_;
  cand.resize(N_, D_);
  for (int i = 0; i < N_; ++i) {
    Stream r = stream(static_cast<std::uint64_t>(i), kMove);
    for (int j = 0; j < D_; ++j) {
      const double x = pop_.X(i, j);
      double X[3];
      for (int k = 0; k < 3; ++k) {
        const double A = 2.0 * a * r.uniform() - a;
        const double L = std::isfinite(lead_.f[k]) ? lead_.x[k][j] : lead_.x[0][j];
        X[k] = L - A * std::abs(0.5 * L - w_ * x);
      }
      const double r1 = r.uniform(), r2 = r.uniform(), r3 = r.uniform();
      v_(i, j) = w_ * (v_(i, j) + 0.5 * r1 * (X[0] - x) + 0.5 * r2 * (X[1] - x) +
                       0.5 * r3 * (X[2] - x));
      cand(i, j) = x + v_(i, j);
    }
  }
}

bool PSOGWO::accept(int, const RowMatrix& cand, const Vector& f) {
  pop_.X = cand;
  pop_.f = f;
  for (int i = 0; i < N_; ++i) lead_.offer(cand.row(i).transpose(), f[i]);
  return false;
}

}  // namespace iaofc::optim
