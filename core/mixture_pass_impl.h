// The body of the mixture pass (core/mixture_pass.h), written once with GCC/Clang vector
// extensions and compiled once per instruction set: each core/mixture_pass_<isa>.cpp defines
// kLanes and includes this file inside its own namespace.
//
// Deliberately includes nothing: inline standard-library code compiled here with wider
// instructions could be the copy the linker keeps for the whole program, and a CPU without
// those instructions would then crash far away from here. Only builtins and plain loops.
//
// Layout: points are vectorised kLanes at a time (channel-major data keeps each channel
// contiguous), and the tile of kMixturePassTile points keeps every buffer in L1.
// No include guard on purpose (one inclusion per instruction-set namespace).

// may_alias: the accumulators live in scratch memory handed over as double*
typedef double Vd __attribute__((vector_size(8 * kLanes), may_alias));
typedef long long Vi __attribute__((vector_size(8 * kLanes), may_alias));

constexpr int kTile = kMixturePassTile;

inline Vd Load(const double* p) {
  Vd v;
  __builtin_memcpy(&v, p, sizeof(v));
  return v;
}
inline void Store(double* p, Vd v) { __builtin_memcpy(p, &v, sizeof(v)); }
inline Vd Splat(double x) { return Vd{} + x; }
inline double HorizontalSum(Vd v) {
  double s = 0.0;
  for (int l = 0; l < kLanes; ++l) s += v[l];
  return s;
}
inline Vd Max(Vd a, Vd b) { return a > b ? a : b; }

// e^x for x <= 0, to about one ulp: Cody-Waite reduction x = n ln2 + r, |r| <= ln2/2, a
// degree-13 Taylor polynomial for e^r (truncation < 2e-16), and 2^n built in the exponent bits.
// Below -708 (where e^x leaves the normal range) the result is 0: a responsibility that small
// is zero to every digit that matters.
inline Vd ExpNonPositive(Vd x) {
  const Vd shifter = Splat(0x1.8p52);  // adding it rounds to an integer kept in the low bits
  const auto tiny = x < Splat(-708.0);
  x = tiny ? Splat(-708.0) : x;
  const Vd t = x * 1.4426950408889634 + shifter;
  const Vd n = t - shifter;
  const Vi ni = (Vi)t - (Vi)shifter;
  Vd r = x - n * 6.93147180369123816490e-01;  // ln2 high part: n * hi is exact
  r = r - n * 1.90821492927058770002e-10;     // ln2 low part
  Vd p = Splat(1.0 / 6227020800.0);
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const Vd scale = (Vd)((ni + 1023) << 52);
  return tiny ? Splat(0.0) : p * scale;
}

// log x for positive normal x, to about one ulp: x = 2^e m with m in [sqrt(1/2), sqrt(2)),
// log m = 2 atanh((m-1)/(m+1)) by its series (|f| <= 0.172, 12 terms, truncation < 1e-17).
inline Vd LogPositive(Vd x) {
  const Vi bits = (Vi)x;
  Vi e = (bits >> 52) - 1023;
  Vd m = (Vd)((bits & 0x000fffffffffffffLL) | 0x3ff0000000000000LL);
  const Vi big = (Vi)(m > Splat(1.4142135623730951));
  m = big ? m * 0.5 : m;
  e = e - big;  // big is -1 where set
  const Vd shifter = Splat(0x1.8p52);
  const Vd ed = (Vd)(e + (Vi)shifter) - shifter;
  const Vd f = (m - 1.0) / (m + 1.0);
  const Vd f2 = f * f;
  Vd s = Splat(2.0 / 23.0);
  s = s * f2 + 2.0 / 21.0;
  s = s * f2 + 2.0 / 19.0;
  s = s * f2 + 2.0 / 17.0;
  s = s * f2 + 2.0 / 15.0;
  s = s * f2 + 2.0 / 13.0;
  s = s * f2 + 2.0 / 11.0;
  s = s * f2 + 2.0 / 9.0;
  s = s * f2 + 2.0 / 7.0;
  s = s * f2 + 2.0 / 5.0;
  s = s * f2 + 2.0 / 3.0;
  const Vd log_m = 2.0 * f + f * f2 * s;
  return ed * 6.93147180369123816490e-01 + (ed * 1.90821492927058770002e-10 + log_m);
}

