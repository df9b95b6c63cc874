// The laser's beam kernels on IAOFC_LASER_LANES lanes of doubles (GCC / Clang vector
// extensions). laser.cpp includes this file once per instruction set, each time in its own
// namespace: two lanes for the baseline (SSE2 on x86-64, NEON elsewhere) and four in a region
// compiled for AVX2, so that every function here is compiled for the instruction set of its
// copy and may use its intrinsics. Both copies do the same IEEE operations in the same order
// (laser.cpp is compiled without FMA contraction), so they give the same bits.
// Needs, from laser.cpp: ScanFrame, CircleArgs, WallArgs, atan_unit, kPi, kAngleSlack, kBoundaryId.

constexpr int W = IAOFC_LASER_LANES;
typedef double D __attribute__((vector_size(8 * W)));
typedef long long M __attribute__((vector_size(8 * W)));  // lane masks: -1 true, 0 false
typedef int I __attribute__((vector_size(4 * W)));

inline D iota() {
  D v{};
  for (int q = 0; q < W; ++q) v[q] = q;
  return v;
}
inline D load(const double* p) {
  D v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(double* p, const D& v) { std::memcpy(p, &v, sizeof v); }
inline D splat(double x) { return D{} + x; }
inline M splat_mask(bool b) { return M{} + (b ? -1LL : 0LL); }
inline D vsqrt(D x) {
  for (int q = 0; q < W; ++q) x[q] = std::sqrt(x[q]);
  return x;
}
// Whether any lane is set: one sign-bit mask instruction where there is one (a lane by lane
// OR would move every lane to a general register).
inline bool any(M m) {
#if IAOFC_LASER_LANES == 4 && IAOFC_LASER_AVX2  // (the target pragma does not define __AVX__)
  return _mm256_movemask_pd(reinterpret_cast<__m256d>(m)) != 0;
#elif defined(__SSE2__) && IAOFC_LASER_LANES == 2
  return _mm_movemask_pd(reinterpret_cast<__m128d>(m)) != 0;
#else
  long long r = 0;
  for (int q = 0; q < W; ++q) r |= m[q];
  return r != 0;
#endif
}
// floor / ceil of v (NaN reads lo), clamped to [lo, hi] (small: |v| < 2^51), as integral
// doubles: adding and subtracting 1.5 * 2^52 rounds to the nearest integer.
inline D nearest_clamped(D v, double lo, double hi) {
  v = v > lo ? v : splat(lo);
  v = v < hi ? v : splat(hi);
  constexpr double kRound = 6755399441055744.0;
  return (v + kRound) - kRound;
}
inline D floor_clamped(D v, double lo, double hi) {
  const D t = nearest_clamped(v, lo, hi);
  return t > v ? t - 1.0 : t;
}
inline D ceil_clamped(D v, double lo, double hi) {
  const D t = nearest_clamped(v, lo, hi);
  return t < v ? t + 1.0 : t;
}
inline void store_int(int* p, D integral) {
  const I k = __builtin_convertvector(integral, I);
  std::memcpy(p, &k, sizeof k);
}
// fast_atan2 on lanes without branches (the same polynomial; it only decides which beams are
// tested).
inline D atan2_lanes(D y, D x) {
  const D ax = x < 0 ? -x : x, ay = y < 0 ? -y : y;
  const D mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
  const D a0 = atan_unit(mn / mx);  // NaN for x = y = 0: such a circle tests every beam anyway
  const D a1 = ay > ax ? 0.5 * kPi - a0 : a0;
  const D a2 = x < 0 ? kPi - a1 : a1;
  return y < 0 ? -a2 : a2;
}

// Float lanes, twice as many, for the circles' bearings and beam ranges: those only decide
// which beams are cast, and every error of float math is far inside kAngleSlack.
constexpr int FW = 2 * W;
typedef float F __attribute__((vector_size(4 * FW)));
typedef int FM __attribute__((vector_size(4 * FW)));  // float lane masks
typedef float F2 __attribute__((vector_size(4 * W)));  // W floats (one double block's worth)
// Two blocks of doubles as one block of floats.
inline F to_float(const double* p) {
  const F2 a = __builtin_convertvector(load(p), F2), b = __builtin_convertvector(load(p + W), F2);
#if IAOFC_LASER_LANES == 4
  return __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7);
#else
  return __builtin_shufflevector(a, b, 0, 1, 2, 3);
#endif
}
inline F fsplat(float x) { return F{} + x; }
// 1 / sqrt(v) to a relative error of at most 1.5 * 2^-12 (the SSE / AVX estimate), or exact.
inline F rsqrt_estimate(F v) {
#if IAOFC_LASER_LANES == 4 && IAOFC_LASER_AVX2
  return reinterpret_cast<F>(_mm256_rsqrt_ps(reinterpret_cast<__m256>(v)));
#elif IAOFC_LASER_LANES == 2 && defined(__SSE2__)
  return reinterpret_cast<F>(_mm_rsqrt_ps(reinterpret_cast<__m128>(v)));
#else
  for (int q = 0; q < FW; ++q) v[q] = 1.0f / std::sqrt(v[q]);
  return v;
#endif
}
inline F fnearest_clamped(F v, float lo, float hi) {  // as nearest_clamped, |v| < 2^22
  v = v > lo ? v : fsplat(lo);
  v = v < hi ? v : fsplat(hi);
  constexpr float kRound = 12582912.0f;
  return (v + kRound) - kRound;
}
inline F ffloor_clamped(F v, float lo, float hi) {
  const F t = fnearest_clamped(v, lo, hi);
  return t > v ? t - 1.0f : t;
}
inline F fceil_clamped(F v, float lo, float hi) {
  const F t = fnearest_clamped(v, lo, hi);
  return t < v ? t + 1.0f : t;
}
inline void fstore_int(int* p, F integral) {
  const FM k = __builtin_convertvector(integral, FM);
  std::memcpy(p, &k, sizeof k);
}
// atan2 in float lanes: atan_unit's polynomial (Estrin's scheme), error about 1e-5 rad.
inline F fatan2(F y, F x) {
  const F ax = x < 0 ? -x : x, ay = y < 0 ? -y : y;
  const F mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
  const F z = mn / mx;  // NaN for x = y = 0: such a circle tests every beam anyway
  const F z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
  const F p01 = 0.99997726f + z2 * -0.33262347f, p23 = 0.19354346f + z2 * -0.11643287f;
  const F p45 = 0.05265332f + z2 * -0.01172120f;
  const F a0 = z * (p01 + z4 * p23 + z8 * p45);
  const F a1 = ay > ax ? static_cast<float>(0.5 * kPi) - a0 : a0;
  const F a2 = x < 0 ? static_cast<float>(kPi) - a1 : a1;
  return y < 0 ? -a2 : a2;
}

