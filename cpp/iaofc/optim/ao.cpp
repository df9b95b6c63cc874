#include "iaofc/optim/ao.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include "iaofc/core/cpu.hpp"
#if IAOFC_AVX2_DISPATCH
#include <immintrin.h>
#endif

#include "iaofc/core/pi.hpp"

namespace iaofc::optim {

namespace {
// Stream purposes (any distinct constants).
enum : std::uint64_t { kIter = 1, kMain = 2, kScoutPick = 3, kScout = 4, kPerturb = 5 };
constexpr double kBeta = 1.5;
constexpr double kEps = 1e-50;  // SSA's "smallest constant"; small enough, no overflow
}  // namespace

double cbrt_positive(double x) {
  // fdlibm's initial guess on the high word (about 5 bits), then three Halley steps
  // (cubic convergence: 5 -> 15 -> 45 -> 53 bits). glibc's cbrt and pow are several
  // times slower and dominated AO's run time.
  if (!(x >= 1e-100 && x <= 1e100)) return std::cbrt(x);  // y^3 stays in range below
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  std::uint64_t hi = bits >> 32;
  hi = hi / 3 + 715094163u;
  bits = hi << 32;
  double y;
  std::memcpy(&y, &bits, sizeof y);
  for (int k = 0; k < 3; ++k) {
    const double y3 = y * y * y;
    y = y * (y3 + 2.0 * x) / (2.0 * y3 + x);
  }
  return y;
}

#if IAOFC_AVX2_DISPATCH
namespace {
// cbrt_positive_n on four lanes, in place: the same guesses (the division by 3 as the product by
// 0xAAAAAAAB >> 33, exact for 32-bit words), the same Halley steps, std::cbrt outside
// [1e-100, 1e100], so the same values. Returns how many leading elements it did (a multiple of 4).
__attribute__((target("avx2"))) int cbrt_positive_avx2(double* x, int m) {
  const __m256d two = _mm256_set1_pd(2.0), lo = _mm256_set1_pd(1e-100), hi = _mm256_set1_pd(1e100);
  const __m256i third = _mm256_set1_epi64x(0xAAAAAAABll), bias = _mm256_set1_epi64x(715094163);
  int k = 0;
  for (; k + 4 <= m; k += 4) {
    const __m256d xv = _mm256_loadu_pd(x + k);
    const __m256i top = _mm256_srli_epi64(_mm256_castpd_si256(xv), 32);
    const __m256i q = _mm256_add_epi64(_mm256_srli_epi64(_mm256_mul_epu32(top, third), 33), bias);
    __m256d yv = _mm256_castsi256_pd(_mm256_slli_epi64(q, 32));
    for (int it = 0; it < 3; ++it) {
      const __m256d y3 = _mm256_mul_pd(_mm256_mul_pd(yv, yv), yv);
      yv = _mm256_div_pd(_mm256_mul_pd(yv, _mm256_add_pd(y3, _mm256_mul_pd(two, xv))),
                         _mm256_add_pd(_mm256_mul_pd(two, y3), xv));
    }
    const int in = _mm256_movemask_pd(
        _mm256_and_pd(_mm256_cmp_pd(xv, lo, _CMP_GE_OQ), _mm256_cmp_pd(xv, hi, _CMP_LE_OQ)));
    if (in == 0xF) {
      _mm256_storeu_pd(x + k, yv);
    } else {
      alignas(32) double y[4];
      _mm256_store_pd(y, yv);
      for (int l = 0; l < 4; ++l) x[k + l] = (in >> l) & 1 ? y[l] : std::cbrt(x[k + l]);
    }
  }
  return k;
}
}  // namespace
#endif

void cbrt_positive_n(double* x, int n) {
  // cbrt_positive on every element, the Halley steps in a loop of their own so that they
  // run on several elements at once (the same operations, so the same values).
  constexpr int kChunk = 64;
  double y[kChunk];
  for (int b = 0; b < n; b += kChunk) {
    const int m = std::min(kChunk, n - b);
    double* xb = x + b;
    int k0 = 0;
#if IAOFC_AVX2_DISPATCH
    if (core::cpu_has_avx2()) k0 = cbrt_positive_avx2(xb, m);  // elements < k0 done
#endif
    int k = k0;
    for (int i = k; i < m; ++i) {
      std::uint64_t bits;
      std::memcpy(&bits, &xb[i], sizeof bits);
      const std::uint64_t hi = (bits >> 32) / 3 + 715094163u;
      bits = hi << 32;
      std::memcpy(&y[i], &bits, sizeof bits);
    }
#ifdef __SSE2__
    const __m128d two = _mm_set1_pd(2.0);
    for (; k + 2 <= m; k += 2) {
      const __m128d xv = _mm_loadu_pd(xb + k);
      __m128d yv = _mm_loadu_pd(y + k);
      for (int it = 0; it < 3; ++it) {
        const __m128d y3 = _mm_mul_pd(_mm_mul_pd(yv, yv), yv);
        yv = _mm_div_pd(_mm_mul_pd(yv, _mm_add_pd(y3, _mm_mul_pd(two, xv))), _mm_add_pd(_mm_mul_pd(two, y3), xv));
      }
      _mm_storeu_pd(y + k, yv);
    }
#endif
    for (; k < m; ++k)
      for (int it = 0; it < 3; ++it) {
        const double y3 = y[k] * y[k] * y[k];
        y[k] = y[k] * (y3 + 2.0 * xb[k]) / (2.0 * y3 + xb[k]);
      }
    for (int k = k0; k < m; ++k) xb[k] = (xb[k] >= 1e-100 && xb[k] <= 1e100) ? y[k] : std::cbrt(xb[k]);
  }
}

double levy_sigma(double beta) {
  return std::pow(std::tgamma(1.0 + beta) * std::sin(core::kPi * beta / 2.0) /
                      (std::tgamma((1.0 + beta) / 2.0) * beta * std::pow(2.0, (beta - 1.0) / 2.0)),
                  1.0 / beta);
}

std::vector<OptionSpec> AquilaFamily::ao_options() {
  return {
      {"variant", std::string("reference"),
       "reading of AO: 'reference' (authors' AO.m: Eq. 16 with the agent's own mean, "
       "Levy s=1, r1=10, U=0.0265) or 'equations' (as printed: X_M, s=0.01, r1~U[1,20], "
       "U=0.00565)",
       {"reference", "equations"}},
      {"alpha", 0.1, "Eq. 19 exploitation parameter alpha", {}, 0.0, 1e6},
      {"delta", 0.1, "Eq. 19 exploitation parameter delta", {}, 0.0, 1e6},
  };
}

std::vector<OptionSpec> AquilaFamily::iao_options() {
  auto v = ao_options();
  v.push_back({"sd", 0.2, "fraction of agents that act as danger-warning scouts (Eq. 26)", {}, 0.0, 1.0});
  v.push_back({"theta", 1.05, "Ps = theta - exp((1 - t/T)^20): probability of OBL vs Cauchy (Eq. 24)",
               {}, 0.0, 10.0});
  v.push_back({"obl", std::string("box"),
               "OBL bounds: 'box' (problem bounds) or 'dynamic' (population min/max per dimension)",
               {"box", "dynamic"}});
  return v;
}

AquilaFamily::AquilaFamily(const std::string& name, const Vector& lower, const Vector& upper,
                           const Settings& s, const Options& options, Parts parts)
    : Algorithm(name, lower, upper, s), parts_(parts) {
  std::vector<OptionSpec> specs = ao_options();
  for (const auto& o : iao_options()) {
    const bool wanted = (o.name == "sd" && parts.danger) ||
                        ((o.name == "theta" || o.name == "obl") && parts.perturb);
    if (wanted) specs.push_back(o);
  }
  OptionReader opt(name, specs, options);
  reference_ = opt.text("variant") == "reference";
  alpha_ = opt.number("alpha");
  delta_ = opt.number("delta");
  if (parts.danger) sd_ = opt.number("sd");
  if (parts.perturb) {
    theta_ = opt.number("theta");
    obl_dynamic_ = opt.text("obl") == "dynamic";
  }
  levy_scale_ = reference_ ? 1.0 : 0.01;
  sigma_ = levy_sigma(kBeta);
  mean_.resize(D_);
  levy_.resize(D_);
  levy_u_.resize(D_);
  levy_n_.resize(2 * D_);
  spiral_x_.resize(D_);
  spiral_y_.resize(D_);
  // The spiral's angles do not change (Eq. 18: theta = -omega j + theta1): their sines and
  // cosines once here, not per iteration or per agent (the same values).
  spiral_sin_.resize(D_);
  spiral_cos_.resize(D_);
  constexpr double omega = 0.005, theta1 = 3.0 * core::kPi / 2.0;
  for (int j = 0; j < D_; ++j) {
    const double th = -omega * (j + 1) + theta1;
    spiral_sin_[j] = std::sin(th);
    spiral_cos_[j] = std::cos(th);
  }
}

AquilaFamily::Stage AquilaFamily::stage(int step) const {
  if (step == 0) return Stage::Main;
  if (step == 1 && parts_.danger) return Stage::Danger;
  return Stage::Perturb;
}

void AquilaFamily::propose(int step, RowMatrix& cand) {
  switch (stage(step)) {
    case Stage::Main:
      if (guess_still_valid()) {
        cand = guess_rows_;
        guess_t_ = -1;
      } else {
        propose_main(cand);
      }
      break;
    case Stage::Danger: propose_danger(cand); break;
    case Stage::Perturb: propose_perturb(cand); break;
  }
}

bool AquilaFamily::accept(int step, const RowMatrix& cand, const Vector& f) {
  const Stage st = stage(step);
  if (st == Stage::Main) {
    for (int i = 0; i < N_; ++i) pop_.greedy(i, cand.row(i), f[i]);
    return parts_.danger || parts_.perturb;
  }
  if (st == Stage::Danger) {
    for (std::size_t k = 0; k < scouts_.size(); ++k)
      pop_.greedy(scouts_[k], cand.row(static_cast<Eigen::Index>(k)), f[static_cast<Eigen::Index>(k)]);
    return parts_.perturb;
  }
  if (cand.rows() == 1 && pop_.greedy(perturb_target_, cand.row(0), f[0])) last_perturb_success_ = t_;
  return false;
}

bool AquilaFamily::propose_if_unchanged(int step, RowMatrix& next) {
  // The perturbation (one candidate, so one thread) is followed by the next iteration's
  // main step, which reads the population and the best only: if the perturbation fails,
  // that step is known now. Guess so while the perturbation keeps failing (each success
  // wastes the guessed batch's evaluations; the values are otherwise used as they are).
  constexpr int kQuietIterations = 10;
  if (stage(step) != Stage::Perturb || t_ - last_perturb_success_ <= kQuietIterations) return false;
  const int t = t_;
  t_ = t + 1;  // propose_main reads the iteration (its streams, the schedule) and nothing else
  propose_main(next);
  t_ = t;
  guess_t_ = t + 1;
  guess_rows_ = next;  // unclipped, as propose() returns them
  guess_X_ = pop_.X;
  guess_best_ = best_x();
  return true;
}

bool AquilaFamily::guess_still_valid() const {
  if (guess_t_ != t_ || guess_X_.rows() != pop_.X.rows() || guess_X_.cols() != pop_.X.cols() ||
      guess_best_.size() != best_x().size())
    return false;
  const auto same = [](const double* a, const double* b, Eigen::Index n) {
    return std::memcmp(a, b, sizeof(double) * static_cast<std::size_t>(n)) == 0;
  };
  return same(guess_X_.data(), pop_.X.data(), pop_.X.size()) &&
         same(guess_best_.data(), best_x().data(), best_x().size());
}

void AquilaFamily::propose_main(RowMatrix& cand) {
#if IAOFC_AVX2_DISPATCH && defined(__GNUC__)
  if (core::cpu_has_avx2()) return propose_main_avx2(cand);
#endif
  propose_main_body(cand);
}

#if IAOFC_AVX2_DISPATCH && defined(__GNUC__)
// The same body compiled for AVX2: the loops over an agent's coordinates on four lanes instead
// of two. Element-wise arithmetic, the same in both, and the reductions (means) are Eigen's SSE2
// ones in both (Eigen picks its packets from the compiler's flags, not the function's target).
// Chosen by cpu_has_avx2(), not an ifunc, so that IAOFC_NO_AVX2 tests the baseline body too.
__attribute__((target("avx2"))) void AquilaFamily::propose_main_avx2(RowMatrix& cand) { propose_main_body(cand); }
#endif

// Inlined into both versions above.
inline __attribute__((always_inline)) void AquilaFamily::propose_main_body(RowMatrix& cand) {
  const double t = t_, T = T_;
  const Vector& xb = best_x();
  mean_ = pop_.X.colwise().mean().transpose();
  Stream it = iteration_stream(kIter);
  const double QF = std::pow(t, (2.0 * it.uniform() - 1.0) / ((1.0 - T) * (1.0 - T)));
  const double G1 = 2.0 * it.uniform() - 1.0;
  const double G2 = 2.0 * (1.0 - t / T);
  auto make_spiral = [&](double r1, double U) {
    for (int j = 0; j < D_; ++j) {
      const double r = r1 + U * (j + 1);
      spiral_x_[j] = r * spiral_sin_[j];
      spiral_y_[j] = r * spiral_cos_[j];
    }
  };
  if (reference_) make_spiral(10.0, 0.0265);
  const bool explore = t <= (2.0 / 3.0) * T;

  cand.resize(N_, D_);
  for (int i = 0; i < N_; ++i) {
    Stream r = stream(static_cast<std::uint64_t>(i), kMain);
    auto x = cand.row(i);
    const auto xi = pop_.X.row(i);
    auto levy = [&]() {  // levy_scale u / |v|^(1/beta), beta = 1.5
      r.set_blocks_per_refill(4);  // 2 D normals: about D / 2 blocks
      r.normals(levy_n_.data(), 2 * D_);  // the values of 2 D calls of normal()
      r.set_blocks_per_refill(1);         // the two words after it: no four-block refill for them
      for (int j = 0; j < D_; ++j) {
        levy_u_[j] = levy_n_[2 * j] * sigma_;
        const double v = levy_n_[2 * j + 1];
        levy_[j] = v * v;
      }
      cbrt_positive_n(levy_.data(), D_);
      for (int j = 0; j < D_; ++j) levy_[j] = levy_scale_ * levy_u_[j] / levy_[j];
    };
    if (explore) {
      if (r.uniform() < 0.5) {  // Eq. 16, expanded exploration
        const double rr = r.uniform();
        if (reference_) {
          const double m = xi.mean();
          for (int j = 0; j < D_; ++j) x[j] = xb[j] * (1.0 - t / T) + (m - xb[j]) * rr;
        } else {
          for (int j = 0; j < D_; ++j) x[j] = xb[j] * (1.0 - t / T) + (mean_[j] - xb[j] * rr);
        }
      } else {  // Eq. 18, narrowed exploration (Levy flight + spiral)
        if (!reference_) make_spiral(r.uniform(1.0, 20.0), 0.00565);
        levy();
        const int R = static_cast<int>(r.below(static_cast<std::uint64_t>(N_)));
        const double rr = r.uniform();
        for (int j = 0; j < D_; ++j)
          x[j] = xb[j] * levy_[j] + pop_.X(R, j) + (spiral_y_[j] - spiral_x_[j]) * rr;
      }
    } else {
      if (r.uniform() < 0.5) {  // Eq. 19, expanded exploitation
        const double r1 = r.uniform(), r2 = r.uniform();
        for (int j = 0; j < D_; ++j)
          x[j] = (xb[j] - mean_[j]) * alpha_ - r1 + ((ub_[j] - lb_[j]) * r2 + lb_[j]) * delta_;
      } else if (parts_.spiral) {  // Eq. 25, WOA spiral around the best (b = 1)
        const double l = r.uniform(-1.0, 1.0);
        const double k = std::exp(l) * std::cos(2.0 * core::kPi * l);
        for (int j = 0; j < D_; ++j) x[j] = std::abs(xb[j] - xi[j]) * k + xb[j];
      } else {  // Eq. 20, narrowed exploitation
        levy();
        const double r1 = r.uniform(), r2 = r.uniform();
        for (int j = 0; j < D_; ++j)
          x[j] = QF * xb[j] - G1 * xi[j] * r1 - G2 * levy_[j] + r2 * G1;
      }
    }
  }
}

void AquilaFamily::propose_danger(RowMatrix& cand) {
  const int n = sd_ > 0.0 ? std::max(1, static_cast<int>(std::lround(sd_ * N_))) : 0;
  scouts_.resize(static_cast<std::size_t>(N_));
  for (int i = 0; i < N_; ++i) scouts_[i] = i;
  Stream pick = iteration_stream(kScoutPick);
  for (int k = 0; k < n; ++k) {  // partial Fisher-Yates: n distinct agents
    const int j = k + static_cast<int>(pick.below(static_cast<std::uint64_t>(N_ - k)));
    std::swap(scouts_[k], scouts_[j]);
  }
  scouts_.resize(static_cast<std::size_t>(n));
  const int ib = pop_.argbest(), iw = pop_.argworst();
  const Vector& fit = pop_.finite_f();  // arithmetic below: no infinities
  const double fb = fit[ib], fw = fit[iw];
  cand.resize(n, D_);
  for (int k = 0; k < n; ++k) {
    const int i = scouts_[k];
    Stream r = stream(static_cast<std::uint64_t>(i), kScout);
    auto x = cand.row(k);
    if (fit[i] > fb) {  // at the edge: move toward the best
      r.set_blocks_per_refill(4);  // D normals (the values of D calls of normal())
      r.normals(levy_n_.data(), D_);
      for (int j = 0; j < D_; ++j) x[j] = pop_.X(ib, j) + levy_n_[j] * std::abs(pop_.X(i, j) - pop_.X(ib, j));
    } else {  // the best itself: step away from the worst
      const double K = r.uniform(-1.0, 1.0);
      const double den = (fit[i] - fw) + kEps;
      for (int j = 0; j < D_; ++j)
        x[j] = pop_.X(i, j) + K * (std::abs(pop_.X(i, j) - pop_.X(iw, j)) / den);
    }
  }
}

void AquilaFamily::propose_perturb(RowMatrix& cand) {
  const double t = t_, T = T_;
  perturb_target_ = pop_.argbest();
  const auto xb = pop_.X.row(perturb_target_);
  Stream r = iteration_stream(kPerturb);
  const double ps = theta_ - std::exp(std::pow(1.0 - t / T, 20.0));
  cand.resize(1, D_);
  if (r.uniform() < ps) {  // OBL, Eqs. 21-22
    const double b3 = std::pow((T - t) / T, t);
    for (int j = 0; j < D_; ++j) {
      double lo = lb_[j], hi = ub_[j];
      if (obl_dynamic_) {
        lo = pop_.X.col(j).minCoeff();
        hi = pop_.X.col(j).maxCoeff();
      }
      const double star = hi + r.uniform() * (lo - xb[j]);
      cand(0, j) = star + b3 * (xb[j] - star);
    }
  } else {  // Cauchy mutation, Eq. 23
    for (int j = 0; j < D_; ++j) cand(0, j) = xb[j] * (1.0 + r.cauchy());
  }
}

}  // namespace iaofc::optim
