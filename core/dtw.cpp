#include "core/dtw.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

namespace hst::core {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// rows of the cost matrix filled together: their dependency chains (each cell waits for its left
// neighbour) are independent at equal "row + column" offsets, so interleaving them hides the
// latency of the min/add chain that bounds a row-by-row loop
constexpr int kStrip = 4;

enum Step : std::uint8_t { kDiagonal = 0, kStepA = 1, kStepB = 2 };

// the step into a cell as two bits, "up beat the diagonal" and "left beat both": stored without
// branches, which the data would make unpredictable, and decoded on the way back
inline std::uint8_t StepOf(bool up_beats_diag, bool left_beats) {
  return static_cast<std::uint8_t>(up_beats_diag | (left_beats << 1));
}
inline Step DecodeStep(std::uint8_t bits) { return bits & 2 ? kStepB : bits & 1 ? kStepA : kDiagonal; }

// the columns [lo_i, hi_i] each row may visit
struct BandWindows {
  std::vector<int> lo, hi;
};

BandWindows MakeWindows(int N, int M, int band) {
  BandWindows w{std::vector<int>(N, 0), std::vector<int>(N, M - 1)};
  if (band < 0) return w;
  const double slope = N > 1 ? static_cast<double>(M - 1) / (N - 1) : 0.0;
  for (int i = 0; i < N; ++i) {
    const double centre = N > 1 ? i * slope : 0.0;
    // rounded outward, so a fractional centre keeps both neighbouring columns
    w.lo[i] = std::max(0, static_cast<int>(std::floor(centre - band + 1e-9)));
    w.hi[i] = std::min(M - 1, static_cast<int>(std::ceil(centre + band - 1e-9)));
  }
  // the corners belong to the path, and consecutive rows must connect (a step from row i reaches
  // column hi_i + 1 at most): widen where a narrow band over a steep diagonal would cut it
  w.lo[0] = 0;
  w.hi[N - 1] = M - 1;
  if (N == 1) w.hi[0] = M - 1;
  for (int i = 0; i + 1 < N; ++i)
    if (w.lo[i + 1] > w.hi[i] + 1) w.hi[i] = w.lo[i + 1] - 1;
  for (int i = N - 1; i > 0; --i) w.hi[i - 1] = std::min(w.hi[i - 1], w.hi[i]);
  return w;
}

// x86-64 builds compile the distance kernels twice, for AVX2 and for the baseline, and pick one
// when the program loads (GCC/Clang function multi-versioning): the distances are most of the
// work and AVX2 doubles their width. Elsewhere, and with clang (which does not multi-version
// function templates), there is the one portable version. Not under ThreadSanitizer either: the
// resolver runs while the loader relocates, before TSan's runtime exists, and its instrumented
// entry crashes the program at start.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define HST_DTW_KERNEL __attribute__((target_clones("avx2", "default")))
#else
#define HST_DTW_KERNEL
#endif

// squared differences of kN channels (columns b[0..kN-1] against values a[0..kN-1]) for
// j in [lo, hi], written (kFirst) or added to d[j]; a plain loop over j that the compiler
// vectorises, with the partial sum of the kN channels kept in registers
template <int kN, bool kFirst>
HST_DTW_KERNEL void SquaredDifferences(const double* const* b, const double* a, int lo, int hi, double* __restrict d) {
  for (int j = lo; j <= hi; ++j) {
    double sum = 0.0;
    for (int c = 0; c < kN; ++c) {
      const double diff = b[c][j] - a[c];
      sum += diff * diff;
    }
    d[j] = kFirst ? sum : d[j] + sum;
  }
}

// vectorised because this file is built with -fno-math-errno (core/CMakeLists.txt)
HST_DTW_KERNEL void SquareRoots(int lo, int hi, double* __restrict d) {
  for (int j = lo; j <= hi; ++j) d[j] = std::sqrt(d[j]);
}

template <bool kFirst>
void SquaredDifferences(int n, const double* const* b, const double* a, int lo, int hi, double* d) {
  switch (n) {
    case 1: return SquaredDifferences<1, kFirst>(b, a, lo, hi, d);
    case 2: return SquaredDifferences<2, kFirst>(b, a, lo, hi, d);
    case 3: return SquaredDifferences<3, kFirst>(b, a, lo, hi, d);
    default: return SquaredDifferences<4, kFirst>(b, a, lo, hi, d);
  }
}

// Euclidean distances of a_i to b_j for j in [lo, hi] into out[j]; b is column-major, so each
// channel is contiguous over samples; channels go four per pass
void DistanceRow(const Eigen::Ref<const Eigen::MatrixXd>& a, int i, const Eigen::Ref<const Eigen::MatrixXd>& b,
                 int lo, int hi, double* out) {
  const int C = static_cast<int>(b.cols());
  for (int c = 0; c < C; c += 4) {
    const int n = std::min(4, C - c);
    const double* cols[4];
    double values[4];
    for (int k = 0; k < n; ++k) {
      cols[k] = b.col(c + k).data();
      values[k] = a(i, c + k);
    }
    if (c == 0)
      SquaredDifferences<true>(n, cols, values, lo, hi, out);
    else
      SquaredDifferences<false>(n, cols, values, lo, hi, out);
  }
  SquareRoots(lo, hi, out);
}

// where each row's directions are stored: bytes [offset, offset + hi - lo] for columns [lo, hi]
struct StepStore {
  std::unique_ptr<std::uint8_t[]> steps;  // left uninitialised: every stored cell is written
  std::vector<std::int64_t> offset;        // (N)
  std::vector<int> first;                  // first stored column of each row (N)
  Step At(int i, int j) const { return DecodeStep(steps[offset[i] + (j - first[i])]); }
};

// the cumulative cost D(N-1, M-1); with `store`, also the step taken into every cell
template <bool kStore>
double Accumulate(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
                  const BandWindows& w, StepStore* store) {
  const int N = static_cast<int>(a.rows());
  const int M = static_cast<int>(b.rows());
  const size_t stride = static_cast<size_t>(M) + 1;
  // rows of D and of the pair costs, shifted by one column: slot j + 1 holds column j, slot 0 the
  // virtual column -1 (infinite, except D(-1, -1) = 0 above the first cell)
  std::vector<double> buffer((kStrip + 1) * stride, kInf);
  std::vector<double> costs(kStrip * stride, kInf);
  double* prev = buffer.data();
  double* rows[kStrip];
  double* cost[kStrip];
  for (int r = 0; r < kStrip; ++r) {
    rows[r] = buffer.data() + (r + 1) * stride;
    cost[r] = costs.data() + r * stride;
  }
  prev[0] = 0.0;
  int prev_hi = M - 1;  // prev holds valid values up to this column
  if constexpr (kStore) {
    store->offset.resize(N);
    store->first.resize(N);
    std::int64_t total = 0;
    for (int i0 = 0; i0 < N; i0 += kStrip) {
      const int R = std::min(kStrip, N - i0);
      const int width = w.hi[i0 + R - 1] - w.lo[i0] + 1;
      for (int r = 0; r < R; ++r) {
        store->offset[i0 + r] = total;
        store->first[i0 + r] = w.lo[i0];
        total += width;
      }
    }
    store->steps.reset(new std::uint8_t[static_cast<size_t>(total)]);
  }

  for (int i0 = 0; i0 < N; i0 += kStrip) {
    const int R = std::min(kStrip, N - i0);
    const int L = w.lo[i0];
    const int H = w.hi[i0 + R - 1];
    // the previous row is infinite beyond what it computed
    for (int j = prev_hi + 1; j <= H; ++j) prev[j + 1] = kInf;
    // pair costs of the strip, infinite outside each row's own window
    for (int r = 0; r < R; ++r) {
      const int i = i0 + r;
      double* c = cost[r] + 1;  // c[j] = cost of column j
      for (int j = L; j < w.lo[i]; ++j) c[j] = kInf;
      DistanceRow(a, i, b, w.lo[i], w.hi[i], c);
      for (int j = w.hi[i] + 1; j <= H; ++j) c[j] = kInf;
      rows[r][L] = kInf;  // column L - 1 is outside the strip
    }
    std::uint8_t* step[kStrip] = {};
    if constexpr (kStore)
      for (int r = 0; r < R; ++r) step[r] = store->steps.get() + store->offset[i0 + r];  // column L first

    // one cell from memory: D(r, j) from D(r-1, j-1), D(r-1, j), D(r, j-1); ties prefer the diagonal
    auto cell = [&](int r, int j) {
      const double* up_row = r == 0 ? prev : rows[r - 1];
      const double diag = up_row[j];
      const double up = up_row[j + 1];
      const double left = rows[r][j];
      const double m1 = std::min(diag, up);  // diag on a tie
      rows[r][j + 1] = cost[r][j + 1] + std::min(m1, left);
      if constexpr (kStore) step[r][j - L] = StepOf(up < diag, left < m1);
    };
    // anti-diagonal sweep: at offset s row r handles column L + s - r, so the R cells of one offset
    // are independent and their chains overlap in the pipeline
    const int span = H - L + 1;
    const int last = span + R - 1;
    const bool hot = R == kStrip && span >= kStrip;
    const int hot_begin = hot ? kStrip - 1 : last;
    const int hot_end = hot ? span : last;
    for (int s = 0; s < hot_begin; ++s)
      for (int r = std::max(0, s - span + 1); r <= std::min(R - 1, s); ++r) cell(r, L + s - r);
    if (hot) {
      // every row busy: keep each row's last two values in registers. Row r at offset s needs its
      // own value from s-1 (left), row r-1's from s-1 (up) and from s-2 (diagonal)
      double v1[kStrip];
      double v2[kStrip];
      for (int r = 0; r < kStrip; ++r) v1[r] = rows[r][L + hot_begin - r];
      for (int r = 0; r + 1 < kStrip; ++r) v2[r] = rows[r][L + hot_begin - r - 1];
      for (int s = hot_begin; s < hot_end; ++s) {
        double v[kStrip];
        for (int r = 0; r < kStrip; ++r) {
          const int j = L + s - r;
          const double diag = r == 0 ? prev[j] : v2[r - 1];
          const double up = r == 0 ? prev[j + 1] : v1[r - 1];
          const double left = v1[r];
          const double m1 = std::min(diag, up);
          v[r] = cost[r][j + 1] + std::min(m1, left);
          if constexpr (kStore) step[r][j - L] = StepOf(up < diag, left < m1);
        }
        rows[kStrip - 1][L + s - (kStrip - 1) + 1] = v[kStrip - 1];  // the next strip's prev row
        for (int r = 0; r < kStrip; ++r) {
          v2[r] = v1[r];
          v1[r] = v[r];
        }
      }
      // the other rows only ever need their last two values again (the tail sweep reads them)
      for (int r = 0; r + 1 < kStrip; ++r) {
        rows[r][L + hot_end - 1 - r + 1] = v1[r];
        rows[r][L + hot_end - 2 - r + 1] = v2[r];
      }
    }
    for (int s = hot_end; s < last; ++s)
      for (int r = std::max(0, s - span + 1); r <= std::min(R - 1, s); ++r) cell(r, L + s - r);
    std::swap(prev, rows[R - 1]);
    prev_hi = H;
  }
  return prev[M];
}

void CheckPair(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b) {
  if (a.rows() == 0 || b.rows() == 0) throw InputError("DTW: a sequence has no sample");
  if (a.cols() != b.cols())
    throw InputError("DTW: the sequences have " + std::to_string(a.cols()) + " and " + std::to_string(b.cols()) +
                     " channels");
  if (a.cols() == 0) throw InputError("DTW: the sequences have no channel");
  if (!a.allFinite() || !b.allFinite()) throw InputError("DTW: a sample is NaN or infinite");
}

}  // namespace

