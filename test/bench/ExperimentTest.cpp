// `hitmap bench`'s pieces without processes: the experiment file (its errors name file, line and key), the matrix
// (counts, shared baseline runs, shards that partition it), the validation against the planners' parameter tables,
// and the OMPL log format read back as written.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>

#include "hitmap/bench/Experiment.h"
#include "hitmap/bench/RunMatrix.h"
#include "hitmap/common/Error.h"
#include "hitmap/navigation/BenchmarkLog.h"
#include "support/Expect.h"

namespace hitmap::bench {
namespace {

using test::errorOf;
const auto writeFile = test::writeProgramFile;

const char* kAblation = R"(name: ablation
max_frames: 50
seeds: {first: 3, count: 2}
set:
  map.roadmap.sample_interval_m: 0.3
worlds:
  - scene:bugtrap
  - {world: scene:rooms, name: rooms_a, start: [1.5, 1.5, 0], goal: [8.5, 8.5]}
planners:
  - hitmap
  - gem_costmap
  - {name: hitmap, label: hitmap_slow, set: {controller.max_linear_mps: 0.1}}
grid:
  hitmap.w_d: [0.2, 0.8]
  hitmap.w_l: [0.0, 0.5, 1.0]
)";

TEST(ExperimentTest, ReadsEveryPart) {
  const Experiment e = loadExperiment(writeFile("ablation.yaml", kAblation));
  EXPECT_EQ(e.name, "ablation");
  EXPECT_EQ(e.profile, "sim");
  ASSERT_TRUE(e.max_frames.has_value());
  EXPECT_EQ(*e.max_frames, 50);
  EXPECT_EQ(e.seeds, (std::vector<std::uint64_t>{3, 4}));
  ASSERT_EQ(e.sets.size(), 1u);
  EXPECT_EQ(e.sets[0].first, "map.roadmap.sample_interval_m");
  ASSERT_EQ(e.worlds.size(), 2u);
  EXPECT_EQ(e.worlds[0].id, "bugtrap");
  EXPECT_EQ(e.worlds[1].id, "rooms_a");
  ASSERT_TRUE(e.worlds[1].goal.has_value());
  EXPECT_DOUBLE_EQ((*e.worlds[1].goal)[1], 8.5);
  ASSERT_EQ(e.planners.size(), 3u);
  EXPECT_EQ(e.planners[2].label, "hitmap_slow");
  EXPECT_EQ(plannerGroup(e.planners[2]), "hitmap");
  ASSERT_EQ(e.grid.size(), 2u);
  EXPECT_EQ(e.grid[1].values, (std::vector<std::string>{"0.0", "0.5", "1.0"}));
}

TEST(ExperimentTest, MatrixSharesTheBaselineAcrossParameterSets) {
  const Experiment e = loadExperiment(writeFile("ablation.yaml", kAblation));
  const RunMatrix m = expandMatrix(e);
  // Per world: 6 grid points x 2 seeds for each of the two hitmap labels, 2 seeds once for gem_costmap.
  EXPECT_EQ(m.runs.size(), 2u * (6 * 2 * 2 + 2));
  ASSERT_EQ(m.groups.size(), 2u * 6);
  std::set<std::string> dirs;
  for (const auto& r : m.runs) EXPECT_TRUE(dirs.insert(r.dir).second) << r.dir;
  // Every group holds 2 runs per planner; gem_costmap's are the same two runs in each of the world's groups.
  for (const auto& g : m.groups) {
    ASSERT_EQ(g.runs.size(), 3u);
    for (const auto& runs : g.runs) EXPECT_EQ(runs.size(), 2u);
    EXPECT_EQ(g.runs[1], m.groups[g.world * 6].runs[1]);
  }
  EXPECT_EQ(m.groups[1].id, "bugtrap__hitmap.w_d=0.2_hitmap.w_l=0.5");
  EXPECT_EQ(m.groups[1].parameter_text, "hitmap.w_d=0.2,hitmap.w_l=0.5");
  // gem_costmap's run gets no hitmap.* key; the hitmap label gets the grid's and its own set after the global.
  for (const auto& r : m.runs) {
    const auto& planner = e.planners[r.planner];
    std::string sets;
    for (std::size_t i = 0; i + 1 < r.args.size(); ++i)
      if (r.args[i] == "--set") sets += r.args[i + 1] + " ";
    if (planner.label == "gem_costmap") {
      EXPECT_EQ(sets, "map.roadmap.sample_interval_m=0.3 ");
    } else if (planner.label == "hitmap_slow") {
      EXPECT_NE(sets.find("controller.max_linear_mps=0.1 hitmap.w_d="), std::string::npos) << sets;
    }
  }
  const auto& rooms = m.runs.back();
  EXPECT_NE(std::find(rooms.args.begin(), rooms.args.end(), "--start"), rooms.args.end());
}

TEST(ExperimentTest, ShardsPartitionTheMatrix) {
  const RunMatrix m = expandMatrix(loadExperiment(writeFile("ablation.yaml", kAblation)));
  for (std::size_t n : {1u, 3u, 7u}) {
    std::vector<int> owners(m.runs.size(), 0);
    for (std::size_t k = 1; k <= n; ++k)
      for (const auto& r : m.runs) owners[r.index] += inShard(r.index, k, n) ? 1 : 0;
    for (int o : owners) EXPECT_EQ(o, 1) << n << " shards";
  }
}

TEST(ExperimentTest, WorldKeysBecomeUriParameters) {
  const Experiment e = loadExperiment(writeFile("scaling.yaml", R"(name: scaling
worlds: [scene:large]
planners: [hitmap]
grid: {world.size_m: [40, 80]}
)"));
  const RunMatrix m = expandMatrix(e);
  ASSERT_EQ(m.runs.size(), 2u);
  EXPECT_EQ(m.runs[0].world_uri, "scene:large?size_m=40");
  EXPECT_EQ(m.runs[1].world_uri, "scene:large?size_m=80");
  EXPECT_EQ(m.runs[1].dir, "runs/large/hitmap/world.size_m=80/seed_1");
  for (const auto& a : m.runs[1].args) EXPECT_EQ(a.find("--set"), std::string::npos);
}

TEST(ExperimentTest, ValidationGivesTheSettingsNavigateLogs) {
  const Experiment e = loadExperiment(writeFile("ablation.yaml", kAblation));
  const RunMatrix m = expandMatrix(e);
  const auto settings = validateMatrix(e, m);
  ASSERT_EQ(settings.size(), m.runs.size());
  const BenchRun& r = m.runs[m.groups[1].runs[0][0]];  // hitmap, w_d 0.2, w_l 0.5
  auto value = [&](const std::string& key) {
    for (const auto& [k, v] : settings[r.index].planner)
      if (k == key) return v;
    return std::string("missing");
  };
  EXPECT_EQ(value("w_d"), "0.2");
  EXPECT_EQ(value("w_l"), "0.5");
  EXPECT_EQ(settings[r.index].max_frames, 50);
  EXPECT_DOUBLE_EQ(settings[r.index].frame_period_s, 0.5);
}

TEST(ExperimentTest, APlannerSeedFromAConfigFileIsLoggedAsGiven) {
  // nbv's seed from a config file (the file applies to every planner of the experiment, so nbv alone), then from
  // nowhere: navigate gives it the run's --seed.
  writeFile("nbv_seed.yaml", "nbv:\n  seed: 7\n");
  auto seedOf = [](const std::string& text) {
    const Experiment e = loadExperiment(writeFile("seeded.yaml", text));
    const RunMatrix m = expandMatrix(e);
    const auto settings = validateMatrix(e, m);
    for (const auto& [k, v] : settings.at(m.runs.at(0).index).planner)
      if (k == "seed") return v;
    return std::string("missing");
  };
  EXPECT_EQ(seedOf("name: seeded\nconfig: [nbv_seed.yaml]\nworlds: [scene:bugtrap]\nplanners: [nbv]\n"), "7");
  EXPECT_EQ(seedOf("name: seeded\nworlds: [scene:bugtrap]\nplanners: [nbv]\n"), "the run's seed");
  EXPECT_EQ(seedOf("name: seeded\nset: {nbv.seed: 9}\nworlds: [scene:bugtrap]\nplanners: [nbv]\n"), "9");
}

// Every experiment file shipped in experiments/ loads, expands and passes validation (planners.yaml did not load:
// an unquoted "?" in a flow mapping is a YAML error, and its stage-1 world path was wrong). Loading checks that the
// world files exist (../shared/data; skipped, saying so, without it).
TEST(ExperimentTest, EveryShippedExperimentFileLoadsExpandsAndValidates) {
  namespace fs = std::filesystem;
  if (!fs::exists(HITMAP_SHARED_DATA_DIR))
    GTEST_SKIP() << "no " << HITMAP_SHARED_DATA_DIR << ": planners.yaml names worlds in it";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(HITMAP_SOURCE_DIR) / "experiments")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    ++files;
    try {
      const Experiment e = loadExperiment(entry.path().string());
      const RunMatrix m = expandMatrix(e);
      EXPECT_FALSE(m.runs.empty());
      EXPECT_EQ(validateMatrix(e, m).size(), m.runs.size());
    } catch (const Error& err) {
      ADD_FAILURE() << err.what();
    }
  }
  EXPECT_GE(files, 6);  // the paper's three, ablation_weights, planners, scaling
}