inline bool any_lane(FM m) {
  int r = 0;
  for (int q = 0; q < FW; ++q) r |= m[q];
  return r != 0;
}
// Appends the jobs (slot, first, end) of the lanes set in `take` to the job lists at n, in lane
// order; returns the new count. The lists have room for FW more than the jobs.
inline std::size_t append_jobs(const CircleArgs& a, std::size_t n, FM take, FM slot, FM first, FM end) {
#if IAOFC_LASER_LANES == 4 && IAOFC_LASER_AVX2
  // Eight lanes at once: a permutation that moves the taken lanes to the front.
  const unsigned bits = static_cast<unsigned>(_mm256_movemask_ps(reinterpret_cast<__m256>(take)));
  const __m256i perm = _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(kCompactLanes[bits])));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(a.job_slot + n),
                      _mm256_permutevar8x32_epi32(reinterpret_cast<__m256i>(slot), perm));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(a.job_first + n),
                      _mm256_permutevar8x32_epi32(reinterpret_cast<__m256i>(first), perm));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(a.job_end + n),
                      _mm256_permutevar8x32_epi32(reinterpret_cast<__m256i>(end), perm));
  return n + static_cast<std::size_t>(__builtin_popcount(bits));
#else
  for (int q = 0; q < FW; ++q) {
    a.job_slot[n] = slot[q];
    a.job_first[n] = first[q];
    a.job_end[n] = end[q];
    n += take[q] != 0 ? 1 : 0;
  }
  return n;
