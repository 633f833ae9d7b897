// Real-time bootstrap (engine/runtime/rt/bootstrap.hpp): every requested item is reported as
// granted or refused with a reason, and what is reported as granted is what the thread got.
// Run on fresh threads so the test process keeps its normal scheduling.

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <string>
#include <thread>

#include "runtime/rt/bootstrap.hpp"

namespace dartcatch::runtime {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

/// Runs `f` on a new thread and joins it.
template <class F>
void on_thread(F&& f) {
  std::thread t(std::forward<F>(f));
  t.join();
}

void expect_consistent(const RtGrant& g, const char* what) {
  if (!g.requested) {
    EXPECT_FALSE(g.granted) << what;
    EXPECT_TRUE(g.error.empty()) << what;
    EXPECT_EQ(g.describe(), "not requested");
  } else if (g.granted) {
    EXPECT_TRUE(g.error.empty()) << what << ": " << g.error;
    EXPECT_EQ(g.describe(), "granted");
  } else {
    EXPECT_FALSE(g.error.empty()) << what << ": a refusal must say why";
    EXPECT_EQ(g.describe(), "refused: " + g.error);
  }
}

TEST(RtBootstrap, NothingRequestedNothingDone) {
  on_thread([] {
    const RtReport r = apply_rt_request(RtRequest{});
    EXPECT_TRUE(r.all_granted());
    for (const RtGrant* g : {&r.memory_lock, &r.fifo, &r.affinity, &r.timer_slack, &r.name,
                             &r.stack_prefault, &r.heap_prefault}) {
      EXPECT_FALSE(g->requested);
      expect_consistent(*g, "empty request");
    }
    EXPECT_NE(r.summary().find("not requested"), std::string::npos) << r.summary();
  });
}

TEST(RtBootstrap, ThreadNameIsSetOrRefusedWhenTooLong) {
  on_thread([] {
    RtRequest q;
    q.thread_name = "dc-bootstrap";
    const RtReport r = apply_rt_request(q);
    EXPECT_TRUE(r.name.granted) << r.summary();
    char name[32] = {};
    ASSERT_EQ(pthread_getname_np(pthread_self(), name, sizeof(name)), 0);
    EXPECT_STREQ(name, "dc-bootstrap");
    EXPECT_EQ(r.summary().rfind("dc-bootstrap: ", 0), 0u) << r.summary();

    q.thread_name = "a-name-longer-than-15";
    const RtReport bad = apply_rt_request(q);
    EXPECT_TRUE(bad.name.requested);
    EXPECT_FALSE(bad.name.granted);
    expect_consistent(bad.name, "long name");
    EXPECT_NE(bad.name.error.find("15 characters"), std::string::npos) << bad.name.error;
    EXPECT_FALSE(bad.all_granted());
  });
}

TEST(RtBootstrap, AffinityMatchesTheReport) {
  on_thread([] {
    cpu_set_t allowed;
    ASSERT_EQ(sched_getaffinity(0, sizeof(allowed), &allowed), 0);
    int cpu = 0;
    while (cpu < CPU_SETSIZE && !CPU_ISSET(static_cast<std::size_t>(cpu), &allowed)) ++cpu;
    RtRequest q;
    q.cpu = cpu;
    const RtReport r = apply_rt_request(q);
    EXPECT_TRUE(r.affinity.granted) << r.summary();
    cpu_set_t now;
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(now), &now), 0);
    EXPECT_EQ(CPU_COUNT(&now), 1);
    EXPECT_TRUE(CPU_ISSET(static_cast<std::size_t>(cpu), &now));

    q.cpu = 100'000;  // no such CPU
    const RtReport bad = apply_rt_request(q);
    EXPECT_FALSE(bad.affinity.granted);
    expect_consistent(bad.affinity, "cpu 100000");
  });
}

TEST(RtBootstrap, TimerSlackIsSet) {
  on_thread([] {
    RtRequest q;
    q.timer_slack_ns = 1;
    const RtReport r = apply_rt_request(q);
    EXPECT_TRUE(r.timer_slack.granted) << r.summary();
    EXPECT_EQ(prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0), 1);
  });
}

TEST(RtBootstrap, FifoIsGrantedOrRefusedWithTheReason) {
  on_thread([] {
    RtRequest q;
    q.fifo_priority = 1;
    const RtReport r = apply_rt_request(q);
    expect_consistent(r.fifo, "SCHED_FIFO 1");
    int policy = -1;
    sched_param sp{};
    ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &sp), 0);
    if (r.fifo.granted) {
      EXPECT_EQ(policy, SCHED_FIFO);
      EXPECT_EQ(sp.sched_priority, 1);
    } else {
      EXPECT_NE(policy, SCHED_FIFO) << "refused, yet the thread is SCHED_FIFO";
    }
    std::printf("this machine: %s\n", r.summary().c_str());

    q.fifo_priority = 200;
    const RtReport bad = apply_rt_request(q);
    EXPECT_FALSE(bad.fifo.granted);
    EXPECT_NE(bad.fifo.error.find("outside"), std::string::npos) << bad.fifo.error;
  });
}

TEST(RtBootstrap, MemoryLockIsGrantedOrRefusedWithTheReason) {
  on_thread([] {
    RtRequest q;
    q.lock_memory = true;
    const RtReport r = apply_rt_request(q);
    expect_consistent(r.memory_lock, "mlockall");
    if (kSanitized) {
      EXPECT_FALSE(r.memory_lock.granted) << "must not lock a sanitizer's shadow memory";
      EXPECT_NE(r.memory_lock.error.find("sanitizer"), std::string::npos);
    }
    std::printf("mlockall: %s\n", r.memory_lock.describe().c_str());
    if (r.memory_lock.granted) munlockall();  // leave the test process as it was
  });
}

TEST(RtBootstrap, StackAndHeapPrefault) {
  on_thread([] {
    RtRequest q;
    q.prefault_stack_bytes = 256 * 1024;
    q.prefault_heap_bytes = 1024 * 1024;
    const RtReport r = apply_rt_request(q);
    EXPECT_TRUE(r.stack_prefault.granted) << r.summary();
    EXPECT_TRUE(r.heap_prefault.granted) << r.summary();
    EXPECT_TRUE(r.all_granted()) << r.summary();

    RtRequest too_much;
    too_much.prefault_stack_bytes = std::size_t{1} << 34;  // 16 GiB: beyond any thread stack
    const RtReport bad = apply_rt_request(too_much);
    EXPECT_FALSE(bad.stack_prefault.granted);
    expect_consistent(bad.stack_prefault, "16 GiB stack");
  });
  EXPECT_TRUE(prefault_stack(0));
  EXPECT_TRUE(prefault_heap(0));
}

}  // namespace
}  // namespace dartcatch::runtime