// squared Mahalanobis distance of kLanes points: z = L^-1 (x - mu) by a right-looking forward
// substitution (after z_j is known, every later row is updated independently: short dependency
// chains), |z|^2 accumulated on the way; s holds d vectors of workspace
template <int kD>
inline Vd BlockMahalanobis(const double* x, int stride, int dim, const double* mu, const double* lower,
                           const double* inv_diag, Vd* s) {
  const int d = kD > 0 ? kD : dim;
#pragma GCC unroll 16
  for (int i = 0; i < d; ++i) s[i] = Load(x + i * stride) - mu[i];
  Vd maha = Splat(0.0);
#pragma GCC unroll 16
  for (int j = 0; j < d; ++j) {
    const Vd z = s[j] * inv_diag[j];
    maha += z * z;
#pragma GCC unroll 16
    for (int i = j + 1; i < d; ++i) s[i] -= lower[i * d + j] * z;
  }
  return maha;
}

// sum_b w_r(b) s_c(b) for kRows consecutive rows r of w and kCols consecutive columns c of s,
// added to acc[r * row_stride + c]: a register block of up to 2 x 4 independent accumulators
// (enough products in flight to hide the multiply-add latency, 6 loads per 8 products)
template <int kRows, int kCols>
inline void AccumulateBlock(const double* w, const double* s, int nb, Vd* acc, int row_stride) {
  Vd a[kRows][kCols];
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kCols; ++c) a[r][c] = Splat(0.0);
  for (int b = 0; b < nb; b += kLanes) {
    Vd wb[kRows];
    for (int r = 0; r < kRows; ++r) wb[r] = Load(w + r * kTile + b);
    for (int c = 0; c < kCols; ++c) {
      const Vd sb = Load(s + c * kTile + b);
      for (int r = 0; r < kRows; ++r) a[r][c] += wb[r] * sb;
    }
  }
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kCols; ++c) acc[r * row_stride + c] += a[r][c];
}

// columns 0..cols-1 of kRows rows starting at row i, four columns at a time
template <int kRows>
inline void AccumulateRows(const double* wbuf, const double* sbuf, int nb, Vd* second, int d, int i, int cols) {
  const double* w = wbuf + i * kTile;
  Vd* acc = second + i * d;
  int j = 0;
  for (; j + 4 <= cols; j += 4) AccumulateBlock<kRows, 4>(w, sbuf + j * kTile, nb, acc + j, d);
  switch (cols - j) {
    case 3: AccumulateBlock<kRows, 3>(w, sbuf + j * kTile, nb, acc + j, d); break;
    case 2: AccumulateBlock<kRows, 2>(w, sbuf + j * kTile, nb, acc + j, d); break;
    case 1: AccumulateBlock<kRows, 1>(w, sbuf + j * kTile, nb, acc + j, d); break;
    default: break;
  }
}