#endif
}

// The circles' beam ranges, W circles at a time, in two passes (each a short dependency
// chain, so that the CPU overlaps many circles). A circle whose sensor is inside or close
// (r^2 >= 0.49 d^2) tests every beam; one beyond the range or in the blind cone behind none;
// any other the beams of its angular interval (a superset: the bearing's error and
// tan(asin(r / d)) >= asin(r / d) are covered by kAngleSlack), as two ranges when the
// interval crosses +-pi. Lanes past m are empty.
// Pass 1's radius for a circle that tests every beam and for one that tests none.
constexpr double kRadiusAll = -2.0, kRadiusNone = -1.0;
inline std::size_t circle_ranges(const ScanFrame& f, const CircleArgs& a) {
  const double R = f.range;
  const M blind = splat_mask(f.blind);
  // Pass 1 (doubles): the sensor-frame centre, the power and which beams to test, up to a
  // whole block of pass 2's lanes (the lanes past m test none).
  const std::size_t mf = (a.m + FW - 1) / FW * FW;
  for (std::size_t i = 0; i < mf; i += W) {
    const std::size_t lanes = i < a.m ? std::min<std::size_t>(W, a.m - i) : 0;
    D px, py, r;
    if (lanes == W && a.order == nullptr) {
      px = load(a.cx + i);
      py = load(a.cy + i);
      r = load(a.cr + i);
      std::memcpy(a.ids + i, a.id + i, sizeof(int) * W);
    } else {  // in the scan's circle order, or the last, partial block
      px = py = r = splat(0.0);
      for (std::size_t q = 0; q < lanes; ++q) {
        const std::size_t j = a.order != nullptr ? a.order[i + q] : i + q;
        px[q] = a.cx[j];
        py[q] = a.cy[j];
        r[q] = a.cr[j];
        a.ids[i + q] = a.id[j];
      }
    }
    const M valid = iota() < static_cast<double>(lanes);
    const D dx = px - f.ox, dy = py - f.oy;
    const D x = f.c * dx + f.s * dy, y = -f.s * dx + f.c * dy;
    const D d2 = x * x + y * y, cc = d2 - r * r;
    const M full = (cc <= 0) | (r * r >= 0.49 * d2);
    const M far = cc > (R + r) * (R + r) - r * r;
    const M behind = blind & (x < 0) & (-x * f.blind_tan - (y < 0 ? -y : y) >= f.blind_sec * r);
    const M none = ~valid | (~full & (far | behind));
    store(a.x + i, x);
    store(a.y + i, y);
    store(a.cc + i, cc);
    store(a.radius + i, none ? splat(kRadiusNone) : (full ? splat(kRadiusAll) : r));
    // No beam meets the circle nearer than d - r, so a beam ending at b needs no cast when
    // (b + r + margin)^2 <= d^2: the margin (>= 1e-9 (1 + d)) is far above the rounding of the
    // cast and of the test, so that skipping is exact.
    store(a.reach + i, r + 1e-9 * (1.0 + (x < 0 ? -x : x) + (y < 0 ? -y : y)));
  }
  // Pass 2 (floats): the bearing, the half-width r / sqrt(cc) = tan(asin(r / d)) (widened by
  // more than the estimate's error) and the beam ranges.
  const float n1 = static_cast<float>(f.beams - 1), a0 = static_cast<float>(f.a0);
  const float inv_da = static_cast<float>(f.inv_da), pi = static_cast<float>(kPi);
  F lane{};
  for (int q = 0; q < FW; ++q) lane[q] = static_cast<float>(q);
  std::size_t n = 0;
  for (std::size_t i = 0; i < mf; i += FW) {
    const F x = to_float(a.x + i), y = to_float(a.y + i), cc = to_float(a.cc + i), r = to_float(a.radius + i);
    const F phi = fatan2(y, x);
    const F half = r * rsqrt_estimate(cc) * 1.0005f + static_cast<float>(kAngleSlack);
    const FM none = r == static_cast<float>(kRadiusNone);
    // Every beam also when the bearing or the width is not finite (a float under- or overflow).
    const FM full = (r == static_cast<float>(kRadiusAll)) | ~(half < 4.0f) | (phi != phi);
    const F lo = phi - half, hi = phi + half;
    // The copy of the interval shifted by 2 pi that can still meet the field of view.
    const F shift = hi >= pi ? fsplat(-2 * pi) : (lo <= -pi ? fsplat(2 * pi) : fsplat(0.0f));
    const FM wraps = shift != 0.0f;
    const F k0 = fceil_clamped((lo - a0) * inv_da, -1.0f, n1 + 1);
    const F k1 = ffloor_clamped((hi - a0) * inv_da, -1.0f, n1 + 1);
    const F k2 = fceil_clamped((lo + shift - a0) * inv_da, -1.0f, n1 + 1);
    const F k3 = ffloor_clamped((hi + shift - a0) * inv_da, -1.0f, n1 + 1);
    const F zero = fsplat(0.0f), last = fsplat(n1), empty = fsplat(-1.0f);
    const FM slot = __builtin_convertvector(lane, FM) + static_cast<int>(i);
    const FM b0 = __builtin_convertvector(full ? zero : (k0 > 0 ? k0 : zero), FM);
    const FM b1 = __builtin_convertvector(none ? empty : (full ? last : (k1 < n1 ? k1 : last)), FM);
    const FM b2 = __builtin_convertvector(k2 > 0 ? k2 : zero, FM);
    const FM b3 = __builtin_convertvector((none | full | ~wraps) ? empty : (k3 < n1 ? k3 : last), FM);
    // The casts to do (CircleArgs::jobs), for the circles that have beams only: the first
    // and last block of four beams of each range, appended in lane order.
    n = append_jobs(a, n, b1 >= b0, slot, b0 & ~3, b1 | 3);
    const FM second = b3 >= b2;
    if (__builtin_expect(any_lane(second), 0)) n = append_jobs(a, n, second, slot, b2 & ~3, b3 | 3);  // crosses +-pi
  }
  return n;
}

