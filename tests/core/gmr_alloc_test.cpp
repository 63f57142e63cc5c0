// A GMR query must not touch the heap (it runs inside the 1 kHz servo loop). Eigen allocates with
// malloc, not operator new, so this file counts malloc itself: in a plain build by replacing
// glibc's malloc family (forwarding to __libc_*), under a sanitizer through the sanitizer's
// allocation hooks (the sanitizer owns malloc there). Counting is on only inside a test body.
#include "core/gmr.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
void Count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HST_COUNT_WITH_SANITIZER_HOOKS 1
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void MallocHook(const volatile void*, std::size_t) { Count(); }
void FreeHook(const volatile void*) {}
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);
void* malloc(std::size_t size) noexcept {
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  Count();
  return __libc_realloc(p, size);
}
void free(void* p) noexcept { __libc_free(p); }
}
#endif

namespace hst::core {
namespace {

class AllocationCounter {
 public:
  AllocationCounter() {
#ifdef HST_COUNT_WITH_SANITIZER_HOOKS
    static const bool installed = __sanitizer_install_malloc_and_free_hooks(MallocHook, FreeHook) > 0;
    EXPECT_TRUE(installed);
#endif
    allocations = 0;
    counting = true;
  }
  ~AllocationCounter() { counting = false; }
  long count() const { return allocations.load(); }
};

GaussianMixture SevenComponents4D() {
  GaussianMixture g;
  const int K = 7;
  g.weights = Eigen::VectorXd::Constant(K, 1.0 / K);
  g.means.resize(K, 4);
  for (int k = 0; k < K; ++k) {
    g.means.row(k) << (k + 0.5) / K, std::sin(k), std::cos(k), 0.1 * k;
    Eigen::Matrix4d A = Eigen::Matrix4d::Identity() * 0.01;
    A(1, 0) = A(0, 1) = 0.002 * (k % 3);
    A(2, 1) = A(1, 2) = -0.001;
    g.covariances.push_back(A);
  }
  return g;
}

TEST(GmrAllocation, TheCounterSeesEigenAllocations) {
  // a positive control: building a query object allocates its scratch
  AllocationCounter counter;
  GmrQuery q{GaussianMixtureRegression(SevenComponents4D())};
  EXPECT_GT(counter.count(), 0);
}

TEST(GmrAllocation, QueriesDoNotAllocate) {
  GmrQuery q{GaussianMixtureRegression(SevenComponents4D())};
  Eigen::VectorXd x(1), mean(3), h = Eigen::VectorXd::Constant(7, 1.0 / 7), log_density(7);
  Eigen::MatrixXd cov(3, 3);
  Eigen::Matrix3d fixed_cov;  // a fixed-size target through Eigen::Ref works as well
  long used = 0;
  {
    AllocationCounter counter;
    for (int i = 0; i < 1000; ++i) {
      x(0) = -0.5 + 2.0 * i / 1000.0;
      q.Query(x, mean, cov);
      q.Query(x, mean, fixed_cov);
      q.QueryMean(x, mean);
      q.InputLogDensities(x, log_density);
      q.QueryWithWeights(x, h, mean, cov);
    }
    used = counter.count();
  }
  EXPECT_EQ(used, 0);
  EXPECT_TRUE(mean.allFinite());
}

}  // namespace
}  // namespace hst::core
