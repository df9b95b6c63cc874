// The 23 classical benchmark functions F1-F23 (as in the GWO/WOA reference code,
// Get_Functions_details.m) as native Problems, plus shifted variants of F1-F13.
//
//  * F1-F13 take any dimension (default 30); F14-F23 have fixed dimensions.
//  * F7's noise U[0, 1) comes from its own Philox stream keyed by the noise seed and
//    a hash of the point, so F7 is a deterministic function of x (whatever the
//    thread, the order of evaluation or how often a point is evaluated).
//  * shift = seed moves the optimum of F1-F13 to a seeded random point p inside the
//    central 80 % of the box: f_s(x) = f(clip(x - p + x_opt)); clipping the argument
//    to the original box keeps the optimum value and adds no spurious minima (F8
//    would otherwise be unbounded below outside its box).
//  * cost = k > 1 evaluates the kernel k times (same value): an artificial cost knob
//    for measuring parallel speed-up.
#pragma once
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "iaofc/optim/problem.hpp"

namespace iaofc::optim {

class BenchmarkFunction : public Problem {
 public:
  // dim <= 0: the default dimension. Throws std::invalid_argument for an unknown
  // name, a dimension a fixed-dimension function does not have, or a shift of F14-F23.
  explicit BenchmarkFunction(const std::string& name, int dim = 0,
                             std::optional<std::uint64_t> shift = std::nullopt,
                             std::uint64_t noise_seed = 0, int cost = 1);

  int dim() const override { return dim_; }
  const Vector& lower() const override { return lb_; }
  const Vector& upper() const override { return ub_; }
  void evaluate_batch(const MatrixRef& X, VectorRef f) const override;
  std::string name() const override { return name_; }
  // About 100k floating-point operations per thread before splitting pays off.
  long long min_parallel_batch() const override {
    return std::max<long long>(2, 100000 / (static_cast<long long>(dim_) * cost_ * 10));
  }

  double value(const double* x) const;        // one point (length dim())
  double optimum() const { return fopt_; }    // known optimal value
  const Vector& x_opt() const { return xopt_; }  // a known minimiser (empty if none)
  const Vector& shift_vector() const { return shift_; }  // p - x_opt (zero if unshifted)
  bool shifted() const { return shifted_; }
  int id() const { return id_; }

  static std::vector<std::string> names();
  static int default_dim(const std::string& name);

 private:
  double kernel(const double* x) const;
  std::string name_;
  int id_, dim_, cost_;
  bool shifted_ = false;
  std::uint64_t noise_seed_;
  Vector lb_, ub_, xopt_, shift_;
  double fopt_;
};

}  // namespace iaofc::optim
