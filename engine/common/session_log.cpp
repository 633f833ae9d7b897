#include "common/session_log.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_sinks.h>

#include <memory>
#include <stdexcept>
#include <vector>

namespace dartcatch {

spdlog::level::level_enum parse_log_level(std::string_view text) {
  std::string allowed;
  for (std::string_view l : kLogLevels) {
    if (text == l) return spdlog::level::from_str(std::string(l));
    allowed += (allowed.empty() ? "" : ", ") + std::string(l);
  }
  throw std::invalid_argument("log level '" + std::string(text) + "' is none of " + allowed);
}

std::filesystem::path start_session_log(const std::string& program,
                                        const std::filesystem::path& folder,
                                        spdlog::level::level_enum console_level) {
  // The console keeps the programs' "PROGRAM: message" lines; the file adds time and level.
  auto console = std::make_shared<spdlog::sinks::stderr_sink_mt>();
  console->set_level(console_level);
  console->set_pattern("%n: %v");
  std::vector<spdlog::sink_ptr> sinks{console};
  std::filesystem::path file;
  if (!folder.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    file = folder / "session.log";
    try {
      auto f = std::make_shared<spdlog::sinks::basic_file_sink_mt>(file.string(), false);
      f->set_level(spdlog::level::debug);
      f->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%l] %v");
      sinks.push_back(std::move(f));
    } catch (const spdlog::spdlog_ex& e) {
      throw std::runtime_error("cannot open the session log " + file.string() + ": " + e.what());
    }
  }
  auto logger = std::make_shared<spdlog::logger>(program, sinks.begin(), sinks.end());
  logger->set_level(std::min(console_level, spdlog::level::debug));
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(std::move(logger));
  return file;
}

}  // namespace dartcatch
