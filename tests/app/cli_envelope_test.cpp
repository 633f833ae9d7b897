// `dartcatch-cli envelope` as a user runs it (child process): a tiny sweep writes a CSV whose
// rows are the points asked for, with counts that add up, and a PNG that loads; bad input is
// refused with a message naming it (issue 16).

#include <gtest/gtest.h>

#include <QImage>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_run.hpp"
#include "engine/io/log_test_util.hpp"

namespace dartcatch {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  return cells;
}

/// A number parsed whole (a failure names the cell).
double number(const std::string& cell) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  EXPECT_TRUE(!cell.empty() && *end == '\0') << "not a number: '" << cell << "'";
  return v;
}

TEST(CliEnvelope, TinySweepWritesCsvAndPng) {
  const test_log::TempDir dir("cli_envelope");
  const fs::path out = dir.path / "env";
  const test_cli::CliRun r =
      test_cli::cli(dir.path, "envelope --out " + out.string() +
                                  " --throws 3 --threads 1 --targets T20,BULL --flights 0.25,0.4");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("| target | flight [s]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shortest flight caught"), std::string::npos) << r.out;

  std::ifstream csv(out / "envelope.csv");
  ASSERT_TRUE(csv) << "no envelope.csv";
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const std::vector<std::string> header = split(line);
  ASSERT_GE(header.size(), 6u);
  EXPECT_EQ(std::vector<std::string>(header.begin(), header.begin() + 6),
            (std::vector<std::string>{"target", "flight_s", "release_speed_mps", "throws", "hits",
                                      "hit_rate"}));
  std::set<std::pair<std::string, std::string>> points;
  double speed_long = 0.0, speed_short = 0.0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> c = split(line);
    ASSERT_EQ(c.size(), header.size()) << line;
    points.insert({c[0], c[1]});
    for (std::size_t i = 1; i < c.size(); ++i) (void)number(c[i]);
    EXPECT_EQ(number(c[3]), 3.0) << line;
    const double hits = number(c[4]);
    EXPECT_NEAR(number(c[5]), hits / 3.0, 1e-4) << line;
    // The misses by cause add up to the throws that missed.
    EXPECT_EQ(number(c[16]) + number(c[17]) + number(c[18]) + number(c[19]), 3.0 - hits) << line;
    // The measured (true dart) flights lie around the requested one (±15 % aerodynamics).
    EXPECT_NEAR(number(c[6]), number(c[1]), 0.15 * number(c[1])) << line;
    EXPECT_NEAR(number(c[7]), number(c[1]), 0.15 * number(c[1])) << line;
    (c[1] == "0.250" ? speed_short : speed_long) = number(c[2]);
  }
  EXPECT_EQ(points, (std::set<std::pair<std::string, std::string>>{
                        {"T20", "0.250"}, {"T20", "0.400"}, {"BULL", "0.250"}, {"BULL", "0.400"}}));
  EXPECT_GT(speed_short, speed_long);  // a shorter flight needs a faster release

  const QImage png(QString::fromStdString((out / "envelope.png").string()));
  ASSERT_FALSE(png.isNull()) << "envelope.png does not load";
  EXPECT_GT(png.width(), 600);
}

TEST(CliEnvelope, BadInputIsRefusedWithAMessage) {
  const test_log::TempDir dir("cli_envelope_bad");
  const std::string out = " --out " + (dir.path / "env").string();
  const struct {
    std::string args, message;
  } cases[] = {
      {"--throws 0", "--throws must be positive"},
      {"--targets T20,X7", "unknown target 'X7'"},
      {"--profile nobody", "unknown profile 'nobody'"},
      {"--flights 0.01", "outside"},
      {"--flights 1.5", "cannot produce a 1.500 s flight"},
  };
  for (const auto& c : cases) {
    const test_cli::CliRun r = test_cli::cli(dir.path, "envelope" + out + " " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir.path / "env" / "envelope.csv"));
}

}  // namespace
}  // namespace dartcatch
