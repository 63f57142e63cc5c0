#include "ui/plot_math.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hst::ui::plot {

double NiceNumber(double v, bool round) {
  if (!(v > 0) || !std::isfinite(v)) return 1.0;
  const double exponent = std::floor(std::log10(v));
  const double power = std::pow(10.0, exponent);
  const double f = v / power;  // in [1, 10)
  double nice;
  if (round) {
    nice = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  } else {
    nice = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
  }
  return nice * power;
}

Ticks NiceTicks(Range r, int target_count, bool integer) {
  r = Widen(r);
  Ticks t;
  const int n = std::max(2, target_count);
  // Heckbert's nice step, taken from the span itself rather than from a first "nice span": with
  // tight (unpadded-to-ticks) ranges this lands closer to the requested count
  double step = NiceNumber(r.span() / (n - 1), true);
  if (integer) step = std::max(1.0, std::round(step));
  t.step = step;

  // ticks are integer multiples of the step (no accumulated round-off); the small tolerance keeps
  // end ticks that are equal to lo/hi up to representation error
  const double eps = step * 1e-9;
  const long long first = static_cast<long long>(std::ceil((r.lo - eps) / step));
  const long long last = static_cast<long long>(std::floor((r.hi + eps) / step));
  for (long long k = first; k <= last && t.major.size() < 1000; ++k) {
    double v = static_cast<double>(k) * step;
    if (std::abs(v) < eps) v = 0.0;
    t.major.push_back(v);
  }

  // minor ticks: 5 per major step for 1 and 5 steps, 4 for 2 steps; none for integer unit steps
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
  int divisions = std::abs(mantissa - 2.0) < 1e-6 ? 4 : 5;
  if (integer && step <= 1.0) divisions = 1;
  if (divisions > 1) {
    const double minor = step / divisions;
    const long long mfirst = static_cast<long long>(std::ceil((r.lo - eps) / minor));
    const long long mlast = static_cast<long long>(std::floor((r.hi + eps) / minor));
    for (long long k = mfirst; k <= mlast && t.minor.size() < 5000; ++k) {
      if (k % divisions == 0) continue;  // a major tick
      t.minor.push_back(static_cast<double>(k) * minor);
    }
  }
  return t;
}

std::string FormatTick(double v, double step) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  step = std::abs(step);
  if (!(step > 0) || !std::isfinite(step)) step = 1.0;
  // a value that is zero up to the step's resolution is shown as "0", never "-0"
  if (std::abs(v) < step * 1e-6) v = 0.0;
  char buf[64];
  const double magnitude = std::max(std::abs(v), step);
  if (magnitude >= 1e6 || step < 1e-4) {
    // scientific: significant digits enough to tell neighbouring ticks apart
    const int digits = std::clamp(static_cast<int>(std::floor(std::log10(magnitude / step) + 1e-9)), 0, 10);
    std::snprintf(buf, sizeof buf, "%.*e", digits, v);
    // "5.0e+06" -> "5.0e6", "2e-05" -> "2e-5"
    std::string s = buf;
    const size_t e = s.find('e');
    if (e != std::string::npos) {
      std::string mant = s.substr(0, e), exp = s.substr(e + 1);
      const bool neg = !exp.empty() && exp[0] == '-';
      if (!exp.empty() && (exp[0] == '+' || exp[0] == '-')) exp.erase(0, 1);
      exp.erase(0, std::min(exp.find_first_not_of('0'), exp.size() - 1));
      s = mant + "e" + (neg ? "-" : "") + exp;
    }
    return s;
  }
  const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);
  return s;
}

Range Widen(Range r) {
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) return Range{0.0, 1.0};
  if (r.hi < r.lo) std::swap(r.lo, r.hi);
  if (r.hi - r.lo <= std::max(std::abs(r.lo), std::abs(r.hi)) * 1e-12) {
    const double c = 0.5 * (r.lo + r.hi);
    const double half = std::max(std::abs(c) * 0.1, 0.5);
    return Range{c - half, c + half};
  }
  return r;
}