DtwResult Dtw(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
              const DtwOptions& options) {
  CheckPair(a, b);
  const int N = static_cast<int>(a.rows());
  const int M = static_cast<int>(b.rows());
  const BandWindows w = MakeWindows(N, M, options.band);
  StepStore store;
  DtwResult result;
  result.cost = Accumulate<true>(a, b, w, &store);
  // walk back from the last cell along the stored steps
  result.path.reserve(static_cast<size_t>(N) + M);
  int i = N - 1;
  int j = M - 1;
  for (;;) {
    result.path.push_back({i, j});
    if (i == 0 && j == 0) break;
    const Step s = i == 0 ? kStepB : j == 0 ? kStepA : store.At(i, j);
    if (s == kDiagonal) {
      --i;
      --j;
    } else if (s == kStepA) {
      --i;
    } else {
      --j;
    }
  }
  std::reverse(result.path.begin(), result.path.end());
  return result;
}

double DtwCost(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
               const DtwOptions& options) {
  CheckPair(a, b);
  const BandWindows w = MakeWindows(static_cast<int>(a.rows()), static_cast<int>(b.rows()), options.band);
  return Accumulate<false>(a, b, w, nullptr);
}

namespace {

// the channels that define the cost, as a matrix per demo
std::vector<Eigen::MatrixXd> CostChannels(const DemoSet& demos, const AlignOptions& options) {
  std::vector<Eigen::MatrixXd> out;
  out.reserve(demos.demos.size());
  for (const Demonstration& d : demos.demos) {
    if (options.cost_channels.empty()) {
      out.push_back(d.values);
      continue;
    }
    Eigen::MatrixXd m(d.samples(), static_cast<Eigen::Index>(options.cost_channels.size()));
    for (size_t c = 0; c < options.cost_channels.size(); ++c) m.col(c) = d.values.col(options.cost_channels[c]);
    out.push_back(std::move(m));
  }
  return out;
}

void CheckAlignInput(const DemoSet& demos, const AlignOptions& options) {
  if (demos.demos.empty()) throw InputError("align: the demonstration set is empty");
  for (int c : options.cost_channels)
    if (c < 0 || c >= demos.channel_count())
      throw InputError("align: cost channel " + std::to_string(c) + " does not exist (the set has " +
                       std::to_string(demos.channel_count()) + " channels)");
  for (int m = 0; m < demos.demo_count(); ++m)
    if (demos.demos[m].samples() == 0) throw InputError("align: demo " + std::to_string(m) + " has no sample");
  if (options.reference >= demos.demo_count())
    throw InputError("align: reference demo " + std::to_string(options.reference) + " does not exist (the set has " +
                     std::to_string(demos.demo_count()) + " demos)");
}

int Medoid(const std::vector<Eigen::MatrixXd>& seq, const DtwOptions& dtw, std::vector<double>* totals) {
  const int M = static_cast<int>(seq.size());
  std::vector<double> total(M, 0.0);
  for (int p = 0; p < M; ++p)
    for (int q = p + 1; q < M; ++q) {
      const double c = DtwCost(seq[p], seq[q], dtw);
      total[p] += c;
      total[q] += c;
    }
  const int best = static_cast<int>(std::min_element(total.begin(), total.end()) - total.begin());
  if (totals != nullptr) *totals = std::move(total);
  return best;
}

}  // namespace

