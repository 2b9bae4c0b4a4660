// Determinism (issue 7): every registered planner, run twice through `hitmap navigate` with the same seed in a
// drifted bug trap with place recognition (so the drift, the recogniser and the planners' own sampling all draw
// random numbers), writes the same frames.csv apart from the wall-clock columns and the same summary apart from
// its timings. A different seed changes the drifted odometry.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hitmap/planners/Registry.h"
#include "support/RunCommand.h"

namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  static const fs::path d = hitmap::test::scratchDirectory("determinism_test");
  return d;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// frames.csv without the columns that time the machine (*_ms).
std::string framesWithoutTimes(const fs::path& csv) {
  std::istringstream in(readFile(csv));
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    if (keep.empty())
      for (const auto& h : fields) keep.push_back(!(h.size() > 3 && h.compare(h.size() - 3, 3, "_ms") == 0));
    for (std::size_t i = 0; i < fields.size() && i < keep.size(); ++i)
      if (keep[i]) out += fields[i] + ",";
    out += "\n";
  }
  return out;
}

nlohmann::json summaryWithoutTimes(const fs::path& file) {
  nlohmann::json s = nlohmann::json::parse(readFile(file));
  for (const char* key : {"wall_time_s", "real_time_factor", "frame_ms_p50", "frame_ms_p95", "frame_ms_max"}) s.erase(key);
  return s;
}

hitmap::test::CommandResult navigate(const std::string& planner, int seed, const fs::path& out) {
  return hitmap::test::runHitmap({"navigate", "--world", "scene:bugtrap", "--planner", planner, "--seed",
                                  std::to_string(seed), "--max-frames", "60", "--set",
                                  "episode.drift.trans_noise_per_m=0.02", "--set", "episode.drift.rot_noise_per_m=0.005",
                                  "--set", "episode.place_recognition=true", "--out", out.string()});
}

class Determinism : public testing::TestWithParam<std::string> {};

TEST_P(Determinism, TheSameSeedGivesTheSameRun) {
  const std::string planner = GetParam();
  SCOPED_TRACE("planner " + planner + ", seed 3");
  std::string dir = planner;
  for (char& c : dir)
    if (c == ':') c = '_';
  const fs::path a = scratch() / (dir + "_a"), b = scratch() / (dir + "_b"), c = scratch() / (dir + "_c");
  const auto ra = navigate(planner, 3, a), rb = navigate(planner, 3, b), rc = navigate(planner, 4, c);
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  ASSERT_EQ(rc.exit_code, 0) << rc.err;
  const std::string fa = framesWithoutTimes(a / "frames.csv");
  EXPECT_GT(fa.size(), 1000u);
  EXPECT_EQ(fa, framesWithoutTimes(b / "frames.csv"));
  EXPECT_EQ(summaryWithoutTimes(a / "summary.json"), summaryWithoutTimes(b / "summary.json"));
  // Another seed: another drift, so other estimated poses (the frames differ).
  EXPECT_NE(fa, framesWithoutTimes(c / "frames.csv"));
}

std::vector<std::string> everyPlanner() {
  std::vector<std::string> names = hitmap::planners::plannerNames();
  return names;
}

INSTANTIATE_TEST_SUITE_P(EveryPlanner, Determinism, testing::ValuesIn(everyPlanner()),
                         [](const testing::TestParamInfo<std::string>& param) {
                           std::string n = param.param;
                           for (char& c : n)
                             if (c == ':') c = '_';
                           return n;
                         });

}  // namespace
