// One pass of a Gaussian mixture over data: the shared inner loop of EM, scoring and
// responsibilities. For every point it computes the component log-densities by a batched
// triangular solve with each covariance's Cholesky factor, combines them by log-sum-exp, and
// optionally writes per-point log-likelihoods and responsibilities and accumulates the
// responsibility-weighted moments the M-step needs.
//
// Internal to core (em.cpp drives it); plain pointers only, so the same loop can be compiled once
// per instruction set (mixture_pass_<isa>.cpp) and picked at run time without mixing inline code
// of different instruction sets in one program.
#pragma once

#include <cstddef>

namespace hst::core {

// points per tile: the tile's buffers stay in the L1 cache
inline constexpr int kMixturePassTile = 256;
// widest vector the pass uses (doubles); padded point counts are multiples of it
inline constexpr int kMixturePassMaxLanes = 8;

// clang-format off
struct MixturePassInput {
  int dim = 0;                        // D
  int components = 0;                 // K
  int points = 0;                     // padded point count, a multiple of kMixturePassMaxLanes
  const double* data = nullptr;       // tiled: channel i of point n at MixturePassOffset(D, n, i)
  const double* mask = nullptr;       // 1 for a real point, 0 for padding                 (points)
  const double* log_const = nullptr;  // log w_k - (D log 2pi + log|Sigma_k|)/2             (K)
  const double* means = nullptr;      // mu_k, row-major                                     (K x D)
  const double* lower = nullptr;      // Cholesky factors L_k, row-major, lower triangle     (K x D x D)
  const double* inv_diag = nullptr;   // 1 / L_k(i,i)                                        (K x D)
  // centre of the moment sums (usually the current means); null: no moments
  const double* shifts = nullptr;     //                                                     (K x D)
};

struct MixturePassOutput {
  double loglik = 0.0;                // sum over real points of log sum_k w_k N(x | k)
  double* point_loglik = nullptr;     // optional, per point                                (points)
  double* resp = nullptr;             // optional, responsibilities, row k contiguous        (K x points)
  // filled when input.shifts is set; s = x - shift_k
  double* resp_sum = nullptr;         // sum_n r_nk                                          (K)
  double* first = nullptr;            // sum_n r_nk s, row-major                             (K x D)
  double* second = nullptr;           // sum_n r_nk s s^T, row-major, full symmetric         (K x D x D)
  double* scratch = nullptr;          // MixturePassScratchSize(D, K) doubles, 64-byte aligned
};
// clang-format on

// where the pass reads channel i of point n: tiles of kMixturePassTile points, channel-major
// inside a tile; the buffer holds MixturePassOffset(D, points rounded up to a tile, 0) doubles
constexpr std::size_t MixturePassOffset(int dim, int point, int channel) {
  const std::size_t tile = static_cast<std::size_t>(point / kMixturePassTile);
  return (tile * dim + channel) * kMixturePassTile + point % kMixturePassTile;
}

using MixturePassFn = void (*)(const MixturePassInput&, MixturePassOutput&);

// doubles of scratch one pass needs (the same for every instruction set)
std::size_t MixturePassScratchSize(int dim, int components);

// instruction sets the pass is compiled for, widest last
enum class MixturePassIsa { kBaseline, kAvx2, kAvx512 };

// the pass for one instruction set; null when this build or this CPU lacks it
MixturePassFn MixturePassFor(MixturePassIsa isa);
// the widest pass this CPU runs (chosen once); HST_ISA=baseline|avx2|avx512 narrows it
MixturePassFn BestMixturePass();
MixturePassIsa BestMixturePassIsa();
const char* MixturePassIsaName(MixturePassIsa isa);

}  // namespace hst::core
