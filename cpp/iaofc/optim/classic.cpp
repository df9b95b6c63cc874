#include "iaofc/optim/classic.hpp"

#include <cmath>
#include <limits>

namespace iaofc::optim {

namespace {
enum : std::uint64_t { kMove = 11, kRunInit = 12 };
}

// ---------------------------------------------------------------- PSO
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

// ---------------------------------------------------------------- leaders
void Leaders::reset(int D) {
  for (int k = 0; k < 3; ++k) {
    x[k] = Vector::Zero(D);
    f[k] = std::numeric_limits<double>::infinity();
  }
}

void Leaders::offer(const Eigen::Ref<const Vector>& p, double fp) {
  for (int k = 0; k < 3; ++k) {
    if (fp < f[k]) {
      for (int m = 2; m > k; --m) {
        x[m] = x[m - 1];
        f[m] = f[m - 1];
      }
      x[k] = p;
      f[k] = fp;
      return;
    }
    if (fp == f[k] && p == x[k]) return;  // already a leader
  }
}

// ---------------------------------------------------------------- GWO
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

// ---------------------------------------------------------------- PSOGWO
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

// ---------------------------------------------------------------- WOA
WOA::WOA(const Vector& lower, const Vector& upper, const Settings& s, const Options& o)
    : Algorithm("WOA", lower, upper, s) {
  OptionReader("WOA", option_specs(), o);
}

void WOA::propose(int, RowMatrix& cand) {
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
        cand(i, j) = std::abs(xb[j] - x) * std::exp(l) * std::cos(2.0 * M_PI * l) + xb[j];
      }
    }
  }
}

bool WOA::accept(int, const RowMatrix& cand, const Vector& f) {
  pop_.X = cand;
  pop_.f = f;
  return false;
}

// ---------------------------------------------------------------- DE
std::vector<OptionSpec> DE::option_specs() {
  return {{"F", 0.5, "differential weight", {}, 0.0, 2.0},
          {"CR", 0.9, "crossover probability", {}, 0.0, 1.0}};
}

DE::DE(const Vector& lower, const Vector& upper, const Settings& s, const Options& o)
    : Algorithm("DE", lower, upper, s) {
  OptionReader r("DE", option_specs(), o);
  F_ = r.number("F");
  CR_ = r.number("CR");
}

void DE::propose(int, RowMatrix& cand) {
  cand.resize(N_, D_);
  for (int i = 0; i < N_; ++i) {
    Stream r = stream(static_cast<std::uint64_t>(i), kMove);
    int a = i, b = i, c = i;  // three distinct agents other than i (when N allows)
    if (N_ >= 4) {
      while (a == i) a = static_cast<int>(r.below(N_));
      while (b == i || b == a) b = static_cast<int>(r.below(N_));
      while (c == i || c == a || c == b) c = static_cast<int>(r.below(N_));
    }
    const int jr = static_cast<int>(r.below(static_cast<std::uint64_t>(D_)));
    for (int j = 0; j < D_; ++j) {
      const bool cross = r.uniform() < CR_ || j == jr;
      cand(i, j) = cross ? pop_.X(a, j) + F_ * (pop_.X(b, j) - pop_.X(c, j)) : pop_.X(i, j);
    }
  }
}

bool DE::accept(int, const RowMatrix& cand, const Vector& f) {
  for (int i = 0; i < N_; ++i) pop_.greedy(i, cand.row(i), f[i]);
  return false;
}

}  // namespace iaofc::optim
