// FuzzySystem: inference (fuzzification, firing, Mamdani and Sugeno outputs, type
// reduction) into a Workspace.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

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
  const std::size_t P = static_cast<std::size_t>(plan_size_);
  ws.num_points_ = static_cast<std::size_t>(num_points_);
  ws.num_terms_ = compiled_terms_.size();
  ws.ext_.assign(2 * (2 * P + 2), 0.0);
  ws.ext_[4 * P] = ws.ext_[4 * P + 1] = 1.0;  // the AND pad (1, 1); the OR pad (0, 0) follows
  ws.exp_arg_.assign(P, 0.0);
  ws.fire_lo_.assign(rules_.size(), 0.0);
  ws.fire_up_.assign(rules_.size(), 0.0);
  std::size_t curves = 0;
  for (const auto& v : outputs_) curves = std::max(curves, 2 * v.terms.size());
  ws.group_lo_.assign(curves, 0.0);
  ws.group_up_.assign(curves, 0.0);
  ws.group_.assign(2 * outputs_.size() * (max_curves_ + 1), 0.0);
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
         ws.num_terms_ == compiled_terms_.size() && ws.exp_arg_.size() == static_cast<std::size_t>(plan_size_) &&
         ws.group_lo_.size() >= max_curves_ && ws.group_.size() >= 2 * outputs_.size() * (max_curves_ + 1);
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

