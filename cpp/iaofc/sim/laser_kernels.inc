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

// The circles' beam ranges, W circles at a time. A circle whose sensor is inside or close
// (r^2 >= 0.49 d^2) tests every beam; one beyond the range or in the blind cone behind none;
// any other the beams of its angular interval (a superset: the bearing's error and
// tan(asin(r / d)) >= asin(r / d) are covered by kAngleSlack), as two ranges when the
// interval crosses +-pi. Lanes past m are empty.
inline void circle_ranges(const ScanFrame& f, const CircleArgs& a) {
  const double R = f.range, n1 = static_cast<double>(f.beams - 1);
  const M blind = splat_mask(f.blind);
  for (std::size_t i = 0; i < a.m; i += W) {
    const std::size_t lanes = std::min<std::size_t>(W, a.m - i);
    D px, py, r;
    if (lanes == W) {
      px = load(a.cx + i);
      py = load(a.cy + i);
      r = load(a.cr + i);
    } else {  // the last, partial block
      px = py = r = splat(0.0);
      for (std::size_t q = 0; q < lanes; ++q) {
        px[q] = a.cx[i + q];
        py[q] = a.cy[i + q];
        r[q] = a.cr[i + q];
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
    const D half = r / vsqrt(full ? splat(1.0) : cc) + kAngleSlack;
    const D phi = atan2_lanes(y, x);
    const D lo = phi - half, hi = phi + half;
    // The copy of the interval shifted by 2 pi that can still meet the field of view.
    const D shift = hi >= kPi ? splat(-2 * kPi) : (lo <= -kPi ? splat(2 * kPi) : splat(0.0));
    const M wraps = shift != 0.0;
    const D k0 = ceil_clamped((lo - f.a0) * f.inv_da, -1.0, n1 + 1);
    const D k1 = floor_clamped((hi - f.a0) * f.inv_da, -1.0, n1 + 1);
    const D k2 = ceil_clamped((lo + shift - f.a0) * f.inv_da, -1.0, n1 + 1);
    const D k3 = floor_clamped((hi + shift - f.a0) * f.inv_da, -1.0, n1 + 1);
    store(a.x + i, x);
    store(a.y + i, y);
    store(a.cc + i, cc);
    // No beam meets the circle nearer than d - r, so a beam ending at b needs no cast when
    // (b + r + margin)^2 <= d^2: the margin (>= 1e-9 (1 + d)) is far above the rounding of the
    // cast and of the test, so that skipping is exact.
    store(a.reach + i, r + 1e-9 * (1.0 + (x < 0 ? -x : x) + (y < 0 ? -y : y)));
    const D zero = splat(0.0), last = splat(n1), empty = splat(-1.0);
    store_int(a.k0 + i, full ? zero : (k0 > 0 ? k0 : zero));
    store_int(a.k1 + i, none ? empty : (full ? last : (k1 < n1 ? k1 : last)));
    store_int(a.k2 + i, k2 > 0 ? k2 : zero);
    store_int(a.k3 + i, (none | full | ~wraps) ? empty : (k3 < n1 ? k3 : last));
  }
}

// The exact ray-circle intersections on the circles' beams, in map order (a later circle
// takes a beam only when strictly nearer). Whole aligned blocks of four beams: a beam outside
// a circle's interval cannot hit it, so testing it changes nothing, and best / fid are padded
// to a multiple of four (the padding beams are dropped).
inline void cast_circles(const CircleArgs& a, const double* __restrict ux, const double* __restrict uy,
                         double* __restrict best, double* __restrict fid) {
  for (std::size_t j = 0; j < a.m; ++j) {
    const double x = a.x[j], y = a.y[j], cc = a.cc[j], reach = a.reach[j], d2 = x * x + y * y;
    const D oid = splat(static_cast<double>(a.id[j]));
    const bool inside = cc <= 0;
    for (int part = 0; part < 2; ++part) {
      const int k0 = part == 0 ? a.k0[j] : a.k2[j], k1 = part == 0 ? a.k1[j] : a.k3[j];
      if (k1 < k0) continue;
      for (int k = k0 & ~3, end = k1 | 3; k <= end; k += W) {
        const D bb = load(best + k);
        const D far = bb + reach;
        if (!any(far * far > d2)) continue;  // every beam of the block already ends nearer
        const D b = x * load(ux + k) + y * load(uy + k);
        const D disc = b * b - cc;
        D t = b - vsqrt(disc < 0 ? splat(0.0) : disc);
        if (inside) t = splat(0.0);
        const M hit = (disc >= 0) & (t >= 0) & (t < bb);
        store(best + k, hit ? t : bb);
        store(fid + k, hit ? oid : load(fid + k));
      }
    }
  }
}

// The map boundary, seen from inside, after every obstacle: wall w (+x, -x, +y, -y) at
// perpendicular distance p[w] (walls at or beyond the range skipped), approached by beam k at
// rate dot(u_k, n_w) in the sensor frame; it takes the beam when p < best * rate (so a beam
// already ending nearer needs no division). A beam approaches at most one wall of each axis
// (the two rates of an axis are negatives of each other), so one test per axis. A block whose
// beams all point well inside one wall's sector (mode >= 0, see WallArgs) tests that wall
// only: the other axis's wall is farther along them by a factor of at least 1 + 2 * guard, so
// its test could not take the beam.
inline void cast_walls(const WallArgs& a, const double* __restrict ux, const double* __restrict uy,
                       double* __restrict best, double* __restrict fid) {
  const D boundary = splat(static_cast<double>(kBoundaryId));
  for (int k = 0; k < a.n4; k += W) {
    const D u = load(ux + k), w = load(uy + k);
    D b = load(best + k), id = load(fid + k);
    const int only = a.mode[k >> 2];
    if (only >= 0) {
      // The same rate as below: the axis's first wall's product, negated for its second.
      const int w0 = only & ~1;
      const D r0 = u * a.sx[w0] + w * a.sy[w0];
      const D rate = (only & 1) ? -r0 : r0, pw = splat(a.p[only]);
      const M hit = splat_mask(a.active[only]) & (rate > 0) & (pw < b * rate);
      if (any(hit)) {
        store(best + k, hit ? pw / rate : b);
        store(fid + k, hit ? boundary : id);
      }
      continue;
    }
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

// The kernels' entry points.
void circles(const ScanFrame& f, const CircleArgs& c, const double* ux, const double* uy, double* best, double* fid) {
  circle_ranges(f, c);
  cast_circles(c, ux, uy, best, fid);
}
void walls(const WallArgs& w, const double* ux, const double* uy, double* best, double* fid) {
  cast_walls(w, ux, uy, best, fid);
}