Range Union(Range a, Range b) { return Range{std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }

namespace {

// extremes of the finite values, {+inf, -inf} when there are none
Range Extremes(const double* values, int n, Range acc) {
  for (int i = 0; i < n; ++i) {
    const double v = values[i];
    if (!std::isfinite(v)) continue;
    acc.lo = std::min(acc.lo, v);
    acc.hi = std::max(acc.hi, v);
  }
  return acc;
}

constexpr Range kEmpty{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};

Range Padded(Range r, double pad) {
  if (r.lo > r.hi) return Range{0.0, 1.0};  // nothing finite
  r = Widen(r);
  const double p = pad * r.span();
  return Range{r.lo - p, r.hi + p};
}

}  // namespace

Range FitValues(const double* values, int n, double pad) { return Padded(Extremes(values, n, kEmpty), pad); }

Range FitRange(const std::vector<const std::vector<double>*>& series, double pad) {
  Range acc = kEmpty;
  for (const std::vector<double>* s : series)
    if (s) acc = Extremes(s->data(), static_cast<int>(s->size()), acc);
  return Padded(acc, pad);
}

void EqualAspect(Range* x, Range* y, float width_px, float height_px) {
  if (width_px <= 0 || height_px <= 0) return;
  *x = Widen(*x);
  *y = Widen(*y);
  const double ux = x->span() / width_px;   // data units per pixel
  const double uy = y->span() / height_px;
  // grow the axis with fewer units per pixel so both reach the larger one
  if (ux > uy) {
    const double c = 0.5 * (y->lo + y->hi), half = 0.5 * ux * height_px;
    *y = Range{c - half, c + half};
  } else {
    const double c = 0.5 * (x->lo + x->hi), half = 0.5 * uy * width_px;
    *x = Range{c - half, c + half};
  }
}

float DataToPixelX(const Transform& t, double x) {
  return static_cast<float>(t.px.x0 + (x - t.x.lo) / t.x.span() * t.px.width());
}
float DataToPixelY(const Transform& t, double y) {
  return static_cast<float>(t.px.y1 - (y - t.y.lo) / t.y.span() * t.px.height());
}
double PixelToDataX(const Transform& t, float px) {
  return t.x.lo + (px - t.px.x0) / static_cast<double>(t.px.width()) * t.x.span();
}
double PixelToDataY(const Transform& t, float py) {
  return t.y.lo + (t.px.y1 - py) / static_cast<double>(t.px.height()) * t.y.span();
}

std::vector<int> DecimateMinMax(const double* xs, const double* ys, int n, Range r, int columns) {
  std::vector<int> out;
  if (n <= 0) return out;
  columns = std::max(1, columns);
  r = Widen(r);
  // small series: nothing to gain, keep every finite sample
  if (n <= 4 * columns) {
    for (int i = 0; i < n; ++i)
      if (std::isfinite(xs[i]) && std::isfinite(ys[i])) out.push_back(i);
    return out;
  }
  out.reserve(static_cast<size_t>(4 * columns + 2));

  int before = -1;  // last finite sample left of the range
  int after = -1;   // first finite sample right of the range
  int bucket = -1;  // current bucket and its first/min/max/last samples
  int first = -1, lo = -1, hi = -1, last = -1;
  const auto flush = [&] {
    if (first < 0) return;
    int picks[4] = {first, lo, hi, last};
    std::sort(picks, picks + 4);
    for (int k = 0; k < 4; ++k)
      if (k == 0 || picks[k] != picks[k - 1]) out.push_back(picks[k]);
    first = lo = hi = last = -1;
  };
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) continue;
    if (xs[i] < r.lo) {
      before = i;
      continue;
    }
    if (xs[i] > r.hi) {
      after = i;
      break;
    }
    const int b = std::min(columns - 1, static_cast<int>((xs[i] - r.lo) / r.span() * columns));
    if (b != bucket) {
      flush();
      bucket = b;
    }
    if (first < 0) first = lo = hi = i;
    if (ys[i] < ys[lo]) lo = i;
    if (ys[i] > ys[hi]) hi = i;
    last = i;
  }
  flush();
  if (before >= 0) out.insert(out.begin(), before);
  if (after >= 0) out.push_back(after);
  return out;
}

BandPoints DecimateBand(const double* xs, const double* lo, const double* hi, int n, Range r, int columns) {
  BandPoints out;
  columns = std::max(1, columns);
  r = Widen(r);
  const auto keep = [&](double x, double l, double h) {
    out.x.push_back(x);
    out.lo.push_back(l);
    out.hi.push_back(h);
  };
  const auto finite = [&](int i) { return std::isfinite(xs[i]) && std::isfinite(lo[i]) && std::isfinite(hi[i]); };
  if (n <= 2 * columns) {
    for (int i = 0; i < n; ++i)
      if (finite(i)) keep(xs[i], lo[i], hi[i]);
    return out;
  }
  int bucket = -1, count = 0;
  double sum_x = 0, min_lo = 0, max_hi = 0;
  const auto flush = [&] {
    if (count > 0) keep(sum_x / count, min_lo, max_hi);
    count = 0;
    sum_x = 0;
  };
  int after = -1;
  for (int i = 0; i < n; ++i) {
    if (!finite(i)) continue;
    if (xs[i] < r.lo) {
      // only the last sample left of the range matters: restart with it
      out = BandPoints{};
      keep(xs[i], lo[i], hi[i]);
      continue;
    }
    if (xs[i] > r.hi) {
      after = i;
      break;
    }
    const int b = std::min(columns - 1, static_cast<int>((xs[i] - r.lo) / r.span() * columns));
    if (b != bucket) {
      flush();
      bucket = b;
      min_lo = lo[i];
      max_hi = hi[i];
    }
    sum_x += xs[i];
    min_lo = std::min(min_lo, lo[i]);
    max_hi = std::max(max_hi, hi[i]);
    ++count;
  }
  flush();
  if (after >= 0) keep(xs[after], lo[after], hi[after]);
  return out;
}

int NearestIndex(const double* xs, int n, double x) {
  if (n <= 0) return -1;
  const double* it = std::lower_bound(xs, xs + n, x);
  if (it == xs) return 0;
  if (it == xs + n) return n - 1;
  const int i = static_cast<int>(it - xs);
  return (x - xs[i - 1] <= xs[i] - x) ? i - 1 : i;
}

}  // namespace hst::ui::plot