// 1. Fuzzify: [LMF, UMF] of every input term as (lower, upper) pairs at ext_[2 p] in plan
// order (p = plan position), and the negated pairs (1 - UMF, 1 - LMF) at ext_[2 (P + p)] if a
// rule has a NOT. The same expressions as the shapes and as before the plan; the exp calls in
// one tight loop so that they overlap instead of each waiting for its argument.
void FuzzySystem::fuzzify(const double* x, Workspace& ws) const {
  double* ua = ws.exp_arg_.data();
  const int ng = plan_ng_, ne = plan_ng_ + plan_ns_, T = static_cast<int>(compiled_terms_.size());
  const int P = plan_size_;
  const int* in = plan_in_.data();
  const double* A = plan_a_.data();
  const double* B = plan_b_.data();
  int p0 = 0;
#ifdef __SSE2__
  // Two at a time (the same operations per lane), the odd one of a kind alone below.
  const __m128d half = _mm_set1_pd(-0.5), one1 = _mm_set1_pd(1.0);
  for (; p0 + 1 < ng; p0 += 2) {
    const __m128d X = _mm_loadh_pd(_mm_load_sd(x + in[p0]), x + in[p0 + 1]);
    const __m128d d = _mm_div_pd(_mm_sub_pd(X, _mm_loadu_pd(B + p0)), _mm_loadu_pd(A + p0));
    _mm_storeu_pd(ua + p0, _mm_mul_pd(_mm_mul_pd(half, d), d));
  }
#endif
  for (int p = p0; p < ng; ++p) {
    const double d = (x[in[p]] - B[p]) / A[p];
    ua[p] = -0.5 * d * d;
  }
  int p1 = ng;
#ifdef __SSE2__
  for (; p1 + 1 < ne; p1 += 2) {
    const __m128d X = _mm_loadh_pd(_mm_load_sd(x + in[p1]), x + in[p1 + 1]);
    _mm_storeu_pd(ua + p1, _mm_mul_pd(_mm_loadu_pd(A + p1), _mm_sub_pd(X, _mm_loadu_pd(B + p1))));
  }
#endif
  for (int p = p1; p < ne; ++p) ua[p] = A[p] * (x[in[p]] - B[p]);  // A = -slope
  int pe = 0;
  for (; pe + 1 < ne; pe += 2) {  // two calls per iteration: less loop per call
    ua[pe] = std::exp(ua[pe]);
    ua[pe + 1] = std::exp(ua[pe + 1]);
  }
  if (pe < ne) ua[pe] = std::exp(ua[pe]);
  p1 = ng;
#ifdef __SSE2__
  for (; p1 + 1 < ne; p1 += 2)
    _mm_storeu_pd(ua + p1, _mm_div_pd(one1, _mm_add_pd(one1, _mm_loadu_pd(ua + p1))));
#endif
  for (int p = p1; p < ne; ++p) ua[p] = 1.0 / (1.0 + ua[p]);
  for (int p = ne; p < T; ++p) {
    const CompiledTerm& c = compiled_terms_[plan_term_[p]];
    ua[p] = upper_membership(c.shape, c.p, x[in[p]]);
  }
  double* ex = ws.ext_.data();
  const double *CL = plan_cl_.data(), *CR = plan_cr_.data(), *LL = plan_ll_.data(), *LR = plan_lr_.data();
  const double *IL = plan_il_.data(), *IR = plan_ir_.data(), *SC = plan_sc_.data();
#ifdef __SSE2__
  // Two terms at a time. right: x > core_right && !(x < core_left); the LMF is
  // (u - lag) / (1 - lag) on that side, times scale where positive, else +0.
  // Specialised on facts fixed at build time: every pair symmetric, every scale 1 (scale * v
  // is then v exactly), any NOT antecedent.
  const char* sym = plan_sym_.data();
  auto pairs = [&](auto all_sym, auto unit_scale, auto with_not) {
    const __m128d one = _mm_set1_pd(1.0), zero = _mm_setzero_pd();
    for (int p = 0; p < P; p += 2) {
      const __m128d U = _mm_loadu_pd(ua + p);
      __m128d v = _mm_mul_pd(_mm_sub_pd(U, _mm_loadu_pd(LL + p)), _mm_loadu_pd(IL + p));
      if (!decltype(all_sym)::value && !sym[p / 2]) {  // the right side's lag right of the core
        const __m128d X = _mm_loadh_pd(_mm_load_sd(x + in[p]), x + in[p + 1]);
        const __m128d right =
            _mm_andnot_pd(_mm_cmplt_pd(X, _mm_loadu_pd(CL + p)), _mm_cmpgt_pd(X, _mm_loadu_pd(CR + p)));
        const __m128d vr = _mm_mul_pd(_mm_sub_pd(U, _mm_loadu_pd(LR + p)), _mm_loadu_pd(IR + p));
        v = _mm_or_pd(_mm_and_pd(right, vr), _mm_andnot_pd(right, v));
      }
      const __m128d sv = decltype(unit_scale)::value ? v : _mm_mul_pd(_mm_loadu_pd(SC + p), v);
      const __m128d lo = _mm_and_pd(_mm_cmpgt_pd(v, zero), sv);
      _mm_storeu_pd(ex + 2 * p, _mm_unpacklo_pd(lo, U));
      _mm_storeu_pd(ex + 2 * p + 2, _mm_unpackhi_pd(lo, U));
      if (decltype(with_not)::value) {
        const __m128d nu = _mm_sub_pd(one, U), nl = _mm_sub_pd(one, lo);
        _mm_storeu_pd(ex + 2 * (P + p), _mm_unpacklo_pd(nu, nl));
        _mm_storeu_pd(ex + 2 * (P + p) + 2, _mm_unpackhi_pd(nu, nl));
      }
    }
  };
  using T1 = std::true_type;
  using F0 = std::false_type;
  const int mode = (plan_all_sym_ ? 4 : 0) + (plan_unit_scale_ ? 2 : 0) + (has_not_ ? 1 : 0);
  switch (mode) {
    case 0: pairs(F0{}, F0{}, F0{}); break;
    case 1: pairs(F0{}, F0{}, T1{}); break;
    case 2: pairs(F0{}, T1{}, F0{}); break;
    case 3: pairs(F0{}, T1{}, T1{}); break;
    case 4: pairs(T1{}, F0{}, F0{}); break;
    case 5: pairs(T1{}, F0{}, T1{}); break;
    case 6: pairs(T1{}, T1{}, F0{}); break;
    default: pairs(T1{}, T1{}, T1{}); break;
  }
#else
  for (int p = 0; p < P; ++p) {
    const double xi = x[in[p]], u = ua[p];
    const bool right = xi > CR[p] && !(xi < CL[p]);
    const double v = right ? (u - LR[p]) * IR[p] : (u - LL[p]) * IL[p];
    const double lo = v > 0.0 ? SC[p] * v : 0.0;
    ex[2 * p] = lo;
    ex[2 * p + 1] = u;
    ex[2 * (P + p)] = 1.0 - u;
    ex[2 * (P + p) + 1] = 1.0 - lo;
  }
#endif
}

