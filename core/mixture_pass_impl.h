// The body of the mixture pass (core/mixture_pass.h), written once with GCC/Clang vector
// extensions and compiled once per instruction set: each core/mixture_pass_<isa>.cpp defines
// kLanes and includes this file inside its own namespace.
//
// Deliberately includes nothing: inline standard-library code compiled here with wider
// instructions could be the copy the linker keeps for the whole program, and a CPU without
// those instructions would then crash far away from here. Only builtins and plain loops.
//
// Layout: points are vectorised kLanes at a time; the data comes in tiles of kMixturePassTile
// points, each channel contiguous within its tile (a compile-time stride: one base register
// addresses every channel), and a tile's buffers stay in L1.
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

// kBlocks vectors of points: their largest log-density over the components (into tops), the
// exponentials of the differences (in place, lp row k at lp + k * kTile) and their sums (sums)
template <int kBlocks>
inline void ExpBlocks(double* lp, int nk, double* tops, double* sums) {
  Vd top[kBlocks], sum[kBlocks];
  for (int q = 0; q < kBlocks; ++q) {
    top[q] = Load(lp + q * kLanes);
    sum[q] = Splat(0.0);
  }
  for (int k = 1; k < nk; ++k)
    for (int q = 0; q < kBlocks; ++q) top[q] = Max(top[q], Load(lp + k * kTile + q * kLanes));
  for (int k = 0; k < nk; ++k)
    for (int q = 0; q < kBlocks; ++q) {
      const Vd e = ExpNonPositive(Load(lp + k * kTile + q * kLanes) - top[q]);
      Store(lp + k * kTile + q * kLanes, e);
      sum[q] += e;
    }
  for (int q = 0; q < kBlocks; ++q) {
    Store(tops + q * kLanes, top[q]);
    Store(sums + q * kLanes, sum[q]);
  }
}

// kBlocks vectors of points: log-likelihood top + log(sum), added to acc (masked) and written
// to point_loglik when given; sums becomes mask / sum, the responsibilities' scale
template <int kBlocks>
inline void LogBlocks(const double* tops, double* sums, const double* mask, Vd* acc, double* point_loglik) {
  Vd ll[kBlocks], m[kBlocks], sum[kBlocks];
  for (int q = 0; q < kBlocks; ++q) {
    sum[q] = Load(sums + q * kLanes);
    m[q] = Load(mask + q * kLanes);
  }
  for (int q = 0; q < kBlocks; ++q) ll[q] = Load(tops + q * kLanes) + LogPositive(sum[q]);
  for (int q = 0; q < kBlocks; ++q) {
    acc[0] += ll[q] * m[q];
    if (point_loglik) Store(point_loglik + q * kLanes, ll[q]);
    Store(sums + q * kLanes, m[q] / sum[q]);
  }
}

// squared Mahalanobis distances of kBlocks x kLanes points (kBlocks vectors at x, x + kLanes,
// ...): z = L^-1 (x - mu) by a right-looking forward substitution (after z_j is known, every
// later row is updated independently: short dependency chains), |z|^2 accumulated on the way;
// two blocks side by side give the out-of-order core two independent chains to interleave.
// s holds kBlocks x d vectors of workspace.
template <int kD, int kBlocks>
inline void BlockMahalanobis(const double* x, int dim, const double* mu, const double* lower,
                             const double* inv_diag, Vd* s, Vd* maha) {
  const int d = kD > 0 ? kD : dim;
#pragma GCC unroll 16
  for (int i = 0; i < d; ++i)
    for (int q = 0; q < kBlocks; ++q) s[q * d + i] = Load(x + i * kTile + q * kLanes) - mu[i];
  for (int q = 0; q < kBlocks; ++q) maha[q] = Splat(0.0);
#pragma GCC unroll 16
  for (int j = 0; j < d; ++j) {
    Vd z[kBlocks];
    for (int q = 0; q < kBlocks; ++q) {
      z[q] = s[q * d + j] * inv_diag[j];
      maha[q] += z[q] * z[q];
    }
#pragma GCC unroll 16
    for (int i = j + 1; i < d; ++i) {
      const double l = lower[i * d + j];
      for (int q = 0; q < kBlocks; ++q) s[q * d + i] -= l * z[q];
    }
  }
}

