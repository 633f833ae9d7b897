// SPSC ring (engine/runtime/rt/spsc_ring.hpp): FIFO order, bounded capacity with counted drops,
// a rapidcheck property against std::deque, and a producer/consumer stress run (tsan preset).

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <memory>
#include <thread>
#include <vector>

#include "rt_test_util.hpp"
#include "runtime/rt/spsc_ring.hpp"

namespace dartcatch::runtime {
namespace {

struct Sample {
  std::uint64_t id = 0;
  double check = 0.0;  // = 0.5·id: a torn element would not match
};

TEST(RtRing, FifoAndDropsWhenFull) {
  SpscRing<int, 8> ring;
  EXPECT_TRUE(ring.empty());
  for (int i = 0; i < 8; ++i) ASSERT_TRUE(ring.push(i)) << i;
  EXPECT_EQ(ring.size(), 8u);
  EXPECT_FALSE(ring.push(100)) << "full: push fails and never blocks";
  EXPECT_FALSE(ring.push(101));
  EXPECT_EQ(ring.drops(), 2u);
  EXPECT_EQ(ring.pushed(), 8u);
  int v = -1;
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(ring.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(ring.pop(v));
  EXPECT_TRUE(ring.push(9)) << "space again after popping";
  EXPECT_EQ(ring.drops(), 2u);
}

TEST(RtRing, DrainIsBoundedAndInOrder) {
  SpscRing<int, 16> ring;
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(ring.push(i));
  std::vector<int> got;
  EXPECT_EQ(ring.drain([&](const int& x) { got.push_back(x); }, 4), 4u);
  EXPECT_EQ(ring.drain([&](const int& x) { got.push_back(x); }), 6u);
  EXPECT_EQ(ring.drain([&](const int& x) { got.push_back(x); }), 0u);
  ASSERT_EQ(got.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(got[static_cast<std::size_t>(i)], i);
}

// Any sequence of pushes and pops behaves like a deque capped at N, drops counted.
RC_GTEST_PROP(RtRing, BehavesLikeABoundedDeque, (const std::vector<std::uint8_t>& ops)) {
  SpscRing<std::uint32_t, 4> ring;
  std::deque<std::uint32_t> model;
  std::uint64_t drops = 0;
  std::uint32_t next = 0;
  for (const std::uint8_t op : ops) {
    if (op % 3 != 0) {  // push twice as often as pop: reaches "full"
      const bool ok = ring.push(next);
      if (model.size() < 4) {
        RC_ASSERT(ok);
        model.push_back(next);
      } else {
        RC_ASSERT(!ok);
        ++drops;
      }
      ++next;
    } else {
      std::uint32_t v = 0;
      const bool ok = ring.pop(v);
      RC_ASSERT(ok == !model.empty());
      if (ok) {
        RC_ASSERT(v == model.front());
        model.pop_front();
      }
    }
    RC_ASSERT(ring.size() == model.size());
    RC_ASSERT(ring.drops() == drops);
  }
}

// Lossless mode: the producer retries when full; the consumer must get 0..n−1 exactly, in order.
TEST(RtRing, ConcurrentProducerConsumerLosesNothingWhenRetrying) {
  const std::uint64_t n = test::iterations(1'000'000);
  auto ring = std::make_unique<SpscRing<Sample, 1024>>();
  std::thread producer([&] {
    for (std::uint64_t id = 0; id < n; ++id) {
      const Sample s{id, 0.5 * static_cast<double>(id)};
      while (!ring->push(s)) std::this_thread::yield();
    }
  });
  std::uint64_t expected = 0, errors = 0;
  Sample s;
  while (expected < n) {
    if (!ring->pop(s)) {
      std::this_thread::yield();
      continue;
    }
    if (s.id != expected || s.check != 0.5 * static_cast<double>(s.id)) ++errors;
    expected = s.id + 1;
  }
  producer.join();
  EXPECT_EQ(errors, 0u);
  EXPECT_EQ(expected, n);
  EXPECT_TRUE(ring->empty());
  EXPECT_EQ(ring->pushed(), n);
  std::printf("ring stress (retrying): %llu elements, %llu failed pushes\n",
              static_cast<unsigned long long>(n), static_cast<unsigned long long>(ring->drops()));
}

// Real-time mode: the producer never retries. What arrives is in order and complete, and
// arrived + dropped == pushed attempts.
TEST(RtRing, ConcurrentProducerNeverBlocksAndCountsDrops) {
  const std::uint64_t n = test::iterations(1'000'000);
  auto ring = std::make_unique<SpscRing<Sample, 64>>();
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (std::uint64_t id = 0; id < n; ++id) {
      (void)ring->push(Sample{id, 0.5 * static_cast<double>(id)});
      if (id % 32 == 31) std::this_thread::yield();  // pace it a little: give the consumer a go
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t received = 0, errors = 0;
  std::int64_t last = -1;
  const auto take = [&](const Sample& s) {
    ++received;
    if (static_cast<std::int64_t>(s.id) <= last || s.check != 0.5 * static_cast<double>(s.id)) {
      ++errors;
    }
    last = static_cast<std::int64_t>(s.id);
  };
  while (!done.load(std::memory_order_acquire)) ring->drain(take);
  ring->drain(take);
  producer.join();
  EXPECT_EQ(errors, 0u);
  EXPECT_EQ(received + ring->drops(), n);
  EXPECT_EQ(ring->pushed(), received);
  std::printf("ring stress (dropping): %llu pushed, %llu received, %llu dropped\n",
              static_cast<unsigned long long>(n), static_cast<unsigned long long>(received),
              static_cast<unsigned long long>(ring->drops()));
}

}  // namespace
}  // namespace dartcatch::runtime
