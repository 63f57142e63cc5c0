// The lock-free exchanges under real concurrency: nothing lost, reordered or torn.
#include <gtest/gtest.h>

#include <cstdint>
#include <thread>

#include "devices/latest_value.h"
#include "devices/spsc_ring.h"

namespace hst::dev {
namespace {

struct Payload {
  std::uint64_t a = 0, b = 0, c = 0;  // always equal when written: a torn copy shows
};

TEST(SpscRingThreads, DeliversEveryItemInOrder) {
  SpscRing<Payload> ring(256);
  constexpr std::uint64_t kItems = 100000;
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kItems;) {
      if (ring.Push(Payload{i, i, i})) ++i;
    }
  });
  std::uint64_t expected = 1;
  Payload item;
  while (expected <= kItems) {
    if (ring.Pop(&item)) {
      ASSERT_EQ(item.a, expected);
      ASSERT_EQ(item.b, expected);
      ASSERT_EQ(item.c, expected);
      ++expected;
    }
  }
  producer.join();
  EXPECT_FALSE(ring.Pop(&item));
}

TEST(LatestValueThreads, AlwaysTheNewestCompleteValue) {
  LatestValue<Payload> latest;
  constexpr std::uint64_t kValues = 200000;
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kValues; ++i) {
      Payload& slot = latest.back();
      slot.a = i;
      slot.b = i;
      slot.c = i;
      latest.Publish();
    }
  });
  std::uint64_t last = 0;
  Payload value;
  while (last < kValues) {
    if (latest.Take(&value)) {
      ASSERT_EQ(value.a, value.b);
      ASSERT_EQ(value.b, value.c);
      ASSERT_GT(value.a, last);  // never an older value than one already seen
      last = value.a;
    }
  }
  producer.join();
  EXPECT_FALSE(latest.Take(&value));
}

}  // namespace
}  // namespace hst::dev
