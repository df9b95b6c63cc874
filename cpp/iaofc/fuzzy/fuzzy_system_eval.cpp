// FuzzySystem: inference (fuzzification, firing, Mamdani and Sugeno outputs, type
// reduction) into a Workspace.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "iaofc/core/number_text.hpp"
#include "iaofc/fuzzy/aggregate.hpp"
#include "iaofc/fuzzy/defuzz_type1.hpp"
#include "iaofc/fuzzy/fuzzy_system.hpp"

namespace iaofc::fuzzy {

namespace {
std::string fmt(double v) { return core::number_text(v, core::kRoundTripDigits); }
[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

inline double probor(double a, double b) { return a + b - a * b; }
}  // namespace

Workspace FuzzySystem::make_workspace() const {
  Workspace ws;
  std::size_t terms = 0;
  for (const auto& v : inputs_) terms += v.terms.size();
  ws.num_points_ = static_cast<std::size_t>(num_points_);
  ws.mu_lo_.assign(terms, 0.0);
  ws.mu_up_.assign(terms, 0.0);
  ws.ext_lo_.assign(2 * (2 * terms + 2), 0.0);  // room for (lower, upper) pairs (run)
  ws.ext_up_.assign(2 * terms + 2, 0.0);
  ws.exp_arg_.assign(terms, 0.0);
  ws.fire_lo_.assign(rules_.size(), 0.0);
  ws.fire_up_.assign(rules_.size(), 0.0);
  std::size_t curves = 0;
  for (const auto& v : outputs_) curves = std::max(curves, 2 * v.terms.size());
  ws.group_lo_.assign(curves, 0.0);
  ws.group_up_.assign(curves, 0.0);
  ws.stride_ = stride();
  ws.agg_lo_.assign(outputs_.size() * ws.stride_, 0.0);
  ws.agg_up_.assign(outputs_.size() * ws.stride_, 0.0);
  ws.block_sums_.assign(4 * (ws.stride_ / kBlock), 0.0);
  const std::size_t items = std::max(rules_.size(), curves);
  ws.item_curve_.assign(items, 0);
  ws.item_lo_.assign(items, 0.0);
  ws.item_up_.assign(items, 0.0);
  ws.pt_x_.assign(rules_.size(), 0.0);
  ws.pt_lo_.assign(rules_.size(), 0.0);
  ws.pt_up_.assign(rules_.size(), 0.0);
  ws.intervals_.assign(outputs_.size(), Interval{0.0, 0.0});
  ws.no_fire_.assign(outputs_.size(), 0);
  return ws;
}

bool FuzzySystem::fits(const Workspace& ws) const {
  return ws.fire_lo_.size() == rules_.size() && ws.intervals_.size() == outputs_.size() &&
         ws.num_points_ == static_cast<std::size_t>(num_points_) &&
         ws.mu_lo_.size() == compiled_terms_.size() && ws.group_lo_.size() >= max_curves_;
}

void FuzzySystem::check_workspace(const Workspace& ws) const {
  if (!fits(ws))
    fail("workspace does not match this system (it changed shape); call make_workspace() again");
}

void FuzzySystem::check_inputs(const double* x) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    if (!std::isfinite(x[i]))
      fail("input '" + inputs_[i].name + "' must be finite, got " + fmt(x[i]));
}

double FuzzySystem::evaluate(const double* x, Workspace& ws) const {
  run(x, ws, tr_);
  return ws.intervals_.empty() ? 0.0 : ws.intervals_[0].mid();
}

void FuzzySystem::evaluate(const double* x, double* y, Workspace& ws) const {
  evaluate(x, y, ws, tr_);
}

void FuzzySystem::evaluate(const double* x, double* y, Workspace& ws, TypeReduction method) const {
  run(x, ws, method);
  for (std::size_t o = 0; o < outputs_.size(); ++o) y[o] = ws.intervals_[o].mid();
}

Interval FuzzySystem::evaluate_interval(const double* x, Workspace& ws) const {
  run(x, ws, tr_);
  return ws.intervals_.empty() ? Interval{0.0, 0.0} : ws.intervals_[0];
}

void FuzzySystem::evaluate_interval(const double* x, Interval* y, Workspace& ws,
                                    TypeReduction method) const {
  run(x, ws, method);
  for (std::size_t o = 0; o < outputs_.size(); ++o) y[o] = ws.intervals_[o];
}

void FuzzySystem::run(const double* x, Workspace& ws, TypeReduction method) const {
  check_workspace(ws);
  // 1. Fuzzify: [LMF, UMF] of every input term.
  // gaussmf and sigmf (nearly every term) take their exp in a separate tight loop, so the
  // calls overlap instead of each waiting for its argument; same expressions as the shapes.
  double* ea = ws.exp_arg_.data();
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    const double xi = x[i];
    const int begin = input_offset_[i];
    const int end = begin + static_cast<int>(inputs_[i].terms.size());
    for (int k = begin; k < end; ++k) {
      const CompiledTerm& c = compiled_terms_[k];
      if (c.shape == Shape::Gauss) {
        const double d = (xi - c.p[1]) / c.p[0];
        ea[k] = -0.5 * d * d;
      } else if (c.shape == Shape::Sig) {
        ea[k] = -c.p[0] * (xi - c.p[1]);
      }
    }
  }
  for (std::size_t k = 0; k < compiled_terms_.size(); ++k) {
    const Shape sh = compiled_terms_[k].shape;
    if (sh == Shape::Gauss || sh == Shape::Sig) ea[k] = std::exp(ea[k]);
  }
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    const double xi = x[i];
    const int begin = input_offset_[i];
    const int end = begin + static_cast<int>(inputs_[i].terms.size());
    for (int k = begin; k < end; ++k) {
      const CompiledTerm& c = compiled_terms_[k];
      const double u = c.shape == Shape::Gauss ? ea[k]
                       : c.shape == Shape::Sig ? 1.0 / (1.0 + ea[k])
                                               : upper_membership(c.shape, c.p, xi);
      const bool right = xi > c.core_right && !(xi < c.core_left);
      const double v = right ? (u - c.lag_right) * c.inv_right : (u - c.lag_left) * c.inv_left;
      ws.mu_up_[k] = u;
      ws.mu_lo_[k] = v > 0.0 ? c.scale * v : 0.0;
    }
  }
  // 2-3. Firing intervals, operator applied to the lower and upper ends separately.
  const bool and_min = and_ == AndMethod::Min, or_max = or_ == OrMethod::Max;
  const double* mlo = ws.mu_lo_.data();
  const double* mup = ws.mu_up_.data();
  if (and_min && or_max) {
    // Fixed-width rows over [terms, NOT terms, 1, 0]: no per-antecedent branches.
    const std::size_t T = compiled_terms_.size();
    const int W = slot_width_;
    const int* slot = ant_slot_.data();
#ifdef __SSE2__
    // Each slot's (lower, upper) pair side by side, so that one SSE2 min or max serves both
    // ends. _mm_min_pd(e, f) is (e < f ? e : f), which is std::min(f, e) exactly (NaN and
    // signed zeros included), and likewise _mm_max_pd(e, f) is std::max(f, e): same values.
    double* ex = ws.ext_lo_.data();  // 2 (2 T + 2) values
    for (std::size_t k = 0; k < T; ++k) {
      ex[2 * k] = mlo[k];
      ex[2 * k + 1] = mup[k];
      ex[2 * (T + k)] = 1.0 - mup[k];
      ex[2 * (T + k) + 1] = 1.0 - mlo[k];
    }
    ex[4 * T] = ex[4 * T + 1] = 1.0;
    ex[4 * T + 2] = ex[4 * T + 3] = 0.0;
    for (std::size_t r = 0; r < rules_.size(); ++r, slot += W) {
      __m128d f = _mm_loadu_pd(ex + 2 * slot[0]);
      if (rules_[r].connective == Connective::And) {
        for (int q = 1; q < W; ++q) f = _mm_min_pd(_mm_loadu_pd(ex + 2 * slot[q]), f);
      } else {
        for (int q = 1; q < W; ++q) f = _mm_max_pd(_mm_loadu_pd(ex + 2 * slot[q]), f);
      }
      f = _mm_mul_pd(f, _mm_set1_pd(rules_[r].weight));
      ws.fire_lo_[r] = _mm_cvtsd_f64(f);
      ws.fire_up_[r] = _mm_cvtsd_f64(_mm_unpackhi_pd(f, f));
    }
#else
    double* el = ws.ext_lo_.data();
    double* eu = ws.ext_up_.data();
    for (std::size_t k = 0; k < T; ++k) {
      el[k] = mlo[k];
      eu[k] = mup[k];
      el[T + k] = 1.0 - mup[k];
      eu[T + k] = 1.0 - mlo[k];
    }
    el[2 * T] = eu[2 * T] = 1.0;
    el[2 * T + 1] = eu[2 * T + 1] = 0.0;
    for (std::size_t r = 0; r < rules_.size(); ++r, slot += W) {
      double fl = el[slot[0]], fu = eu[slot[0]];
      if (rules_[r].connective == Connective::And) {
        for (int q = 1; q < W; ++q) { fl = std::min(fl, el[slot[q]]); fu = std::min(fu, eu[slot[q]]); }
      } else {
        for (int q = 1; q < W; ++q) { fl = std::max(fl, el[slot[q]]); fu = std::max(fu, eu[slot[q]]); }
      }
      const double w = rules_[r].weight;
      ws.fire_lo_[r] = fl * w;
      ws.fire_up_[r] = fu * w;
    }
#endif
  } else
  for (std::size_t r = 0; r < rules_.size(); ++r) {
    const int b = ant_offset_[r], e = ant_offset_[r + 1];
    const bool is_and = rules_[r].connective == Connective::And;
    double fl = is_and ? 1.0 : 0.0, fu = fl;
    for (int q = b; q < e; ++q) {
      const int k = ant_term_[q];
      double l, u;
      if (k >= 0) {
        l = mlo[k];
        u = mup[k];
      } else {
        l = 1.0 - mup[~k];
        u = 1.0 - mlo[~k];
      }
      if (is_and) {
        if (and_min) { fl = std::min(fl, l); fu = std::min(fu, u); }
        else { fl *= l; fu *= u; }
      } else {
        if (or_max) { fl = std::max(fl, l); fu = std::max(fu, u); }
        else { fl = probor(fl, l); fu = probor(fu, u); }
      }
    }
    const double w = rules_[r].weight;
    ws.fire_lo_[r] = fl * w;
    ws.fire_up_[r] = fu * w;
  }
  // 4-8. Per output.
  for (std::size_t o = 0; o < outputs_.size(); ++o) {
    if (type_ == SystemType::Mamdani)
      run_mamdani_output(static_cast<int>(o), ws, method);
    else
      run_sugeno_output(static_cast<int>(o), x, ws, method);
  }
}

