// The h5py snippet of docs/log-format.md reads a log the recorder wrote (skipped without h5py).

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io/log/throw_log.hpp"
#include "log_test_util.hpp"

namespace dartcatch::io {
namespace {

namespace fs = std::filesystem;

std::string python_with_h5py() {
  for (const char* py : {"python3", "/usr/bin/python3"}) {
    const std::string cmd = std::string(py) + " -c 'import h5py' > /dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return py;
  }
  return "";
}

std::string snippet() {
  std::ifstream in(fs::path(DARTCATCH_SOURCE_DIR) / "docs" / "log-format.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::size_t marker = doc.find("<!-- h5py-snippet -->");
  if (marker == std::string::npos) return "";
  const std::size_t start = doc.find("```python\n", marker);
  const std::size_t end = doc.find("```", start + 10);
  if (start == std::string::npos || end == std::string::npos) return "";
  return doc.substr(start + 10, end - start - 10);
}

TEST(ThrowLogPython, DocSnippetReadsALog) {
  const std::string code = snippet();
  ASSERT_FALSE(code.empty()) << "docs/log-format.md lost its h5py snippet";
  const std::string py = python_with_h5py();
  if (py.empty()) GTEST_SKIP() << "no python3 with h5py (Debian: python3-h5py)";
  test_log::TempDir dir("h5py");
  const ThrowLog log = test_log::make_log(51, 1200, 7);
  {
    FlightRecorder rec(test_log::recorder_params(dir.path), {log.config, ""});
    ASSERT_TRUE(test_log::record(rec, log));
    ASSERT_TRUE(rec.wait_idle(30));
  }
  const fs::path script = dir.path / "read.py", out = dir.path / "out.txt";
  std::ofstream(script) << code;
  const std::string cmd = py + " " + script.string() + " " + (dir.path / "throw_0007.h5").string() +
                          " > " + out.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::stringstream text;
  text << std::ifstream(out).rdbuf();
  ASSERT_EQ(rc, 0) << text.str();
  int markers = 0;
  for (const FrameSample& f : log.frames) markers = std::max(markers, f.marker_count);
  EXPECT_NE(text.str().find("throw 7 target T20"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("event "), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("hit T20 miss 0.004 m"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("1200 cycles, " + std::to_string(log.frames.size()) + " frames, " +
                            std::to_string(markers) + " markers at most"),
            std::string::npos)
      << text.str();
}

}  // namespace
}  // namespace dartcatch::io
