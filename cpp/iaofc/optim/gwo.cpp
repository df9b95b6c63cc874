#include "iaofc/optim/gwo.hpp"

#include <cmath>
#include <limits>

namespace iaofc::optim {

namespace {
enum : std::uint64_t { kMove = 11, kRunInit = 12 };
}

GWO::GWO(const Vector& lower, const Vector& upper, const Settings& s, const Options& o)
    : Algorithm("GWO", lower, upper, s) {
  OptionReader("GWO", option_specs(), o);
}

void GWO::start() {
  lead_.reset(D_);
  for (int i = 0; i < N_; ++i) lead_.offer(pop_.X.row(i).transpose(), pop_.f[i]);
}

void GWO::propose(int, RowMatrix& cand) {
  const double a = 2.0 - 2.0 * t_ / T_;
  cand.resize(N_, D_);
  for (int i = 0; i < N_; ++i) {
    Stream r = stream(static_cast<std::uint64_t>(i), kMove);
    for (int j = 0; j < D_; ++j) {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double A = 2.0 * a * r.uniform() - a, C = 2.0 * r.uniform();
        const double L = std::isfinite(lead_.f[k]) ? lead_.x[k][j] : lead_.x[0][j];
        sum += L - A * std::abs(C * L - pop_.X(i, j));
      }
      cand(i, j) = sum / 3.0;
    }
  }
}

bool GWO::accept(int, const RowMatrix& cand, const Vector& f) {
  pop_.X = cand;
  pop_.f = f;
  for (int i = 0; i < N_; ++i) lead_.offer(cand.row(i).transpose(), f[i]);
  return false;
}

}  // namespace iaofc::optim
