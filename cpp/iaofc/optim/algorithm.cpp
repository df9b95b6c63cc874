#include "iaofc/optim/algorithm.hpp"

#include <cmath>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <limits>
#include <stdexcept>
#include <string>

#include "iaofc/core/cpu.hpp"
#if IAOFC_AVX2_DISPATCH
#include <immintrin.h>
#endif

namespace iaofc::optim {

namespace {
constexpr std::uint64_t kPurposeInit = 0xA11;

#if IAOFC_AVX2_DISPATCH
// clip_rows' selects on four values at a time (the same comparisons, so the same values); returns
// how many leading values of each row it did (a multiple of 4).
__attribute__((target("avx2"))) int clip_rows_avx2(double* X, Eigen::Index rows, Eigen::Index stride, int D,
                                                   const double* lo, const double* hi) {
  const int D4 = D & ~3;
  const __m256d half = _mm256_set1_pd(0.5);
  for (Eigen::Index i = 0; i < rows; ++i) {
    double* x = X + i * stride;
    for (int j = 0; j < D4; j += 4) {  // NaN -> middle, then above -> upper, below -> lower
      const __m256d v = _mm256_loadu_pd(x + j), l = _mm256_loadu_pd(lo + j), h = _mm256_loadu_pd(hi + j);
      const __m256d mid = _mm256_add_pd(l, _mm256_mul_pd(half, _mm256_sub_pd(h, l)));
      __m256d r = _mm256_blendv_pd(v, mid, _mm256_cmp_pd(v, v, _CMP_UNORD_Q));
      r = _mm256_blendv_pd(r, h, _mm256_cmp_pd(v, h, _CMP_GT_OQ));
      r = _mm256_blendv_pd(r, l, _mm256_cmp_pd(v, l, _CMP_LT_OQ));
      _mm256_storeu_pd(x + j, r);
    }
  }
  return D4;
}
#endif
}  // namespace

Algorithm::Algorithm(std::string name, const Vector& lower, const Vector& upper,
                     const Settings& s)
    : lb_(lower), ub_(upper), D_(static_cast<int>(lower.size())), N_(s.pop_size),
      T_(s.max_iter), name_(std::move(name)), seed_(s.seed), run_(s.run),
      max_evals_(s.max_evals), best_f_(std::numeric_limits<double>::infinity()) {
  if (lower.size() == 0) throw std::invalid_argument("bounds: dimension must be >= 1");
  if (lower.size() != upper.size())
    throw std::invalid_argument("bounds: lower has " + std::to_string(lower.size()) +
                                " entries but upper has " + std::to_string(upper.size()));
  for (int j = 0; j < D_; ++j) {
    if (!std::isfinite(lb_[j]) || !std::isfinite(ub_[j]))
      throw std::invalid_argument("bounds: dimension " + std::to_string(j) + " is not finite");
    if (lb_[j] > ub_[j])
      throw std::invalid_argument("bounds: dimension " + std::to_string(j) + " has lower " +
                                  std::to_string(lb_[j]) + " > upper " + std::to_string(ub_[j]));
    // Candidates are lower + (upper - lower) * u: an infinite width would make them NaN.
    if (!std::isfinite(ub_[j] - lb_[j]))
      throw std::invalid_argument("bounds: dimension " + std::to_string(j) +
                                  ": upper - lower overflows (the width must be finite)");
  }
  if (N_ < 1 || N_ > kMaxPopSize)
    throw std::invalid_argument("pop_size must be in [1, " + std::to_string(kMaxPopSize) + "], got " +
                                std::to_string(N_));
  if (static_cast<double>(N_) * D_ > kMaxPopulationValues)
    throw std::invalid_argument("pop_size x dimension must be at most 1e8, got " + std::to_string(N_) +
                                " x " + std::to_string(D_));
  if (T_ < 0 || T_ > kMaxIter)
    throw std::invalid_argument("max_iter must be in [0, " + std::to_string(kMaxIter) + "], got " +
                                std::to_string(T_));
  if (max_evals_ == 0) throw std::invalid_argument("max_evals must be >= 1 (or None)");
  if (s.x0.rows() > 0) {
    if (s.x0.cols() != D_)
      throw std::invalid_argument("x0: rows have " + std::to_string(s.x0.cols()) +
                                  " columns but the problem has dimension " + std::to_string(D_));
    if (s.x0.rows() > N_)
      throw std::invalid_argument("x0: " + std::to_string(s.x0.rows()) +
                                  " rows but pop_size is " + std::to_string(N_));
    for (Eigen::Index i = 0; i < s.x0.rows(); ++i)
      for (int j = 0; j < D_; ++j)
        if (!std::isfinite(s.x0(i, j)))
          throw std::invalid_argument("x0: row " + std::to_string(i) + ", column " +
                                      std::to_string(j) + " is not finite (" +
                                      std::to_string(s.x0(i, j)) + ")");
    x0_ = s.x0;
  }
  best_x_ = 0.5 * (lb_ + ub_);
  select_buffers();
  pop_.X.resize(N_, D_);
  pop_.f.setConstant(N_, std::numeric_limits<double>::infinity());
}

void Algorithm::select_buffers() {
  // One candidate matrix and value vector per step of an iteration, reused across
  // iterations: every step keeps its size, so nothing is reallocated in steady state.
  const std::size_t slot = t_ == 0 ? 0 : static_cast<std::size_t>(step_) + 1;
  while (cands_.size() <= slot) {
    cands_.emplace_back(0, D_);
    fbufs_.emplace_back(0);
  }
  cand_ = &cands_[slot];
  fbuf_ = &fbufs_[slot];
}

void Algorithm::prepare_step() {
  // Steps that propose nothing are accepted at once so ask() never hands out an
  // empty batch while the run goes on.
  while (!done_) {
    select_buffers();
    if (t_ == 0) {
      cand_->resize(N_, D_);
      const int M = static_cast<int>(x0_.rows());
      for (int i = 0; i < M; ++i)
        for (int j = 0; j < D_; ++j) (*cand_)(i, j) = clip(j, x0_(i, j));
      // Seeded rows skip their draws; every other individual keeps its own stream.
      for (int i = M; i < N_; ++i) {
        Stream r(seed_, run_, 0, static_cast<std::uint64_t>(i), kPurposeInit);
        for (int j = 0; j < D_; ++j) (*cand_)(i, j) = lb_[j] + (ub_[j] - lb_[j]) * r.uniform();
      }
    } else {
      propose(step_, *cand_);
      clip_rows(*cand_);
    }
    if (cand_->rows() > 0) break;
    fbuf_->resize(0);
    if (accept(step_, *cand_, *fbuf_)) {
      ++step_;
    } else {
      finish_iteration();
    }
  }
  asked_rows_ = cand_->rows();
  if (max_evals_ > 0) asked_rows_ = std::min(asked_rows_, max_evals_ - nfev_);
  asked_ = true;
}

MatrixRef Algorithm::ask() {
  if (done_) return MatrixRef(cand_->topRows(0));
  if (!asked_) prepare_step();
  if (done_) return MatrixRef(cand_->topRows(0));
  return MatrixRef(cand_->topRows(asked_rows_));
}

void Algorithm::tell(const Eigen::Ref<const Vector>& f) {
  if (done_) throw std::invalid_argument("tell: the run is finished (done() is true)");
  if (!asked_) throw std::invalid_argument("tell: call ask() first");
  if (f.size() != asked_rows_)
    throw std::invalid_argument("tell: expected " + std::to_string(asked_rows_) +
                                " values (one per asked row), got " + std::to_string(f.size()));
  for (Eigen::Index i = 0; i < f.size(); ++i)
    if (std::isnan(f[i]))
      throw std::domain_error("objective returned NaN for candidate " + std::to_string(i));
  asked_ = false;
  ++tells_;
  const Eigen::Index n = cand_->rows();
  fbuf_->setConstant(n, std::numeric_limits<double>::infinity());
  fbuf_->head(asked_rows_) = f;
  if (nfev_ == 0 && asked_rows_ > 0) {  // the best so far is an evaluated point, even if all are +inf
    best_f_ = (*fbuf_)[0];
    best_x_ = cand_->row(0).transpose();
  }
  nfev_ += asked_rows_;
  for (Eigen::Index i = 0; i < asked_rows_; ++i)
    if ((*fbuf_)[i] < best_f_) {
      best_f_ = (*fbuf_)[i];
      best_x_ = cand_->row(i).transpose();
    }
  if (max_evals_ > 0 && nfev_ >= max_evals_) budget_hit_ = true;

  if (t_ == 0) {
    pop_.X = *cand_;
    pop_.f = *fbuf_;
    start();
    t_ = 1;
    step_ = 0;
    if (T_ == 0 || budget_hit_) done_ = true;
    return;
  }
  if (accept(step_, *cand_, *fbuf_)) {
    ++step_;
    if (budget_hit_) {  // the budget ended inside an iteration: record it, stop
      history_.push_back(best_f_);
      done_ = true;
    }
  } else {
    finish_iteration();
    if (budget_hit_) done_ = true;
  }
}

bool Algorithm::guess_next(RowMatrix& next) {
  if (!asked_ || done_ || t_ == 0 || t_ >= T_) return false;
  if (!propose_if_unchanged(step_, next) || next.rows() == 0 || next.cols() != D_) return false;
  // A next batch the budget would cut is not worth guessing.
  if (max_evals_ > 0 && nfev_ + asked_rows_ + next.rows() > max_evals_) return false;
  clip_rows(next);
  return true;
}

void Algorithm::clip_rows(RowMatrix& X) const { clip_rows_to_box(X, lb_, ub_); }

void clip_rows_to_box(RowMatrix& X, const Vector& lb, const Vector& ub) {
  // Algorithm::clip() on raw rows, branch-free, so that the loop runs on several values at once.
  const double* lo = lb.data();
  const double* hi = ub.data();
  const int D_ = static_cast<int>(X.cols());
  int j0 = 0;
#if IAOFC_AVX2_DISPATCH
  if (core::cpu_has_avx2() && X.rows() > 0)
    j0 = clip_rows_avx2(X.data(), X.rows(), X.outerStride(), D_, lo, hi);
#endif
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    double* x = X.row(i).data();
    int j = j0;
#ifdef __SSE2__
    const __m128d half = _mm_set1_pd(0.5);
    for (; j + 2 <= D_; j += 2) {  // select: NaN -> middle, then above -> upper, below -> lower
      const __m128d v = _mm_loadu_pd(x + j), l = _mm_loadu_pd(lo + j), h = _mm_loadu_pd(hi + j);
      const __m128d mid = _mm_add_pd(l, _mm_mul_pd(half, _mm_sub_pd(h, l)));
      auto pick = [](__m128d mask, __m128d a, __m128d b) { return _mm_or_pd(_mm_and_pd(mask, a), _mm_andnot_pd(mask, b)); };
      __m128d r = pick(_mm_cmpunord_pd(v, v), mid, v);
      r = pick(_mm_cmpgt_pd(v, h), h, r);
      r = pick(_mm_cmplt_pd(v, l), l, r);
      _mm_storeu_pd(x + j, r);
    }
#endif
    for (; j < D_; ++j) {
      const double v = x[j];
      x[j] = v < lo[j] ? lo[j] : (v > hi[j] ? hi[j] : (v == v ? v : lo[j] + 0.5 * (hi[j] - lo[j])));
    }
  }
}

void Algorithm::finish_iteration() {
  history_.push_back(best_f_);
  ++t_;
  step_ = 0;
  if (t_ > T_) done_ = true;
}

}  // namespace iaofc::optim
