#include "iaofc/optim/sparrow.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "iaofc/core/pi.hpp"

namespace iaofc::optim {

namespace {
enum : std::uint64_t { kIter = 21, kProducer = 22, kFollower = 23, kPick = 24, kScout = 25,
                       kLocal = 26, kFirefly = 27 };
constexpr double kEps = 1e-50;
}  // namespace

std::vector<OptionSpec> SparrowSearch::option_specs(Kind kind) {
  std::vector<OptionSpec> v = {
      {"pd", 0.2, "fraction of producers", {}, 0.0, 1.0},
      {"sd", 0.2, "fraction of scouts (danger warning)", {}, 0.0, 1.0},
      {"st", 0.8, "safety threshold ST", {}, 0.0, 1.0}};
  if (kind == Kind::FASSA) {
    v.push_back({"beta0", 1.0, "firefly attractiveness at distance 0", {}, 0.0, 10.0});
    v.push_back({"gamma", 1.0, "firefly light absorption (box-normalised distance)", {}, 0.0, 1e6});
    v.push_back({"alpha0", 0.2, "firefly random step (fraction of ub - lb), decays as 0.97^t",
                 {}, 0.0, 10.0});
  }
  return v;
}

SparrowSearch::SparrowSearch(Kind kind, const Vector& lower, const Vector& upper,
                             const Settings& s, const Options& o)
    : Algorithm(kind == Kind::SSA ? "SSA" : kind == Kind::LSSA ? "LSSA" : "FASSA", lower, upper, s),
      kind_(kind) {
  OptionReader r(name(), option_specs(kind), o);
  pd_ = r.number("pd");
  sd_ = r.number("sd");
  st_ = r.number("st");
  if (kind == Kind::FASSA) {
    beta0_ = r.number("beta0");
    gamma_ = r.number("gamma");
    alpha0_ = r.number("alpha0");
  }
  n_producers_ = std::min(N_, std::max(1, static_cast<int>(std::lround(pd_ * N_))));
}

void SparrowSearch::propose(int step, RowMatrix& cand) {
  switch (step) {
    case 0: producers(cand); break;
    case 1: followers(cand); break;
    case 2: scouts(cand); break;
    default:
      if (kind_ == Kind::LSSA) local_search(cand);
      else fireflies(cand);
  }
}

bool SparrowSearch::accept(int step, const RowMatrix& cand, const Vector& f) {
  if (step == 3 && kind_ == Kind::LSSA) {
    if (cand.rows() == 1) pop_.greedy(target_, cand.row(0), f[0]);
    return false;
  }
  for (Eigen::Index k = 0; k < cand.rows(); ++k) pop_.greedy(rows_[k], cand.row(k), f[k]);
  return step < 2 || (step == 2 && kind_ != Kind::SSA);
}

void SparrowSearch::producers(RowMatrix& cand) {
  order_.resize(N_);
  std::iota(order_.begin(), order_.end(), 0);
  std::stable_sort(order_.begin(), order_.end(),
                   [&](int a, int b) { return pop_.f[a] < pop_.f[b]; });
  Stream it = iteration_stream(kIter);
  const double R2 = it.uniform();
  const bool lens = kind_ == Kind::LSSA;
  const double k = std::pow(1.0 + std::sqrt(static_cast<double>(t_) / T_), 10.0);
  const int n = n_producers_;
  cand.resize(lens ? 2 * n : n, D_);
  rows_.resize(cand.rows());
  for (int p = 0; p < n; ++p) {
    const int i = order_[p];
    Stream r = stream(static_cast<std::uint64_t>(i), kProducer);
    rows_[p] = i;
    if (R2 < st_) {
      const double alpha = r.uniform_open0();
      const double s = std::exp(-(p + 1.0) / (alpha * T_));
      for (int j = 0; j < D_; ++j) cand(p, j) = pop_.X(i, j) * s;
    } else {
      const double Q = r.normal();
      for (int j = 0; j < D_; ++j) cand(p, j) = pop_.X(i, j) + Q;
    }
    if (lens) {
      rows_[n + p] = i;
      for (int j = 0; j < D_; ++j) {
        const double c = lb_[j] + ub_[j];
        cand(n + p, j) = c / 2.0 + c / (2.0 * k) - pop_.X(i, j) / k;
      }
    }
  }
}

void SparrowSearch::followers(RowMatrix& cand) {
  const int P = pop_.argbest(), W = pop_.argworst();
  const int n = N_ - n_producers_;
  const double a = 2.0 - 2.0 * t_ / T_;
  cand.resize(n, D_);
  rows_.resize(n);
  for (int q = 0; q < n; ++q) {
    const int rank = n_producers_ + q;  // 0-based rank in the sorted population
    const int i = order_[rank];
    rows_[q] = i;
    Stream r = stream(static_cast<std::uint64_t>(i), kFollower);
    if (rank + 1 > N_ / 2) {  // starving: fly elsewhere
      const double Q = r.normal();
      const double sq = (rank + 1.0) * (rank + 1.0);
      for (int j = 0; j < D_; ++j) cand(q, j) = Q * std::exp((pop_.X(W, j) - pop_.X(i, j)) / sq);
    } else if (kind_ == Kind::LSSA) {  // sine-cosine guidance toward the best producer
      for (int j = 0; j < D_; ++j) {
        const double r2 = r.uniform(0.0, 2.0 * core::kPi), r3 = r.uniform(0.0, 2.0), r4 = r.uniform();
        const double g = r4 < 0.5 ? std::sin(r2) : std::cos(r2);
        cand(q, j) = pop_.X(i, j) + a * g * std::abs(r3 * pop_.X(P, j) - pop_.X(i, j));
      }
    } else {  // X_P + (|X - X_P| A+) L, A+ = A^T / D for A in {-1, 1}^D
      double s = 0.0;
      for (int j = 0; j < D_; ++j) {
        const double A = r.uniform() < 0.5 ? -1.0 : 1.0;
        s += std::abs(pop_.X(i, j) - pop_.X(P, j)) * A;
      }
      s /= D_;
      for (int j = 0; j < D_; ++j) cand(q, j) = pop_.X(P, j) + s;
    }
  }
}

void SparrowSearch::scouts(RowMatrix& cand) {
  const int n = sd_ > 0.0 ? std::max(1, static_cast<int>(std::lround(sd_ * N_))) : 0;
  std::vector<int>& idx = scout_pick_;
  idx.resize(N_);
  std::iota(idx.begin(), idx.end(), 0);
  Stream pick = iteration_stream(kPick);
  for (int k = 0; k < n; ++k) {
    const int j = k + static_cast<int>(pick.below(static_cast<std::uint64_t>(N_ - k)));
    std::swap(idx[k], idx[j]);
  }
  const int B = pop_.argbest(), W = pop_.argworst();
  const Vector& fit = pop_.finite_f();  // arithmetic below: no infinities
  const double fb = fit[B], fw = fit[W];
  cand.resize(n, D_);
  rows_.resize(n);
  for (int k = 0; k < n; ++k) {
    const int i = idx[k];
    rows_[k] = i;
    Stream r = stream(static_cast<std::uint64_t>(i), kScout);
    if (fit[i] > fb) {
      for (int j = 0; j < D_; ++j)
        cand(k, j) = pop_.X(B, j) + r.normal() * std::abs(pop_.X(i, j) - pop_.X(B, j));
    } else {
      const double K = r.uniform(-1.0, 1.0), den = (fit[i] - fw) + kEps;
      for (int j = 0; j < D_; ++j)
        cand(k, j) = pop_.X(i, j) + K * (std::abs(pop_.X(i, j) - pop_.X(W, j)) / den);
    }
  }
}

void SparrowSearch::local_search(RowMatrix& cand) {
  target_ = pop_.argbest();
  Stream r = iteration_stream(kLocal);
  cand.resize(1, D_);
  int a = 0, b = 0;
  if (N_ >= 3) {
    while (a == target_) a = static_cast<int>(r.below(N_));
    while (b == target_ || b == a) b = static_cast<int>(r.below(N_));
  }
  const int jr = static_cast<int>(r.below(static_cast<std::uint64_t>(D_)));
  for (int j = 0; j < D_; ++j) {
    const double xb = pop_.X(target_, j);
    const bool cross = r.uniform() < 0.9 || j == jr;
    cand(0, j) = cross ? xb + 0.5 * (pop_.X(a, j) - pop_.X(b, j)) : xb;
  }
}

void SparrowSearch::fireflies(RowMatrix& cand) {
  const int B = pop_.argbest();
  const double alpha = alpha0_ * std::pow(0.97, t_);
  cand.resize(N_ - 1, D_);
  rows_.clear();
  for (int i = 0; i < N_; ++i) {
    if (i == B) continue;
    const Eigen::Index k = static_cast<Eigen::Index>(rows_.size());
    rows_.push_back(i);
    Stream r = stream(static_cast<std::uint64_t>(i), kFirefly);
    double d2 = 0.0;
    for (int j = 0; j < D_; ++j) {
      const double w = ub_[j] > lb_[j] ? (pop_.X(i, j) - pop_.X(B, j)) / (ub_[j] - lb_[j]) : 0.0;
      d2 += w * w;
    }
    const double beta = beta0_ * std::exp(-gamma_ * d2);
    for (int j = 0; j < D_; ++j)
      cand(k, j) = pop_.X(i, j) + beta * (pop_.X(B, j) - pop_.X(i, j)) +
                   alpha * (r.uniform() - 0.5) * (ub_[j] - lb_[j]);
  }
}

}  // namespace iaofc::optim