int MedoidDemo(const DemoSet& demos, const AlignOptions& options, std::vector<double>* total_costs) {
  CheckAlignInput(demos, options);
  return Medoid(CostChannels(demos, options), options.dtw, total_costs);
}

Alignment AlignDemos(const DemoSet& demos, const AlignOptions& options) {
  CheckAlignInput(demos, options);
  const std::vector<Eigen::MatrixXd> seq = CostChannels(demos, options);
  Alignment out;
  out.reference = options.reference >= 0 ? options.reference : Medoid(seq, options.dtw, &out.total_costs);
  const Demonstration& ref = demos.demos[out.reference];
  const int T = ref.samples();
  out.aligned.input_name = demos.input_name;
  out.aligned.channels = demos.channels;
  out.aligned.demos.resize(demos.demos.size());
  out.costs.assign(demos.demos.size(), 0.0);
  for (int m = 0; m < demos.demo_count(); ++m) {
    Demonstration& aligned = out.aligned.demos[m];
    aligned.input = ref.input;
    if (m == out.reference) {
      aligned.values = ref.values;
      continue;
    }
    const DtwResult r = Dtw(seq[m], seq[out.reference], options.dtw);
    out.costs[m] = r.cost;
    // average the demo's samples that the path maps onto each reference sample
    aligned.values = Eigen::MatrixXd::Zero(T, demos.channel_count());
    Eigen::VectorXd count = Eigen::VectorXd::Zero(T);
    for (const WarpPoint& p : r.path) {
      aligned.values.row(p.b) += demos.demos[m].values.row(p.a);
      count(p.b) += 1.0;
    }
    aligned.values.array().colwise() /= count.array();
  }
  return out;
}

}  // namespace hst::core