// second moments sum_b w_r(b) s_c(b) of kRows rows from row i and kCols columns from column j,
// with s = x - shift and w = r s formed on the fly from the tile (no buffers to write and read
// back), added to second[r * d + c]; a register block of up to 2 x 4 independent accumulators
// keeps enough multiply-adds in flight to hide their latency. The first block of a row block
// (kFirst) also sums w, the first moments.
template <int kRows, int kCols, bool kFirst>
inline void MomentBlock(const double* x, const double* r, const double* shift, int nb, int i, int j,
                        int d, Vd* second, Vd* first) {
  Vd a[kRows][kCols];
  Vd f[kRows];
  for (int q = 0; q < kRows; ++q) {
    f[q] = Splat(0.0);
    for (int c = 0; c < kCols; ++c) a[q][c] = Splat(0.0);
  }
  for (int b = 0; b < nb; b += kLanes) {
    const Vd rb = Load(r + b);
    Vd w[kRows];
    for (int q = 0; q < kRows; ++q) {
      w[q] = rb * (Load(x + (i + q) * kTile + b) - shift[i + q]);
      if (kFirst) f[q] += w[q];
    }
    for (int c = 0; c < kCols; ++c) {
      const Vd sb = Load(x + (j + c) * kTile + b) - shift[j + c];
      for (int q = 0; q < kRows; ++q) a[q][c] += w[q] * sb;
    }
  }
  for (int q = 0; q < kRows; ++q) {
    if (kFirst) first[i + q] += f[q];
    for (int c = 0; c < kCols; ++c) second[(i + q) * d + j + c] += a[q][c];
  }
}

// columns 0..cols-1 of kRows rows from row i, four columns at a time
template <int kRows>
inline void MomentRows(const double* x, const double* r, const double* shift, int nb, int i, int cols,
                       int d, Vd* second, Vd* first) {
  switch (cols < 4 ? cols : 4) {
    case 1: MomentBlock<kRows, 1, true>(x, r, shift, nb, i, 0, d, second, first); break;
    case 2: MomentBlock<kRows, 2, true>(x, r, shift, nb, i, 0, d, second, first); break;
    case 3: MomentBlock<kRows, 3, true>(x, r, shift, nb, i, 0, d, second, first); break;
    default: MomentBlock<kRows, 4, true>(x, r, shift, nb, i, 0, d, second, first); break;
  }
  int j = 4;
  for (; j + 4 <= cols; j += 4) MomentBlock<kRows, 4, false>(x, r, shift, nb, i, j, d, second, first);
  switch (cols - j) {
    case 3: MomentBlock<kRows, 3, false>(x, r, shift, nb, i, j, d, second, first); break;
    case 2: MomentBlock<kRows, 2, false>(x, r, shift, nb, i, j, d, second, first); break;
    case 1: MomentBlock<kRows, 1, false>(x, r, shift, nb, i, j, d, second, first); break;
    default: break;
  }
}

// vector registers of the instruction set (AVX-512 has 32, the others 16)
constexpr int kRegisters = kLanes >= 8 ? 32 : 16;

// registers a group of rows kR0..kR1-1 of the second moments needs: the centred columns
// 0..kR1-1, one accumulator per lower-triangle entry and per row, r and w
constexpr int GroupRegisters(int r0, int r1) { return r1 + (r1 * (r1 + 1) - r0 * (r0 + 1)) / 2 + (r1 - r0) + 2; }

// the end of the group of rows starting at r0: as many rows as fit the registers (at least one)
constexpr int GroupEnd(int d, int r0) {
  int r1 = r0 + 1;
  while (r1 < d && GroupRegisters(r0, r1 + 1) <= kRegisters) ++r1;
  return r1;
}

// rows kR0..kR1-1 of sum r s s^T (entries j <= i) and of sum r s, s = x - shift, in one sweep
// over the tile with every sum in a register: each loaded and centred column feeds all the
// group's products (fixed dimensions only; the loop bounds are constants and unroll)
template <int kR0, int kR1>
inline void MomentGroup(const double* x, const double* r, const double* shift, int nb, int d, Vd* second, Vd* first) {
  constexpr int kAcc = (kR1 * (kR1 + 1) - kR0 * (kR0 + 1)) / 2;
  Vd a[kAcc];
  Vd f[kR1 - kR0];
  for (int q = 0; q < kAcc; ++q) a[q] = Splat(0.0);
  for (int q = 0; q < kR1 - kR0; ++q) f[q] = Splat(0.0);
  for (int b = 0; b < nb; b += kLanes) {
    const Vd rb = Load(r + b);
    Vd s[kR1];
#pragma GCC unroll 16
    for (int j = 0; j < kR1; ++j) s[j] = Load(x + j * kTile + b) - shift[j];
    int q = 0;
#pragma GCC unroll 16
    for (int i = kR0; i < kR1; ++i) {
      const Vd w = rb * s[i];
      f[i - kR0] += w;
#pragma GCC unroll 16
      for (int j = 0; j <= i; ++j) a[q++] += w * s[j];
    }
  }
  int q = 0;
  for (int i = kR0; i < kR1; ++i) {
    first[i] += f[i - kR0];
    for (int j = 0; j <= i; ++j) second[i * d + j] += a[q++];
  }
}

// every row from kR0 on, group by group; rows too wide for the registers take the chunked path
template <int kD, int kR0>
inline void MomentGroups(const double* x, const double* r, const double* shift, int nb, Vd* second, Vd* first) {
  if constexpr (kR0 < kD) {
    constexpr int kR1 = GroupEnd(kD, kR0);
    if constexpr (GroupRegisters(kR0, kR1) <= kRegisters) {
      MomentGroup<kR0, kR1>(x, r, shift, nb, kD, second, first);
    } else {
      for (int i = kR0; i < kR1; ++i) MomentRows<1>(x, r, shift, nb, i, i + 1, kD, second, first);
    }
    MomentGroups<kD, kR1>(x, r, shift, nb, second, first);
  }
}