void FuzzySystem::run_mamdani_output(int o, Workspace& ws, TypeReduction method) const {
  const std::size_t n = static_cast<std::size_t>(num_points_), stride = ws.stride_;
  const std::size_t curves = 2 * outputs_[o].terms.size();
  double* AL = ws.agg_lo_.data() + o * stride;
  double* AU = ws.agg_up_.data() + o * stride;
  const double* SU = samples_up_[o].data();
  const double* SL = samples_lo_[o].data();
  int* item = ws.item_curve_.data();
  double* ilo = ws.item_lo_.data();
  double* iup = ws.item_up_.data();
  std::size_t items = 0;

  // max_r imp(f_r, m(y)) = imp(max_r f_r, m(y)) for min and prod, and the same holds for
  // sum with prod: combine the firing of rules sharing a consequent first, then clip
  // each distinct curve once. Otherwise every fired rule is its own item.
  const bool imp_min = imp_ == ImpMethod::Min;
  const bool grouped = agg_ == AggMethod::Max || (agg_ == AggMethod::Sum && !imp_min);
  if (grouped) {
    double* gl = ws.group_lo_.data();
    double* gu = ws.group_up_.data();
    std::fill(gl, gl + curves, 0.0);
    std::fill(gu, gu + curves, 0.0);
    for (std::size_t r = 0; r < rules_.size(); ++r) {
      const int c = rules_[r].consequents[o];
      if (c == 0) continue;
      const int k = curve_index(c);
      if (agg_ == AggMethod::Max) {
        gl[k] = std::max(gl[k], ws.fire_lo_[r]);
        gu[k] = std::max(gu[k], ws.fire_up_[r]);
      } else {
        gl[k] += ws.fire_lo_[r];
        gu[k] += ws.fire_up_[r];
      }
    }
    for (std::size_t k = 0; k < curves; ++k)
      if (gu[k] > 0.0) {  // fl <= fu, so a curve with fu = 0 contributes nothing
        item[items] = static_cast<int>(k);
        ilo[items] = gl[k];
        iup[items] = gu[k];
        ++items;
      }
  } else {
    for (std::size_t r = 0; r < rules_.size(); ++r) {
      const int c = rules_[r].consequents[o];
      if (c == 0 || !(ws.fire_up_[r] > 0.0)) continue;
      item[items] = curve_index(c);
      ilo[items] = ws.fire_lo_[r];
      iup[items] = ws.fire_up_[r];
      ++items;
    }
  }
  using Block = Eigen::Array<double, static_cast<int>(kBlock), 1>;
  // imp returns an expression; agg folds it into the accumulator in place.
  auto vmin = [](double f, const auto& s) { return s.min(f); };
  auto vmul = [](double f, const auto& s) { return s * f; };
  auto vmax = [](Block& a, const auto& b) { a = a.max(b); };
  auto vsum = [](Block& a, const auto& b) { a += b; };
  auto vprobor = [](Block& a, const auto& b) { a = a + b - a * b; };
  const double* Y = grids_pad_[o].data();
  double* BS = ws.block_sums_.data();
  auto aggregate = [&](auto imp, auto agg) {
    return detail::aggregate_blocks<kBlock>(stride, items, item, ilo, iup, SL, SU, Y, AL, AU, BS, imp, agg);
  };
  Sums sums;
  if (agg_ == AggMethod::Max && imp_min && detail::aggregate_max_min_available()) {
    // The default operators: hand-vectorised kernel (AVX2 when the CPU has it).
    sums = detail::aggregate_max_min({stride, items, item, ilo, iup, SL, SU, Y, AL, AU, BS});
  } else if (agg_ == AggMethod::Max) {
    if (imp_min) sums = aggregate(vmin, vmax);
    else sums = aggregate(vmul, vmax);
  } else if (agg_ == AggMethod::Sum) {
    if (imp_min) sums = aggregate(vmin, vsum);
    else sums = aggregate(vmul, vsum);
  } else {
    if (imp_min) sums = aggregate(vmin, vprobor);
    else sums = aggregate(vmul, vprobor);
  }

  const double* grid = grids_[o].data();
  const double omin = outputs_[o].min, omax = outputs_[o].max;
  const double middle = 0.5 * (omin + omax);
  if (!type2_) {
    // Type-1: the discrete centroid of the aggregated set (or MATLAB's other methods).
    const bool none = !(sums.u > 0.0);
    ws.no_fire_[o] = none;
    const double y = none ? middle
                     : defuzz_ == DefuzzMethod::Centroid ? sums.xu / sums.u
                                                         : defuzz_type1(defuzz_, grid, AU, n, omin, omax);
    ws.intervals_[o] = settle({y, y}, omin, omax, true);
    return;
  }
  if (method == TypeReduction::KarnikMendel && sums.l > 0.0) {
    // KM's fixed point found directly from the block totals (same switch point, no iteration;
    // the generic reducer still serves every other method and the no-lower-weight case).
    ws.no_fire_[o] = 0;
    ws.intervals_[o] =
        settle(reduce_karnik_mendel_blocks(grid, AL, AU, n, BS, stride / kBlock, kBlock, sums), omin, omax, true);
    return;
  }
  const Reduction red = type_reduce(method, grid, AL, AU, n, sums);
  ws.no_fire_[o] = red.empty;
  ws.intervals_[o] = red.empty ? Interval{middle, middle} : settle(red.y, omin, omax, true);
}