struct BadCase {
  const char* what;
  std::string yaml;
  std::string expected;  // in the message, after "FILE:LINE:"
  int line;
};

TEST(ExperimentTest, BadFilesNameLineAndKey) {
  const std::vector<BadCase> cases = {
      {"unknown top key", "name: x\nworld: [scene:bugtrap]\nplanners: [hitmap]\n", "unknown key 'world'", 2},
      {"no name", "worlds: [scene:bugtrap]\nplanners: [hitmap]\n", "needs a 'name'", 1},
      {"name with slash", "name: a/b\nworlds: [scene:bugtrap]\nplanners: [hitmap]\n", "'name' must be", 1},
      {"no worlds", "name: x\nplanners: [hitmap]\n", "needs 'worlds'", 1},
      {"empty planners", "name: x\nworlds: [scene:bugtrap]\nplanners: []\n", "needs 'planners'", 3},
      {"bad seeds", "name: x\nseeds: [1, two]\nworlds: [scene:bugtrap]\nplanners: [hitmap]\n", "must be an integer", 2},
      {"negative max_frames", "name: x\nmax_frames: -3\nworlds: [scene:bugtrap]\nplanners: [hitmap]\n", ">= 1", 2},
      {"duplicate label", "name: x\nworlds: [scene:bugtrap]\nplanners: [hitmap, hitmap]\n", "label 'hitmap'", 3},
      {"start without goal", "name: x\nworlds:\n  - {world: scene:bugtrap, start: [1, 2]}\nplanners: [hitmap]\n",
       "both start and goal", 3},
      {"goal with 3 numbers", "name: x\nworlds:\n  - {world: scene:bugtrap, start: [1, 2], goal: [1, 2, 3]}\nplanners: [hitmap]\n",
       "'goal' must be a list of 2", 3},
      {"queries without scen", "name: x\nworlds:\n  - {world: scene:bugtrap, queries: [1]}\nplanners: [hitmap]\n",
       "needs 'scen'", 3},
      {"grid value list empty", "name: x\nworlds: [scene:bugtrap]\nplanners: [hitmap]\ngrid:\n  hitmap.w_d: []\n",
       "empty list", 5},
      {"grid value twice", "name: x\nworlds: [scene:bugtrap]\nplanners: [hitmap]\ngrid:\n  hitmap.w_d: [1, 1]\n",
       "lists a value twice", 5},
      {"profile", "name: x\nprofile: fast\nworlds: [scene:bugtrap]\nplanners: [hitmap]\n", "sim or real", 2},
      {"malformed yaml", "name: x\nworlds: [scene:bugtrap\nplanners: [hitmap]\n", "malformed YAML", 0},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string path = writeFile("bad.yaml", c.yaml);
    const std::string msg = errorOf([&] { loadExperiment(path); });
    EXPECT_NE(msg.find(c.expected), std::string::npos) << msg;
    if (c.line > 0) EXPECT_EQ(msg.rfind(path + ":" + std::to_string(c.line) + ":", 0), 0u) << msg;
    else EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << msg;
  }
  EXPECT_NE(errorOf([] { loadExperiment("/nonexistent/x.yaml"); }).find("/nonexistent/x.yaml"), std::string::npos);
}