template <int kD>
void Pass(const MixturePassInput& in, MixturePassOutput& out) {
  const int d = kD > 0 ? kD : in.dim;
  const int nk = in.components;
  const bool moments = in.shifts != nullptr;

  // scratch: log-densities then responsibilities of a tile, two per-point rows, vector
  // accumulators, the workspace of the dynamic-dimension solve
  double* const lp = out.scratch;
  double* const tops = lp + nk * kTile;  // per point of the tile: the largest log-density,
  double* const sums = tops + kTile;     // the sum of exponentials, then mask / sum
  Vd* const acc_ll = reinterpret_cast<Vd*>(sums + kTile);
  Vd* const acc_r = acc_ll + 1;
  Vd* const acc_first = acc_r + nk;
  Vd* const acc_second = acc_first + nk * d;
  Vd* const dyn = acc_second + nk * d * d;
  acc_ll[0] = Splat(0.0);
  if (moments)
    for (int a = 0; a < nk * (1 + d + d * d); ++a) acc_r[a] = Splat(0.0);

  Vd local[kD > 0 ? 2 * kD : 1];
  Vd* const work = kD > 0 ? local : dyn;

  for (int t0 = 0; t0 < in.points; t0 += kTile) {
    const int nb = in.points - t0 < kTile ? in.points - t0 : kTile;
    const double* const x = in.data + static_cast<long>(t0) * d;  // the tile: channel i at x + i * kTile

    // log w_k + log N(x | k) for every component
    for (int k = 0; k < nk; ++k) {
      const double* mu = in.means + k * d;
      const double* lower = in.lower + k * d * d;
      const double* inv = in.inv_diag + k * d;
      const double c = in.log_const[k];
      double* lpk = lp + k * kTile;
      Vd maha[2];
      int b = 0;
      for (; b + 2 * kLanes <= nb; b += 2 * kLanes) {
        BlockMahalanobis<kD, 2>(x + b, d, mu, lower, inv, work, maha);
        Store(lpk + b, c - 0.5 * maha[0]);
        Store(lpk + b + kLanes, c - 0.5 * maha[1]);
      }
      if (b < nb) {
        BlockMahalanobis<kD, 1>(x + b, d, mu, lower, inv, work, maha);
        Store(lpk + b, c - 0.5 * maha[0]);
      }
    }

    // log-sum-exp per point. Each vector's chain (max, exp, sum, log, division) is long and the
    // core would wait on it, so several vectors are worked side by side: the exponentials and
    // their sums two vectors at a time, the logarithms four at a time, then the
    // responsibilities in place of the exponentials.
    int b = 0;
    for (; b + 2 * kLanes <= nb; b += 2 * kLanes) ExpBlocks<2>(lp + b, nk, tops + b, sums + b);
    for (; b < nb; b += kLanes) ExpBlocks<1>(lp + b, nk, tops + b, sums + b);
    for (b = 0; b + 4 * kLanes <= nb; b += 4 * kLanes)
      LogBlocks<4>(tops + b, sums + b, in.mask + t0 + b, acc_ll, out.point_loglik ? out.point_loglik + t0 + b : nullptr);
    for (; b < nb; b += kLanes)
      LogBlocks<1>(tops + b, sums + b, in.mask + t0 + b, acc_ll, out.point_loglik ? out.point_loglik + t0 + b : nullptr);
    for (int k = 0; k < nk; ++k)
      for (b = 0; b < nb; b += kLanes) {
        const Vd r = Load(lp + k * kTile + b) * Load(sums + b);
        Store(lp + k * kTile + b, r);
        if (out.resp) Store(out.resp + static_cast<long>(k) * in.points + t0 + b, r);
      }
    if (!moments) continue;

    // responsibility-weighted moments about the shift: sum r, sum r s, sum r s s^T (the lower
    // triangle by pairs of rows; the pair's upper corner element comes along unused)
    for (int k = 0; k < nk; ++k) {
      const double* shift = in.shifts + k * d;
      const double* rk = lp + k * kTile;
      Vd sum_r = Splat(0.0);
      for (int b = 0; b < nb; b += kLanes) sum_r += Load(rk + b);
      acc_r[k] += sum_r;
      Vd* second = acc_second + k * d * d;
      Vd* first = acc_first + k * d;
      if constexpr (kD > 0) {
        MomentGroups<kD, 0>(x, rk, shift, nb, second, first);
      } else {
        int i = 0;
        for (; i + 1 < d; i += 2) MomentRows<2>(x, rk, shift, nb, i, i + 2, d, second, first);
        if (i < d) MomentRows<1>(x, rk, shift, nb, i, i + 1, d, second, first);
      }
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