// 2-3. Firing intervals for AND = min, OR = max: fixed-width rows of slots over the pairs
// [terms, NOT terms, (1, 1), (0, 0)], no per-antecedent branches. With group_in_firing_ each
// rule's pair is also folded (max) into its consequent's group pair of every output, as
// run_mamdani_output's grouping would (std::max(g, f) is _mm_max_pd(f, g): f > g ? f : g).
namespace {
struct FireRows {
  const double* ex;
  const int* slot;     // W offsets (in doubles) into ex per rule
  const Rule* rules;
  const double* w;
  const int* cons;     // per rule and output: offset (in doubles) of its group pair
  double *flo, *fup, *G;
  std::size_t R, no, gs;
  int W;
};

#ifdef __SSE2__
// kAnd2: every rule is AND of 2 slots; kOne: every weight is 1; kGroup: 0 no grouping, 1 one
// output, 2 several. _mm_min_pd(e, f) is (e < f ? e : f), which is std::min(f, e) exactly (NaN
// and signed zeros included), and likewise _mm_max_pd(e, f) is std::max(f, e).
template <bool kAnd2, bool kOne, int kGroup>
void fire_rows(const FireRows& a) {
  const double* const ex = a.ex;
  const int* slot = a.slot;
  const int* cons = a.cons;
  double* const flo = a.flo;
  double* const fup = a.fup;
  double* const G = a.G;
  const std::size_t R = a.R, no = a.no, gs = a.gs;
  const int W = kAnd2 ? 2 : a.W;
  for (std::size_t r = 0; r < R; ++r, slot += W) {
    __m128d f = _mm_loadu_pd(ex + slot[0]);
    if (kAnd2) {
      f = _mm_min_pd(_mm_loadu_pd(ex + slot[1]), f);
    } else if (a.rules[r].connective == Connective::And) {
      for (int q = 1; q < W; ++q) f = _mm_min_pd(_mm_loadu_pd(ex + slot[q]), f);
    } else {
      for (int q = 1; q < W; ++q) f = _mm_max_pd(_mm_loadu_pd(ex + slot[q]), f);
    }
    if (!kOne) f = _mm_mul_pd(f, _mm_set1_pd(a.w[r]));  // f * 1 == f: skipped when all are 1
    _mm_store_sd(flo + r, f);
    _mm_storeh_pd(fup + r, f);
    if (kGroup == 1) {
      double* g = G + cons[r];
      _mm_storeu_pd(g, _mm_max_pd(f, _mm_loadu_pd(g)));
    } else if (kGroup == 2) {
      for (std::size_t o = 0; o < no; ++o) {
        double* g = G + o * gs + cons[r * no + o];
        _mm_storeu_pd(g, _mm_max_pd(f, _mm_loadu_pd(g)));
      }
    }
  }
}

template <bool kAnd2, bool kOne>
void fire_rows_grouped(const FireRows& a, int group) {
  if (group == 0) fire_rows<kAnd2, kOne, 0>(a);
  else if (group == 1) fire_rows<kAnd2, kOne, 1>(a);
  else fire_rows<kAnd2, kOne, 2>(a);
}
#else
void fire_rows_scalar(const FireRows& a, int group) {
  const int* slot = a.slot;
  for (std::size_t r = 0; r < a.R; ++r, slot += a.W) {
    double fl = a.ex[slot[0]], fu = a.ex[slot[0] + 1];
    if (a.rules[r].connective == Connective::And) {
      for (int q = 1; q < a.W; ++q) { fl = std::min(fl, a.ex[slot[q]]); fu = std::min(fu, a.ex[slot[q] + 1]); }
    } else {
      for (int q = 1; q < a.W; ++q) { fl = std::max(fl, a.ex[slot[q]]); fu = std::max(fu, a.ex[slot[q] + 1]); }
    }
    fl *= a.w[r];
    fu *= a.w[r];
    a.flo[r] = fl;
    a.fup[r] = fu;
    if (group)
      for (std::size_t o = 0; o < a.no; ++o) {
        double* g = a.G + o * a.gs + a.cons[r * a.no + o];
        g[0] = std::max(g[0], fl);
        g[1] = std::max(g[1], fu);
      }
  }
}
#endif
}  // namespace

