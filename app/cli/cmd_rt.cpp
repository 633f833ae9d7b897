// `dartcatch-cli rt-latency [--seconds S] [--rate HZ] [--fifo P] [--cpu N] [--no-mlock]
//  [--timer-slack NS] [--work-us W] [--policy skip|catch_up] [--compare] [--json -]`: latency
//  harness of the
// real-time executor (docs/runtime.md, docs/benchmarks.md "Real-time executor"). Runs a
// synthetic cycle (busy for W µs, default 2) on a PeriodicThread at the control rate and prints
// wake latency (actual start − deadline) and cycle time (p50/p99/p99.9/max), overruns per minute
// and what the bootstrap got. --compare runs twice: first with the kernel's defaults (normal
// scheduling, no memory locking, no affinity, default timer slack), then as requested.

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.hpp"
#include "cli/json_output.hpp"
#include "common/clock.hpp"
#include "config/config.hpp"
#include "runtime/rt/executor.hpp"

namespace dartcatch::cli {
namespace {

struct LatencyOptions {
  double seconds = 10.0;
  double rate = 0.0;  ///< [Hz]; 0 = controller.yaml's rate
  int fifo = -1;      ///< SCHED_FIFO priority; −1 = realtime.yaml's control.fifo_priority
  int cpu = -2;       ///< −2 = realtime.yaml's control.cpu
  bool no_mlock = false;
  long timer_slack = -1;  ///< [ns]; −1 = realtime.yaml's control.timer_slack, 0 = kernel default
  double work_us = 2.0;   ///< synthetic cycle work [µs]
  std::string policy;     ///< "" = realtime.yaml's overrun_policy
  bool compare = false;
  std::string json;
};

struct RunResult {
  std::string label;
  runtime::RtReport report;
  runtime::PeriodicStats stats;
  runtime::HistogramSnapshot wake;
  runtime::HistogramSnapshot cycle;
  double seconds = 0.0;  ///< measured wall time [s]
};

[[noreturn]] void fail(const std::string& message) {
  std::cerr << "rt-latency: " << message << "\n";
  throw CLI::RuntimeError(2);
}

std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return f ? a + " " + b + " " + c : std::string("unknown");
}

RunResult run_once(const std::string& label, const runtime::PeriodicThreadParams& params,
                   double seconds, std::int64_t work_ns) {
  auto thread = std::make_unique<runtime::PeriodicThread>(params);
  thread->start([work_ns](const runtime::CycleTiming& t) {
    // The synthetic cycle: busy until wake + work (a control cycle computes, it does not sleep).
    const std::int64_t until = t.wake_ns + work_ns;
    while (monotonic_ns() < until) {
    }
  });
  const std::int64_t t0 = monotonic_ns();
  std::this_thread::sleep_for(std::chrono::nanoseconds(static_cast<std::int64_t>(seconds * 1e9)));
  thread->stop();
  RunResult r;
  r.label = label;
  r.seconds = static_cast<double>(monotonic_ns() - t0) * 1e-9;
  r.report = thread->rt_report();
  r.stats = thread->stats();
  thread->wake_latency().snapshot(r.wake);
  thread->cycle_time().snapshot(r.cycle);
  return r;
}

double us(std::int64_t ns) { return static_cast<double>(ns) * 1e-3; }

double per_minute(const RunResult& r) {
  return r.seconds > 0 ? static_cast<double>(r.stats.overruns) * 60.0 / r.seconds : 0.0;
}

void print_table(const std::vector<RunResult>& runs, double rate, const std::string& policy,
                 const std::string& load) {
  std::cout << "rt-latency: " << rate << " Hz, overrun policy " << policy << ", load average "
            << load << "\n";
  for (const RunResult& r : runs)
    std::cout << "  [" << r.label << "] " << r.report.summary() << "\n";
  std::cout << std::fixed << std::setprecision(1);
  std::cout << std::left << std::setw(10) << "run" << std::right << std::setw(10) << "cycles"
            << std::setw(12) << "wake p50" << std::setw(10) << "p99" << std::setw(10) << "p99.9"
            << std::setw(10) << "max" << std::setw(12) << "cycle p50" << std::setw(10) << "p99"
            << std::setw(10) << "max" << std::setw(11) << "overruns" << std::setw(10) << "/min"
            << std::setw(10) << "skipped" << std::setw(10) << "in a row"
            << "\n";
  // "µ" takes two bytes of the setw width: one more each.
  std::cout << std::left << std::setw(10) << "" << std::right << std::setw(10) << ""
            << std::setw(13) << "[µs]" << std::setw(11) << "[µs]" << std::setw(11) << "[µs]"
            << std::setw(11) << "[µs]" << std::setw(13) << "[µs]" << std::setw(11) << "[µs]"
            << std::setw(11) << "[µs]"
            << "\n";
  for (const RunResult& r : runs) {
    std::cout << std::left << std::setw(10) << r.label << std::right << std::setw(10)
              << r.stats.cycles << std::setw(12) << us(r.wake.p50()) << std::setw(10)
              << us(r.wake.p99()) << std::setw(10) << us(r.wake.p999()) << std::setw(10)
              << us(r.wake.max_ns) << std::setw(12) << us(r.cycle.p50()) << std::setw(10)
              << us(r.cycle.p99()) << std::setw(10) << us(r.cycle.max_ns) << std::setw(11)
              << r.stats.overruns << std::setw(10) << per_minute(r) << std::setw(10)
              << r.stats.skipped_cycles << std::setw(10) << r.stats.max_consecutive_overruns
              << "\n";
  }
}

Json histogram_json(const runtime::HistogramSnapshot& h) {
  return {{"p50", json_number(us(h.p50()))},
          {"p99", json_number(us(h.p99()))},
          {"p999", json_number(us(h.p999()))},
          {"max", json_number(us(h.max_ns))},
          {"mean", json_number(h.mean() * 1e-3)}};
}

void print_json(std::ostream& o, const std::vector<RunResult>& runs, double rate,
                const std::string& policy, double work_us, const std::string& load) {
  Json j;
  j["rate_hz"] = json_number(rate);
  j["overrun_policy"] = policy;
  j["work_us"] = json_number(work_us);
  j["load_average"] = load;
  j["runs"] = Json::array();
  for (const RunResult& r : runs) {
    Json run;
    run["label"] = r.label;
    run["seconds"] = json_number(r.seconds);
    run["cycles"] = r.stats.cycles;
    run["overruns"] = r.stats.overruns;
    run["overruns_per_minute"] = json_number(per_minute(r));
    run["skipped_cycles"] = r.stats.skipped_cycles;
    run["max_consecutive_overruns"] = r.stats.max_consecutive_overruns;
    run["wake_latency_us"] = histogram_json(r.wake);
    run["cycle_time_us"] = histogram_json(r.cycle);
    const runtime::RtReport& b = r.report;
    run["bootstrap"] = {{"mlockall", b.memory_lock.describe()},
                        {"sched_fifo", b.fifo.describe()},
                        {"fifo_priority", b.fifo_priority},
                        {"affinity", b.affinity.describe()},
                        {"cpu", b.cpu},
                        {"timer_slack", b.timer_slack.describe()},
                        {"name", b.name.describe()},
                        {"stack_prefault", b.stack_prefault.describe()}};
    j["runs"].push_back(std::move(run));
  }
  print_json_line(o, j);
}

void run_latency(const LatencyOptions& opt, const GlobalOptions& global) {
  const config::Config config = config::load_config(global.config_dir);
  const runtime::RealtimeParams& rt = config.realtime;
  const double rate = opt.rate > 0 ? opt.rate : 1.0 / config.controller.sample_time;
  if (rate > 100'000) fail("--rate " + std::to_string(rate) + " Hz: at most 100000");
  if (!opt.json.empty() && opt.json != "-") fail("--json takes '-' (stdout)");
  runtime::OverrunPolicy policy = rt.overrun_policy;
  if (opt.policy == "skip") {
    policy = runtime::OverrunPolicy::kSkip;
  } else if (opt.policy == "catch_up") {
    policy = runtime::OverrunPolicy::kCatchUp;
  } else if (!opt.policy.empty()) {
    fail("--policy '" + opt.policy + "': skip or catch_up");
  }

  runtime::PeriodicThreadParams params;
  params.period_ns = static_cast<std::int64_t>(1e9 / rate + 0.5);
  params.policy = policy;
  params.rt =
      rt.control.request("dc-rt-latency", rt.lock_memory && !opt.no_mlock, rt.prefault_heap_bytes);
  if (opt.fifo >= 0) params.rt.fifo_priority = opt.fifo;
  if (opt.cpu >= -1) params.rt.cpu = opt.cpu;
  if (opt.timer_slack >= 0) params.rt.timer_slack_ns = opt.timer_slack;
  const auto work_ns = static_cast<std::int64_t>(opt.work_us * 1e3);
  const std::string load = load_average();

  std::vector<RunResult> runs;
  if (opt.compare) {
    runtime::PeriodicThreadParams plain = params;
    plain.rt.lock_memory = false;
    plain.rt.fifo_priority = 0;
    plain.rt.cpu = -1;
    plain.rt.prefault_heap_bytes = 0;
    plain.rt.timer_slack_ns = 0;
    std::cerr << "rt-latency: " << opt.seconds << " s with normal scheduling ...\n";
    runs.push_back(run_once("normal", plain, opt.seconds, work_ns));
  }
  std::cerr << "rt-latency: " << opt.seconds << " s "
            << (params.rt.fifo_priority > 0
                    ? "with SCHED_FIFO " + std::to_string(params.rt.fifo_priority)
                    : std::string("without SCHED_FIFO"))
            << (params.rt.lock_memory ? ", mlockall" : "") << " ...\n";
  runs.push_back(
      run_once(params.rt.fifo_priority > 0 ? "fifo" : "as-asked", params, opt.seconds, work_ns));

  const std::string policy_name(runtime::to_string(policy));
  if (opt.json == "-") {
    print_json(std::cout, runs, rate, policy_name, opt.work_us, load);
  } else {
    print_table(runs, rate, policy_name, load);
  }
}

}  // namespace

void register_rt_commands(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<LatencyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "rt-latency",
      "Latency harness of the real-time executor: a synthetic cycle at the control rate; wake "
      "latency, cycle time, overruns per minute, and what mlockall/SCHED_FIFO/affinity gave");
  cmd->add_option("--seconds", opt->seconds, "measuring time per run [s]")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  cmd->add_option("--rate", opt->rate, "cycle rate [Hz] (default: controller.yaml rate)")
      ->check(CLI::Range(1.0, 100000.0));
  cmd->add_option("--fifo", opt->fifo,
                  "SCHED_FIFO priority, 0 = normal scheduling (default: realtime.yaml)")
      ->check(CLI::Range(0, 99));
  cmd->add_option("--cpu", opt->cpu, "pin to this CPU, -1 = any (default: realtime.yaml)")
      ->check(CLI::Range(-1, 1023));
  cmd->add_flag("--no-mlock", opt->no_mlock, "do not call mlockall");
  cmd->add_option("--timer-slack", opt->timer_slack,
                  "PR_SET_TIMERSLACK [ns], 0 = kernel default (default: realtime.yaml)")
      ->check(CLI::Range(0L, 1'000'000L));
  cmd->add_option("--work-us", opt->work_us, "busy time of the synthetic cycle [µs]")
      ->check(CLI::Range(0.0, 10000.0))
      ->capture_default_str();
  cmd->add_option("--policy", opt->policy, "overrun policy skip|catch_up (default: realtime.yaml)");
  cmd->add_flag("--compare", opt->compare,
                "run twice: kernel defaults (no SCHED_FIFO, mlockall, affinity or timer slack), "
                "then as asked");
  cmd->add_option("--json", opt->json, "print one JSON object to '-' (stdout)");
  cmd->callback([opt, &global] { run_latency(*opt, global); });
}

}  // namespace dartcatch::cli