void FuzzySystem::run_sugeno_output(int o, const double* x, Workspace& ws,
                                    TypeReduction method) const {
  const auto& terms = outputs_[o].terms;
  std::size_t m = 0;
  for (std::size_t r = 0; r < rules_.size(); ++r) {
    const int c = rules_[r].consequents[o];
    if (c <= 0 || !(ws.fire_up_[r] > 0.0)) continue;
    const Membership& mf = terms[c - 1].mf;
    double z;
    if (mf.shape == Shape::Constant) {
      z = mf.params[0];
    } else {
      z = mf.params[inputs_.size()];
      for (std::size_t i = 0; i < inputs_.size(); ++i) z += mf.params[i] * x[i];
    }
    ws.pt_x_[m] = z;
    ws.pt_lo_[m] = ws.fire_lo_[r];
    ws.pt_up_[m] = ws.fire_up_[r];
    ++m;
  }
  const double middle = 0.5 * (outputs_[o].min + outputs_[o].max);
  if (m == 0) {
    ws.no_fire_[o] = 1;
    ws.intervals_[o] = {middle, middle};
    return;
  }
  ws.no_fire_[o] = 0;
  if (!type2_) {
    double a = 0.0, b = 0.0;
    for (std::size_t k = 0; k < m; ++k) { a += ws.pt_x_[k] * ws.pt_up_[k]; b += ws.pt_up_[k]; }
    const double y = defuzz_ == DefuzzMethod::WtSum ? a : a / b;  // MATLAB's wtsum / wtaver
    ws.intervals_[o] = {y, y};
    return;
  }
  // Insertion sort of the (few) rule outputs with their weights, in place.
  double* px = ws.pt_x_.data();
  double* pl = ws.pt_lo_.data();
  double* pu = ws.pt_up_.data();
  for (std::size_t k = 1; k < m; ++k) {
    const double vx = px[k], vl = pl[k], vu = pu[k];
    std::size_t j = k;
    for (; j > 0 && px[j - 1] > vx; --j) {
      px[j] = px[j - 1];
      pl[j] = pl[j - 1];
      pu[j] = pu[j - 1];
    }
    px[j] = vx;
    pl[j] = vl;
    pu[j] = vu;
  }
  const Reduction red = type_reduce(method, ws.pt_x_.data(), ws.pt_lo_.data(), ws.pt_up_.data(), m);
  // A Sugeno output may leave its range (linear consequents): order the ends, no clamp.
  ws.intervals_[o] = red.empty ? Interval{middle, middle} : settle(red.y, 0.0, 0.0, false);
  ws.no_fire_[o] = red.empty;
}

}  // namespace iaofc::fuzzy
