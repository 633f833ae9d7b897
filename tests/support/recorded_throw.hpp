#pragma once
// One throw of a fresh lockstep catch loop (runtime::CatchLoop, elastic plant) recorded by the
// flight recorder into a temporary folder and read back — a real throw log, as
// `dartcatch-cli simulate --log` writes it. For the motion re-run tests and benchmarks.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "io/log/throw_log.hpp"
#include "runtime/catch_loop.hpp"

namespace dartcatch::test {

/// Runs `run(loop)` on a fresh loop under the shipped configuration with `overrides`
/// (`<file>.<key>=<value>`, config::apply_override), recorded, and reads back its throw files
/// in the order of their names. Throws std::runtime_error if the recorder does not finish or
/// wrote other than `throws` files.
template <class Run>
std::vector<io::ThrowLog> record_catch_loop(int throws, const std::vector<std::string>& overrides,
                                            Run run) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() /
      ("dartcatch_recorded_throw_" + std::to_string(::getpid()) + "_" +
       std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
  fs::create_directories(dir);
  config::LoadedConfig loaded = config::load_config_with_texts();
  for (const std::string& o : overrides) config::apply_override(loaded.texts, o);
  loaded.config = config::load_config_from_texts(loaded.texts);
  io::RecorderParams rp = loaded.config.recorder;
  rp.folder = dir.string();
  rp.fsync = false;
  {
    io::FlightRecorder recorder(rp, {loaded.texts, ""});
    runtime::CatchLoop loop(loaded.config, {});
    loop.set_recorder(&recorder);
    run(loop);
    if (!recorder.wait_idle(60.0)) throw std::runtime_error("the flight recorder did not finish");
  }
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".h5") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<io::ThrowLog> logs;
  for (const fs::path& f : files) logs.push_back(io::read_throw_log(f));
  fs::remove_all(dir);
  if (logs.size() != static_cast<std::size_t>(throws)) {
    throw std::runtime_error("the recorder wrote " + std::to_string(logs.size()) +
                             " throw files, not " + std::to_string(throws));
  }
  return logs;
}

/// Throw #1 at `target` with `seed`.
inline io::ThrowLog record_catch_loop_throw(const model::TargetArea& target, std::uint64_t seed,
                                            const std::vector<std::string>& overrides = {}) {
  return record_catch_loop(1, overrides,
                           [&](runtime::CatchLoop& loop) { (void)loop.run_throw(target, seed, 1); })
      .front();
}

/// A turn of one dart per seed (CatchLoop::run_turn), throws #1 ….
inline std::vector<io::ThrowLog> record_catch_loop_turn(const model::TargetArea& target,
                                                        const std::vector<std::uint64_t>& seeds) {
  return record_catch_loop(static_cast<int>(seeds.size()), {}, [&](runtime::CatchLoop& loop) {
    (void)loop.run_turn(target, seeds, 1);
  });
}

}  // namespace dartcatch::test