TEST(ExperimentTest, ValidationRefusesWhatARunWouldRefuse) {
  const std::vector<BadCase> cases = {
      {"unknown planner", "name: x\nworlds: [scene:bugtrap]\nplanners:\n  - hitmapp\n", "hitmapp", 4},
      {"unknown key", "name: x\nworlds: [scene:bugtrap]\nplanners:\n  - {name: hitmap, set: {hitmap.w_dd: 1}}\n",
       "w_dd", 4},
      {"wrong type", "name: x\nworlds: [scene:bugtrap]\nplanners: [hitmap]\ngrid:\n  hitmap.w_d: [0.5, abc]\n", "abc", 5},
      {"key of a planner not in the experiment", "name: x\nworlds: [scene:bugtrap]\nplanners: [hitmap]\ngrid:\n  gem_costmap.goal_radius_m: [0.1]\n",
       "no planner of this experiment", 5},
      {"impossible value", "name: x\nworlds: [scene:bugtrap]\nplanners: [hitmap]\ngrid:\n  hitmap.start_radius_m: [-1]\n",
       "start_radius_m", 3},
      {"unknown scene", "name: x\nworlds:\n  - scene:nowhere\nplanners: [hitmap]\n", "nowhere", 3},
      {"unknown key in set", "name: x\nset:\n  map:\n    check_loopz: false\nworlds: [scene:bugtrap]\nplanners: [hitmap]\n",
       "check_loopz", 4},
      {"bad world parameter", "name: x\nworlds: [scene:large]\nplanners: [hitmap]\ngrid:\n  world.size_m: [1]\n", "size_m", 2},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string path = writeFile("invalid.yaml", c.yaml);
    const std::string msg = errorOf([&] {
      const Experiment e = loadExperiment(path);
      validateMatrix(e, expandMatrix(e));
    });
    EXPECT_NE(msg.find(c.expected), std::string::npos) << msg;
    EXPECT_EQ(msg.rfind(path + ":" + std::to_string(c.line) + ":", 0), 0u) << msg;
  }
}

