// Experiment files the fuzz target (fuzz/experiment_yaml_fuzzer.cpp) showed to be dangerous, minimised: a few
// bytes that asked for billions of seeds or grid combinations (memory exhausted instead of an error), or ran a
// seed range past the largest integer (signed overflow). Each is refused with "FILE:LINE: what".
#include <gtest/gtest.h>

#include <string>

#include "hitmap/bench/Experiment.h"
#include "hitmap/bench/RunMatrix.h"
#include "hitmap/common/Error.h"
#include "support/Expect.h"

namespace hitmap::bench {
namespace {

using test::errorOf;
const auto writeFile = test::writeProgramFile;

TEST(ExperimentRegressionTest, SeedCountBeyondTheLimitIsRefused) {
  const std::string path = writeFile("many_seeds.yaml",
                                     "name: x\nseeds: {first: 1, count: 100000000000}\nworlds: [scene:bugtrap]\n"
                                     "planners: [hitmap]\n");
  EXPECT_EQ(errorOf([&] { loadExperiment(path); }),
            path + ":2: 'seeds.count' must be at most 100000, got 100000000000");
}

TEST(ExperimentRegressionTest, SeedRangePastTheLargestIntegerIsRefused) {
  const std::string path = writeFile("overflow.yaml",
                                     "name: x\nseeds: {first: 9223372036854775807, count: 2}\nworlds: [scene:bugtrap]\n"
                                     "planners: [hitmap]\n");
  EXPECT_EQ(errorOf([&] { loadExperiment(path); }),
            path + ":2: 'seeds' runs past the largest integer (first 9223372036854775807, count 2)");
}

TEST(ExperimentRegressionTest, SeedRangeWithinTheLimitExpands) {
  const std::string path =
      writeFile("seeds.yaml", "name: x\nseeds: {first: 5, count: 3}\nworlds: [scene:bugtrap]\nplanners: [hitmap]\n");
  const Experiment e = loadExperiment(path);
  EXPECT_EQ(e.seeds, (std::vector<std::uint64_t>{5, 6, 7}));
  EXPECT_EQ(expandMatrix(e).runs.size(), 3u);
}

TEST(ExperimentRegressionTest, GridOfTooManyCombinationsIsRefusedBeforeExpanding) {
  // Seven axes of ten values: 10^7 combinations from about 300 bytes.
  std::string text = "name: x\nworlds: [scene:bugtrap]\nplanners: [hitmap]\ngrid:\n";
  for (const char* key : {"map.a", "map.b", "map.c", "map.d", "map.e", "map.f", "map.g"})
    text += std::string("  ") + key + ": [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]\n";
  const std::string path = writeFile("huge_grid.yaml", text);
  const Experiment e = loadExperiment(path);
  EXPECT_EQ(errorOf([&] { expandMatrix(e); }),
            path + ": the experiment has 1e+07 runs (worlds x grid combinations x planners x seeds); at most 1e+06 are "
                   "supported");
}

}  // namespace
}  // namespace hitmap::bench