// The exact ray-circle intersections on the circles' beams, in the scan's circle order: a
// circle takes a beam when strictly nearer, or as near and earlier in the map (so that any
// order gives map order's result: the nearest hit, the first in the map among equals). Whole
// aligned blocks of four beams: a beam outside
// a circle's interval cannot hit it, so testing it changes nothing, and best / fid are padded
// to a multiple of four (the padding beams are dropped).
inline void cast_circles(const CircleArgs& a, std::size_t jobs, const double* __restrict ux,
                         const double* __restrict uy, double* __restrict best, double* __restrict fid) {
  for (std::size_t g = 0; g < jobs; ++g) {
    const std::size_t j = static_cast<std::size_t>(a.job_slot[g]);
    const int first = a.job_first[g], end = a.job_end[g];
    const double x = a.x[j], y = a.y[j], cc = a.cc[j], reach = a.reach[j], d2 = x * x + y * y;
    // Skip the circle when every beam of its blocks already ends nearer (most circles behind
    // the near ones); otherwise cast all its blocks: one branch per circle, not per block,
    // which near-to-far order would make unpredictable.
    M need = splat_mask(false);
    for (int k = first; k <= end; k += W) {
      const D far = load(best + k) + reach;
      need |= far * far > d2;
    }
    if (!any(need)) continue;
    const D oid = splat(static_cast<double>(a.ids[j]));
    const bool inside = cc <= 0;
    for (int k = first; k <= end; k += W) {
      const D bb = load(best + k);
      const D b = x * load(ux + k) + y * load(uy + k);
      const D disc = b * b - cc;
      D t = b - vsqrt(disc < 0 ? splat(0.0) : disc);
      if (inside) t = splat(0.0);
      const D was = load(fid + k);
      const M hit = (disc >= 0) & (t >= 0) & ((t < bb) | ((t == bb) & (oid < was)));
      store(best + k, hit ? t : bb);
      store(fid + k, hit ? oid : was);
    }
  }
}