TEST(BenchmarkLogTest, ReadsBackWhatItWrites) {
  navigation::LogExperiment e;
  e.name = "exp:bugtrap__default";
  e.properties = {{"world TEXT", "scene:bugtrap?seed=2"}, {"param_hitmap_w_d REAL", "0.5"}};
  e.setup = "line one\nline two\n";
  e.seed = "1+2";
  e.time_limit_s = 750;
  e.total_time_s = 12.5;
  navigation::LogPlanner p;
  p.name = "exploration_hitmap";
  p.settings = {{"w_d", "0.5"}, {"explore.mode", "a b"}};
  p.progress_names = {"time REAL", "frame ms REAL"};
  p.runs.push_back({{{"time REAL", "1.5"}, {"error TEXT", ""}, {"frames INTEGER", "10"}}, {{"0", "1.25"}, {"0.5", ""}}});
  p.runs.push_back({{{"time REAL", "2"}, {"error TEXT", "bad; thing, here"}, {"frames INTEGER", ""}}, {}});
  e.planners = {p, p};
  e.planners[1].name = "exploration_gem";
  e.planners[1].runs.pop_back();
  const std::string text = navigation::formatBenchmarkLog(e);
  const auto back = navigation::parseBenchmarkLog(text, "x.log");
  EXPECT_EQ(back.name, e.name);
  ASSERT_EQ(back.properties.size(), 2u);
  EXPECT_EQ(back.properties[0].value, "scene:bugtrap?seed=2");
  EXPECT_EQ(back.setup, e.setup);
  EXPECT_EQ(back.seed, "1+2");
  EXPECT_DOUBLE_EQ(back.time_limit_s, 750);
  EXPECT_DOUBLE_EQ(back.total_time_s, 12.5);
  ASSERT_EQ(back.planners.size(), 2u);
  EXPECT_EQ(back.planners[0].settings, p.settings);
  ASSERT_EQ(back.planners[0].runs.size(), 2u);
  EXPECT_EQ(back.planners[0].runs[0].columns[2].value, "10");
  EXPECT_EQ(back.planners[0].runs[1].columns[1].value, "bad  thing  here");  // separators never reach the log
  EXPECT_EQ(back.planners[0].runs[1].columns[2].value, "");
  EXPECT_EQ(back.planners[0].runs[0].progress, (std::vector<std::vector<std::string>>{{"0", "1.25"}, {"0.5", ""}}));
  EXPECT_TRUE(back.planners[0].runs[1].progress.empty());
  EXPECT_EQ(back.planners[1].runs.size(), 1u);
  EXPECT_EQ(text.find("runs per planner"), std::string::npos);  // blocks of different sizes: no common count

  // Every truncation of the text is refused with the file and a line (a killed writer's half file).
  for (std::size_t cut : {text.size() / 5, text.size() / 2, text.size() - 3}) {
    const std::string msg = errorOf([&] { navigation::parseBenchmarkLog(text.substr(0, cut), "x.log"); });
    EXPECT_EQ(msg.rfind("x.log:", 0), 0u) << cut << ": " << msg;
  }
}

TEST(BenchmarkLogTest, RunColumnsFromASummary) {
  const nlohmann::json s = {{"termination", "stuck"}, {"seed", 7},          {"frames", 12},
                            {"wall_time_s", 0.25},    {"path_length_m", nullptr}};
  const auto c = navigation::runColumns(s);
  auto value = [&](const std::string& name) {
    for (const auto& col : c)
      if (col.name == name) return col.value;
    return std::string("missing");
  };
  EXPECT_EQ(value("time REAL"), "0.25");
  EXPECT_EQ(value("solved BOOLEAN"), "0");
  EXPECT_EQ(value("termination ENUM"), "3");
  EXPECT_EQ(navigation::terminationNames()[3], "stuck");
  EXPECT_EQ(value("seed INTEGER"), "7");
  EXPECT_EQ(value("frames INTEGER"), "12");
  EXPECT_EQ(value("path length m REAL"), "");
  EXPECT_EQ(value("error TEXT"), "");
}

}  // namespace
}  // namespace hitmap::bench
