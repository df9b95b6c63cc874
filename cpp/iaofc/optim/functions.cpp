#include "iaofc/optim/functions.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "iaofc/core/pi.hpp"
#include "iaofc/optim/stream.hpp"

namespace iaofc::optim {

namespace {

using core::kPi;

// Constant data, verbatim from the reference code.
const double kF15a[11] = {.1957, .1947, .1735, .16, .0844, .0627, .0456, .0342, .0323, .0235, .0246};
const double kF15bInv[11] = {.25, .5, 1, 2, 4, 6, 8, 10, 12, 14, 16};
const double kF19a[4][3] = {{3, 10, 30}, {.1, 10, 35}, {3, 10, 30}, {.1, 10, 35}};
const double kF19p[4][3] = {{.3689, .117, .2673}, {.4699, .4387, .747}, {.1091, .8732, .5547},
                            {.03815, .5743, .8828}};
const double kHc[4] = {1, 1.2, 3, 3.2};
const double kF20a[4][6] = {{10, 3, 17, 3.5, 1.7, 8}, {.05, 10, 17, .1, 8, 14},
                            {3, 3.5, 1.7, 10, 17, 8}, {17, 8, .05, 10, .1, 14}};
const double kF20p[4][6] = {{.1312, .1696, .5569, .0124, .8283, .5886},
                            {.2329, .4135, .8307, .3736, .1004, .9991},
                            {.2348, .1415, .3522, .2883, .3047, .6650},
                            {.4047, .8828, .8732, .5743, .1091, .0381}};
const double kShekelA[10][4] = {{4, 4, 4, 4}, {1, 1, 1, 1}, {8, 8, 8, 8}, {6, 6, 6, 6},
                                {3, 7, 3, 7}, {2, 9, 2, 9}, {5, 5, 3, 3}, {8, 1, 8, 1},
                                {6, 2, 6, 2}, {7, 3.6, 7, 3.6}};
const double kShekelC[10] = {.1, .2, .2, .4, .4, .6, .3, .7, .5, .5};

double ufun(double x, double a, double k, double m) {
  if (x > a) return k * std::pow(x - a, m);
  if (x < -a) return k * std::pow(-x - a, m);
  return 0.0;
}

struct Spec {
  const char* name;
  int dim;  // default dimension; fixed for F14-F23
  double lo, hi;
  double xopt;  // coordinate of the minimiser for F1-F13 (same in every dimension)
};
const Spec kSpecs[23] = {
    {"F1", 30, -100, 100, 0},      {"F2", 30, -10, 10, 0},        {"F3", 30, -100, 100, 0},
    {"F4", 30, -100, 100, 0},      {"F5", 30, -30, 30, 1},        {"F6", 30, -100, 100, -0.5},
    {"F7", 30, -1.28, 1.28, 0},    {"F8", 30, -500, 500, 420.968746}, {"F9", 30, -5.12, 5.12, 0},
    {"F10", 30, -32, 32, 0},       {"F11", 30, -600, 600, 0},     {"F12", 30, -50, 50, -1},
    {"F13", 30, -50, 50, 1},       {"F14", 2, -65.536, 65.536, 0}, {"F15", 4, -5, 5, 0},
    {"F16", 2, -5, 5, 0},          {"F17", 2, -5, 10, 0},         {"F18", 2, -2, 2, 0},
    {"F19", 3, 0, 1, 0},           {"F20", 6, 0, 1, 0},           {"F21", 4, 0, 10, 0},
    {"F22", 4, 0, 10, 0},          {"F23", 4, 0, 10, 0}};

// Minimisers of the fixed-dimension functions (refined numerically on our data).
struct Known {
  std::vector<double> x;
  double f;
};
Known fixed_optimum(int id) {
  switch (id) {
    case 14: return {{-31.97833, -31.97833}, 0.998003838};
    case 15: return {{0.1928334, 0.1908362, 0.1231172, 0.1357669}, 3.0748598e-4};
    case 16: return {{0.0898420, -0.7126564}, -1.0316284535};
    case 17: return {{kPi, 2.275}, 0.39788735773};
    case 18: return {{0.0, -1.0}, 3.0};
    case 19: return {{0.1146143, 0.5556488, 0.8525476}, -3.86278214782};
    // F20: with the reference code's p = .1415 (the literature's Hartmann-6 has .1451)
    // the minimum is -3.32199517, not the literature's -3.32237.
    case 20: return {{0.20170762, 0.14678095, 0.47674485, 0.27534239, 0.31165188, 0.65727516}, -3.3219951716};
    case 21: return {{4.0000372, 4.0001331, 4.0000372, 4.0001331}, -10.1531996791};
    case 22: return {{4.00057292, 4.00068937, 3.99948971, 3.99960616}, -10.4029405668};
    case 23: return {{4.0007471, 4.0005920, 3.9996631, 3.9995095}, -10.5364098167};
  }
  return {{}, 0.0};
}

std::uint64_t mix(std::uint64_t z) {  // splitmix64 finaliser
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::vector<std::string> BenchmarkFunction::names() {
  std::vector<std::string> v;
  for (const auto& s : kSpecs) v.emplace_back(s.name);
  return v;
}

int BenchmarkFunction::default_dim(const std::string& name) {
  for (const auto& s : kSpecs)
    if (name == s.name) return s.dim;
  throw std::invalid_argument("unknown benchmark function '" + name + "' (F1..F23)");
}

BenchmarkFunction::BenchmarkFunction(const std::string& name, int dim,
                                     std::optional<std::uint64_t> shift, std::uint64_t noise_seed,
                                     int cost)
    : name_(name), cost_(cost), noise_seed_(noise_seed) {
  id_ = 0;
  for (int k = 0; k < 23; ++k)
    if (name == kSpecs[k].name) id_ = k + 1;
  if (id_ == 0) throw std::invalid_argument("unknown benchmark function '" + name + "' (F1..F23)");
  const Spec& sp = kSpecs[id_ - 1];
  if (dim <= 0) dim = sp.dim;
  if (id_ >= 14 && dim != sp.dim)
    throw std::invalid_argument(name + " has fixed dimension " + std::to_string(sp.dim) +
                                ", got dim=" + std::to_string(dim));
  if (id_ == 5 && dim < 2) throw std::invalid_argument("F5 needs dim >= 2");
  if (cost < 1) throw std::invalid_argument("cost must be >= 1, got " + std::to_string(cost));
  dim_ = dim;
  lb_ = Vector::Constant(dim_, sp.lo);
  ub_ = Vector::Constant(dim_, sp.hi);
  if (id_ == 17) {
    lb_ << -5, 0;
    ub_ << 10, 15;
  }
  shift_ = Vector::Zero(dim_);
  if (id_ <= 13) {
    xopt_ = Vector::Constant(dim_, sp.xopt);
    fopt_ = id_ == 8 ? -418.9828872724338 * dim_ : 0.0;
  } else {
    const Known k = fixed_optimum(id_);
    xopt_ = Eigen::Map<const Vector>(k.x.data(), static_cast<Eigen::Index>(k.x.size()));
    fopt_ = k.f;
  }
  if (shift) {
    if (id_ > 13)
      throw std::invalid_argument("shifted variants exist for F1..F13 only, not " + name);
    shifted_ = true;
    name_ += "s";
    Stream r(*shift, 0x5F1F7ULL, static_cast<std::uint64_t>(dim_), static_cast<std::uint64_t>(id_), 0);
    for (int j = 0; j < dim_; ++j) {
      const double range = ub_[j] - lb_[j];
      const double p = lb_[j] + 0.1 * range + 0.8 * range * r.uniform();
      shift_[j] = p - xopt_[j];
    }
    xopt_ += shift_;
  }
}

double BenchmarkFunction::value(const double* x) const {
  if (!shifted_ && cost_ == 1) return kernel(x);
  double buf[64];
  std::vector<double> big;
  double* z = buf;
  if (dim_ > 64) {
    big.resize(static_cast<std::size_t>(dim_));
    z = big.data();
  }
  for (int j = 0; j < dim_; ++j) {
    const double v = x[j] - shift_[j];
    z[j] = v < lb_[j] ? lb_[j] : (v > ub_[j] ? ub_[j] : v);
  }
  double out = kernel(z);
  for (int k = 1; k < cost_; ++k) {
    asm volatile("" ::: "memory");  // the knob must not be optimised away
    out = kernel(z);
  }
  return out;
}

void BenchmarkFunction::evaluate_batch(const MatrixRef& X, VectorRef f) const {
  for (Eigen::Index i = 0; i < X.rows(); ++i) f[i] = value(X.row(i).data());
}

double BenchmarkFunction::kernel(const double* x) const {
  const int D = dim_;
  switch (id_) {
    case 1: {
      double s = 0;
      for (int i = 0; i < D; ++i) s += x[i] * x[i];
      return s;
    }
    case 2: {
      double s = 0, p = 1;
      for (int i = 0; i < D; ++i) {
        s += std::abs(x[i]);
        p *= std::abs(x[i]);
      }
      return s + p;
    }
    case 3: {
      double s = 0, c = 0;
      for (int i = 0; i < D; ++i) {
        c += x[i];
        s += c * c;
      }
      return s;
    }
    case 4: {
      double m = 0;
      for (int i = 0; i < D; ++i) m = std::max(m, std::abs(x[i]));
      return m;
    }
    case 5: {
      double s = 0;
      for (int i = 0; i + 1 < D; ++i) {
        const double a = x[i + 1] - x[i] * x[i], b = x[i] - 1;
        s += 100 * a * a + b * b;
      }
      return s;
    }
    case 6: {
      double s = 0;
      for (int i = 0; i < D; ++i) s += (x[i] + 0.5) * (x[i] + 0.5);
      return s;
    }
    case 7: {
      double s = 0;
      std::uint64_t h = 0x7F7ULL;
      for (int i = 0; i < D; ++i) {
        const double q = x[i] * x[i];
        s += (i + 1) * q * q;
        std::uint64_t bits;
        std::memcpy(&bits, &x[i], sizeof bits);
        h = mix(h ^ bits);
      }
      return s + Stream(noise_seed_, 0xF7ULL, h, 0, 0).uniform();
    }
    case 8: {
      double s = 0;
      for (int i = 0; i < D; ++i) s += -x[i] * std::sin(std::sqrt(std::abs(x[i])));
      return s;
    }
    case 9: {
      double s = 0;
      for (int i = 0; i < D; ++i) s += x[i] * x[i] - 10 * std::cos(2 * kPi * x[i]);
      return s + 10.0 * D;
    }
    case 10: {
      double a = 0, b = 0;
      for (int i = 0; i < D; ++i) {
        a += x[i] * x[i];
        b += std::cos(2 * kPi * x[i]);
      }
      return -20 * std::exp(-0.2 * std::sqrt(a / D)) - std::exp(b / D) + 20 + std::exp(1.0);
    }
    case 11: {
      double s = 0, p = 1;
      for (int i = 0; i < D; ++i) {
        s += x[i] * x[i];
        p *= std::cos(x[i] / std::sqrt(i + 1.0));
      }
      return s / 4000 - p + 1;
    }
    case 12: {
      auto y = [&](int i) { return 1 + (x[i] + 1) / 4; };
      const double s1 = std::sin(kPi * y(0));
      double s = 10 * s1 * s1;
      for (int i = 0; i + 1 < D; ++i) {
        const double a = y(i) - 1, b = std::sin(kPi * y(i + 1));
        s += a * a * (1 + 10 * b * b);
      }
      const double e = y(D - 1) - 1;
      s += e * e;
      double u = 0;
      for (int i = 0; i < D; ++i) u += ufun(x[i], 10, 100, 4);
      return kPi / D * s + u;
    }
    case 13: {
      const double s1 = std::sin(3 * kPi * x[0]);
      double s = s1 * s1;
      for (int i = 0; i + 1 < D; ++i) {
        const double a = x[i] - 1, b = std::sin(3 * kPi * x[i + 1]);
        s += a * a * (1 + b * b);
      }
      const double e = x[D - 1] - 1, g = std::sin(2 * kPi * x[D - 1]);
      s += e * e * (1 + g * g);
      double u = 0;
      for (int i = 0; i < D; ++i) u += ufun(x[i], 5, 100, 4);
      return 0.1 * s + u;
    }
    case 14: {
      static const double v[5] = {-32, -16, 0, 16, 32};
      double s = 0;
      for (int j = 0; j < 25; ++j) {
        const double a0 = v[j % 5], a1 = v[j / 5];
        s += 1.0 / ((j + 1) + std::pow(x[0] - a0, 6) + std::pow(x[1] - a1, 6));
      }
      return 1.0 / (1.0 / 500 + s);
    }
    case 15: {
      double s = 0;
      for (int i = 0; i < 11; ++i) {
        const double b = 1.0 / kF15bInv[i];
        const double r = kF15a[i] - x[0] * (b * b + b * x[1]) / (b * b + b * x[2] + x[3]);
        s += r * r;
      }
      return s;
    }
    case 16: {
      const double a = x[0], b = x[1];
      return 4 * a * a - 2.1 * std::pow(a, 4) + std::pow(a, 6) / 3 + a * b - 4 * b * b +
             4 * std::pow(b, 4);
    }
    case 17: {
      const double a = x[1] - 5.1 / (4 * kPi * kPi) * x[0] * x[0] + 5 / kPi * x[0] - 6;
      return a * a + 10 * (1 - 1 / (8 * kPi)) * std::cos(x[0]) + 10;
    }
    case 18: {
      const double a = x[0], b = x[1];
      const double p = 1 + (a + b + 1) * (a + b + 1) *
                               (19 - 14 * a + 3 * a * a - 14 * b + 6 * a * b + 3 * b * b);
      const double q = 30 + (2 * a - 3 * b) * (2 * a - 3 * b) *
                                (18 - 32 * a + 12 * a * a + 48 * b - 36 * a * b + 27 * b * b);
      return p * q;
    }
    case 19:
    case 20: {
      double s = 0;
      for (int i = 0; i < 4; ++i) {
        double e = 0;
        for (int j = 0; j < D; ++j) {
          const double a = id_ == 19 ? kF19a[i][j] : kF20a[i][j];
          const double p = id_ == 19 ? kF19p[i][j] : kF20p[i][j];
          e += a * (x[j] - p) * (x[j] - p);
        }
        s -= kHc[i] * std::exp(-e);
      }
      return s;
    }
    default: {  // F21-F23, Shekel with m = 5, 7, 10
      const int m = id_ == 21 ? 5 : id_ == 22 ? 7 : 10;
      double s = 0;
      for (int i = 0; i < m; ++i) {
        double d = 0;
        for (int j = 0; j < 4; ++j) d += (x[j] - kShekelA[i][j]) * (x[j] - kShekelA[i][j]);
        s -= 1.0 / (d + kShekelC[i]);
      }
      return s;
    }
  }
}

}  // namespace iaofc::optim