template <int kD>
void Pass(const MixturePassInput& in, MixturePassOutput& out) {
  const int d = kD > 0 ? kD : in.dim;
  const int nk = in.components;
  const bool moments = in.shifts != nullptr;

  // scratch: log-densities then responsibilities of a tile, the centred and the weighted tile,
  // vector accumulators, the workspace of the dynamic-dimension solve
  double* const lp = out.scratch;
  double* const sbuf = lp + nk * kTile;
  double* const wbuf = sbuf + d * kTile;
  Vd* const acc_ll = reinterpret_cast<Vd*>(wbuf + d * kTile);
  Vd* const acc_r = acc_ll + 1;
  Vd* const acc_first = acc_r + nk;
  Vd* const acc_second = acc_first + nk * d;
  Vd* const dyn = acc_second + nk * d * d;
  acc_ll[0] = Splat(0.0);
  if (moments)
    for (int a = 0; a < nk * (1 + d + d * d); ++a) acc_r[a] = Splat(0.0);

  Vd local[kD > 0 ? kD : 1];
  Vd* const work = kD > 0 ? local : dyn;

  for (int t0 = 0; t0 < in.points; t0 += kTile) {
    const int nb = in.points - t0 < kTile ? in.points - t0 : kTile;
    const double* const x = in.data + t0;

    // log w_k + log N(x | k) for every component
    for (int k = 0; k < nk; ++k) {
      const double* mu = in.means + k * d;
      const double* lower = in.lower + k * d * d;
      const double* inv = in.inv_diag + k * d;
      const double c = in.log_const[k];
      double* lpk = lp + k * kTile;
      for (int b = 0; b < nb; b += kLanes)
        Store(lpk + b, c - 0.5 * BlockMahalanobis<kD>(x + b, in.stride, d, mu, lower, inv, work));
    }

    // log-sum-exp per point; the exponentials become the responsibilities in place
    for (int b = 0; b < nb; b += kLanes) {
      Vd top = Load(lp + b);
      for (int k = 1; k < nk; ++k) top = Max(top, Load(lp + k * kTile + b));
      Vd sum = Splat(0.0);
      for (int k = 0; k < nk; ++k) {
        const Vd e = ExpNonPositive(Load(lp + k * kTile + b) - top);
        Store(lp + k * kTile + b, e);
        sum += e;
      }
      const Vd ll = top + LogPositive(sum);
      const Vd mask = Load(in.mask + t0 + b);
      acc_ll[0] += ll * mask;
      if (out.point_loglik) Store(out.point_loglik + t0 + b, ll);
      const Vd scale = mask / sum;
      for (int k = 0; k < nk; ++k) {
        const Vd r = Load(lp + k * kTile + b) * scale;
        Store(lp + k * kTile + b, r);
        if (out.resp) Store(out.resp + static_cast<long>(k) * in.points + t0 + b, r);
      }
    }
    if (!moments) continue;

    // responsibility-weighted moments about the shift: sum r, sum r s, sum r s s^T
    for (int k = 0; k < nk; ++k) {
      const double* shift = in.shifts + k * d;
      const double* rk = lp + k * kTile;
      Vd* first = acc_first + k * d;
      for (int b = 0; b < nb; b += kLanes) {
        const Vd r = Load(rk + b);
        acc_r[k] += r;
#pragma GCC unroll 16
        for (int i = 0; i < d; ++i) {
          const Vd s = Load(x + i * in.stride + b) - shift[i];
          const Vd w = r * s;
          Store(sbuf + i * kTile + b, s);
          Store(wbuf + i * kTile + b, w);
          first[i] += w;
        }
      }
      // lower triangle by pairs of rows (the pair's upper corner element comes along unused)
      Vd* second = acc_second + k * d * d;
      int i = 0;
      for (; i + 1 < d; i += 2) AccumulateRows<2>(wbuf, sbuf, nb, second, d, i, i + 2);
      if (i < d) AccumulateRows<1>(wbuf, sbuf, nb, second, d, i, i + 1);
    }
  }

  out.loglik = HorizontalSum(acc_ll[0]);
  if (!moments) return;
  for (int k = 0; k < nk; ++k) {
    out.resp_sum[k] = HorizontalSum(acc_r[k]);
    for (int i = 0; i < d; ++i) {
      out.first[k * d + i] = HorizontalSum(acc_first[k * d + i]);
      for (int j = 0; j <= i; ++j) {
        const double v = HorizontalSum(acc_second[(k * d + i) * d + j]);
        out.second[(k * d + i) * d + j] = v;
        out.second[(k * d + j) * d + i] = v;
      }
    }
  }
}

// fixed dimensions unroll completely and keep the solve in registers; others use the loop form
inline void PassAnyDimension(const MixturePassInput& in, MixturePassOutput& out) {
  switch (in.dim) {
    case 1: Pass<1>(in, out); return;
    case 2: Pass<2>(in, out); return;
    case 3: Pass<3>(in, out); return;
    case 4: Pass<4>(in, out); return;
    case 5: Pass<5>(in, out); return;
    case 6: Pass<6>(in, out); return;
    case 7: Pass<7>(in, out); return;
    case 8: Pass<8>(in, out); return;
    case 9: Pass<9>(in, out); return;
    case 10: Pass<10>(in, out); return;
    default: Pass<0>(in, out); return;
  }
}
