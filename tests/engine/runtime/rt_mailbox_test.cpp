// Latest-value mailbox (engine/runtime/rt/mailbox.hpp): semantics, and a writer/reader stress
// run whose every fetched value must be complete (all fields from the same write) and newer than
// the one before. Run under ThreadSanitizer by the tsan preset.

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <thread>

#include "rt_test_util.hpp"
#include "runtime/rt/mailbox.hpp"

namespace dartcatch::runtime {
namespace {

struct Payload {
  std::uint64_t id = 0;
  std::array<double, 13> values{};  // 13·8 bytes: a torn copy would mix ids
};

Payload make(std::uint64_t id) {
  Payload p;
  p.id = id;
  for (std::size_t i = 0; i < p.values.size(); ++i) p.values[i] = static_cast<double>(id * 31 + i);
  return p;
}

bool complete(const Payload& p) {
  for (std::size_t i = 0; i < p.values.size(); ++i) {
    if (p.values[i] != static_cast<double>(p.id * 31 + i)) return false;
  }
  return true;
}

TEST(RtMailbox, EmptyUntilTheFirstWrite) {
  Mailbox<Payload> box(make(7));
  EXPECT_FALSE(box.fetch());
  EXPECT_EQ(box.sequence(), 0u);
  EXPECT_EQ(box.value().id, 7u);  // the initial value
  Payload out = make(99);
  std::uint64_t seq = 42;
  EXPECT_FALSE(box.read(out, seq));
  EXPECT_EQ(out.id, 99u) << "read() must leave `out` alone while nothing was written";
  EXPECT_EQ(seq, 42u);
}

TEST(RtMailbox, ReaderGetsTheLatestValueOnce) {
  Mailbox<Payload> box;
  box.write(make(1));
  EXPECT_EQ(box.writes(), 1u);
  ASSERT_TRUE(box.fetch());
  EXPECT_EQ(box.value().id, 1u);
  EXPECT_EQ(box.sequence(), 1u);
  EXPECT_FALSE(box.fetch()) << "no new value: fetch() is false, value() stays";
  EXPECT_EQ(box.value().id, 1u);

  for (std::uint64_t id = 2; id <= 5; ++id) box.write(make(id));
  Payload out;
  std::uint64_t seq = 0;
  ASSERT_TRUE(box.read(out, seq));
  EXPECT_EQ(out.id, 5u) << "older unread values are overwritten";
  EXPECT_EQ(seq, 5u) << "the sequence jump (1 → 5) counts the values never seen";
  EXPECT_TRUE(complete(out));
}

TEST(RtMailbox, InPlaceWriteAndCommit) {
  Mailbox<Payload> box;
  for (std::uint64_t id = 1; id <= 10; ++id) {
    Payload& slot = box.begin_write();
    slot = make(id);
    box.commit();
    ASSERT_TRUE(box.fetch());
    ASSERT_EQ(box.value().id, id);
    ASSERT_EQ(box.sequence(), id);
  }
}

// One writer publishes ids 1..N as fast as it can; the reader polls. Every fetched value must be
// complete, ids strictly increasing, sequence == id, and the last write must arrive.
TEST(RtMailbox, ConcurrentWriterAndReaderSeeOnlyCompleteNewerValues) {
  const std::uint64_t n = test::iterations(400'000);
  Mailbox<Payload> box;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t id = 1; id <= n; ++id) {
      box.write(make(id));
      if (id % 16 == 0) std::this_thread::yield();  // interleave with the reader
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t last = 0, fetched = 0, torn = 0, backwards = 0;
  const auto check = [&] {
    const Payload& p = box.value();
    ++fetched;
    if (!complete(p)) ++torn;
    if (p.id <= last || box.sequence() != p.id) ++backwards;
    last = p.id;
  };
  while (!done.load(std::memory_order_acquire)) {
    if (box.fetch()) check();
  }
  if (box.fetch()) check();  // the writer has finished: its last value is there
  writer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(box.value().id, n) << "the reader must end with the newest value";
  EXPECT_GT(fetched, 0u);
  std::printf("mailbox stress: %llu writes, %llu fetched by the reader\n",
              static_cast<unsigned long long>(n), static_cast<unsigned long long>(fetched));
}

}  // namespace
}  // namespace dartcatch::runtime