// The map boundary, seen from inside, after every obstacle: wall w (+x, -x, +y, -y) at
// perpendicular distance p[w] (walls at or beyond the range skipped), approached by beam k at
// rate dot(u_k, n_w) in the sensor frame; it takes the beam when p < best * rate (so a beam
// already ending nearer needs no division). A beam approaches at most one wall of each axis
// (the two rates of an axis are negatives of each other), so one test per axis. A block whose
// beams all point well inside one wall's sector (a run, see WallArgs) tests that wall only: the other axis's wall is farther along them by a factor of at least 1 + 2 * guard, so
// its test could not take the beam.
inline void cast_walls(const WallArgs& a, const double* __restrict ux, const double* __restrict uy,
                       double* __restrict best, double* __restrict fid) {
  const D boundary = splat(static_cast<double>(kBoundaryId));
  for (int k = 0, run = 0; k < a.n4;) {
    if (run < a.runs && k >= a.run_first[run]) {
      // A run of blocks whose beams all meet wall `only` first: its rate is u . n in the
      // sensor frame; its normal is exactly the negative of its axis's first wall's, so this
      // is exactly -r0 below for a second wall.
      const int only = a.run_wall[run], end = a.run_end[run++];
      const double sx = a.sx[only], sy = a.sy[only];
      const D pw = splat(a.p[only]);
      for (; a.active[only] && k < end; k += W) {
        const D b = load(best + k);
        const D rate = load(ux + k) * sx + load(uy + k) * sy;
        const M hit = (rate > 0) & (pw < b * rate);
        if (!any(hit)) continue;
        store(best + k, hit ? pw / rate : b);
        store(fid + k, hit ? boundary : load(fid + k));
      }
      k = end;
      continue;
    }
    const int end = run < a.runs ? a.run_first[run] : a.n4;
    for (; k < end; k += W) {
      const D u = load(ux + k), w = load(uy + k);
      D b = load(best + k), id = load(fid + k);
      for (int axis = 0; axis < 2; ++axis) {
        const int w0 = 2 * axis, w1 = w0 + 1;
        // The rate of the axis's second wall is exactly -r0 (its normal is -n), so one product.
        const D r0 = u * a.sx[w0] + w * a.sy[w0];
        const M first = r0 > 0;
        const D rate = first ? r0 : -r0, pw = first ? splat(a.p[w0]) : splat(a.p[w1]);
        const M on = first ? splat_mask(a.active[w0]) : splat_mask(a.active[w1]);
        const M hit = on & (rate > 0) & (pw < b * rate);
        if (!any(hit)) continue;
        b = hit ? pw / rate : b;
        id = hit ? boundary : id;
      }
      store(best + k, b);
      store(fid + k, id);
    }
  }
}

// The kernels' entry points.
void circles(const ScanFrame& f, const CircleArgs& c, const double* ux, const double* uy, double* best, double* fid) {
  const std::size_t jobs = circle_ranges(f, c);
  cast_circles(c, jobs, ux, uy, best, fid);
}
void walls(const WallArgs& w, const double* ux, const double* uy, double* best, double* fid) {
  cast_walls(w, ux, uy, best, fid);
}
