// `--world NAME|FILE` of dartcatch-cli (issue 17, item 1) as a user runs it: simulate names its
// world in the JSON and runs a world file given by path; an unknown world or a bad world file
// stops simulate and realtime with exit status 2 and a message naming the world or the key.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "app/cli_run.hpp"
#include "engine/io/log_test_util.hpp"

namespace dartcatch {
namespace {

using Json = nlohmann::json;

TEST(CliWorld, SimulateNamesItsWorld) {
  const test_log::TempDir dir("cli_world");
  for (const char* world : {"nominal", "typical_lab"}) {
    const test_cli::CliRun r = test_cli::cli(
        dir.path, std::string("simulate --throws 1 --threads 1 --world ") + world + " --json -");
    ASSERT_EQ(r.status, 0) << r.err;
    const Json j = Json::parse(r.out);
    EXPECT_EQ(j["world"], world);
    EXPECT_EQ(j["throws"], 1);
  }
  const test_cli::CliRun table = test_cli::cli(dir.path, "simulate --throws 1 --world rough_lab");
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("world rough_lab"), std::string::npos) << table.out;
}

TEST(CliWorld, AWorldFileByPath) {
  const test_log::TempDir dir("cli_world");
  const std::filesystem::path file = dir.path / "heavy.yaml";
  std::ofstream(file) << "plant_relative: {ee_mass: 0.1}\n";
  const test_cli::CliRun r = test_cli::cli(
      dir.path, "simulate --throws 1 --threads 1 --world " + file.string() + " --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Json::parse(r.out)["world"], file.string());
}

TEST(CliWorld, AnUnknownWorldIsRefusedNamingTheShippedOnes) {
  const test_log::TempDir dir("cli_world");
  const test_cli::CliRun r = test_cli::cli(dir.path, "simulate --throws 1 --world no_such_lab");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown world 'no_such_lab'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("typical_lab"), std::string::npos) << r.err;
  const test_cli::CliRun rt =
      test_cli::cli(dir.path, "realtime --seconds 1 --world no_such_lab --json -");
  EXPECT_EQ(rt.status, 2);
  EXPECT_NE(rt.err.find("unknown world 'no_such_lab'"), std::string::npos) << rt.err;
}

TEST(CliWorld, ABadWorldFileIsRefusedNamingTheKey) {
  const test_log::TempDir dir("cli_world");
  const std::filesystem::path file = dir.path / "typo.yaml";
  std::ofstream(file) << "plant_relative: {ee_mas: 0.1}\n";
  const test_cli::CliRun r =
      test_cli::cli(dir.path, "simulate --throws 1 --world " + file.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'plant_relative.ee_mas' is not a known key"), std::string::npos) << r.err;
  std::ofstream(file) << "cameras: {noise_factor: 50}\n";
  const test_cli::CliRun range =
      test_cli::cli(dir.path, "simulate --throws 1 --world " + file.string());
  EXPECT_EQ(range.status, 2);
  EXPECT_NE(range.err.find("'cameras.noise_factor' = 50 is out of range"), std::string::npos)
      << range.err;
}

}  // namespace
}  // namespace dartcatch