void FuzzySystem::fire_min_max(Workspace& ws) const {
  const std::size_t no = outputs_.size(), gs = 2 * (max_curves_ + 1);
  double* G = ws.group_.data();
  const int group = !group_in_firing_ ? 0 : no == 1 ? 1 : 2;
  if (group)
    for (std::size_t i = 0; i < no * gs; ++i) G[i] = 0.0;
  const FireRows a{ws.ext_.data(), ant_slot_.data(), rules_.data(), rule_w_.data(), cons_slot_.data(),
                   ws.fire_lo_.data(), ws.fire_up_.data(), G, rules_.size(), no, gs, slot_width_};
#ifdef __SSE2__
  const bool and2 = all_and_ && slot_width_ == 2;
  if (and2 && weights_one_) fire_rows_grouped<true, true>(a, group);
  else if (and2) fire_rows_grouped<true, false>(a, group);
  else if (weights_one_) fire_rows_grouped<false, true>(a, group);
  else fire_rows_grouped<false, false>(a, group);
#else
  fire_rows_scalar(a, group);
#endif
}

void FuzzySystem::run(const double* x, Workspace& ws, TypeReduction method) const {
  check_workspace(ws);
  fuzzify(x, ws);
  if (min_max_) {
    fire_min_max(ws);
  } else {
    const double* ex = ws.ext_.data();
    const bool and_min = and_ == AndMethod::Min, or_max = or_ == OrMethod::Max;
    for (std::size_t r = 0; r < rules_.size(); ++r) {
      const int b = ant_offset_[r], e = ant_offset_[r + 1];
      const bool is_and = rules_[r].connective == Connective::And;
      double fl = is_and ? 1.0 : 0.0, fu = fl;
      for (int q = b; q < e; ++q) {
        const int k = ant_term_[q];  // plan position, ~position if NOT
        double l, u;
        if (k >= 0) {
          l = ex[2 * k];
          u = ex[2 * k + 1];
        } else {
          l = 1.0 - ex[2 * ~k + 1];
          u = 1.0 - ex[2 * ~k];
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
  }
  // 4-8. Per output.
  for (std::size_t o = 0; o < outputs_.size(); ++o) {
    if (type_ == SystemType::Mamdani)
      run_mamdani_output(static_cast<int>(o), ws, method, group_in_firing_);
    else
      run_sugeno_output(static_cast<int>(o), x, ws, method);
  }
}

void FuzzySystem::run_mamdani_output(int o, Workspace& ws, TypeReduction method,
                                     bool grouped_by_firing) const {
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
  if (grouped_by_firing) {
    // Grouped while the rules fired (max aggregation): the curves some rule uses, ascending,
    // which are the curves that can have gu > 0.
    const double* G = ws.group_.data() + static_cast<std::size_t>(o) * 2 * (max_curves_ + 1) + 2;  // slot 0: none
    for (const int k : used_curves_[o])
      if (G[2 * k + 1] > 0.0) {  // fl <= fu, so a curve with fu = 0 contributes nothing
        item[items] = k;
        ilo[items] = G[2 * k];
        iup[items] = G[2 * k + 1];
        ++items;
      }
  } else if (grouped) {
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
