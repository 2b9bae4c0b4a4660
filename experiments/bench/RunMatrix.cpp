#include "hitmap/bench/RunMatrix.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "hitmap/common/Error.h"
#include "hitmap/common/Options.h"
#include "hitmap/io/ParamTable.h"
#include "hitmap/navigation/BenchmarkLog.h"
#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/navigation/RunConfig.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/world/WorldLoader.h"

namespace hitmap::bench {

namespace {

std::string firstSegment(const std::string& key) { return key.substr(0, key.find('.')); }

bool isWorldKey(const std::string& key) { return key.rfind("world.", 0) == 0; }

// The groups of planner-specific keys: every registered planner's, and ompl_* for any OMPL planner.
bool isPlannerGroup(const std::string& segment) {
  if (segment.rfind("ompl_", 0) == 0) return true;
  for (const auto& name : planners::plannerNames())
    if (navigation::plannerKeyPrefix(name) == segment) return true;
  return false;
}

// Whether the key applies to planner p (keys of other planners' groups do not).
bool appliesTo(const std::string& key, const PlannerEntry& p) {
  const std::string segment = firstSegment(key);
  return !isPlannerGroup(segment) || segment == plannerGroup(p);
}

// A folder-safe text of assignments: "a.b=1_c=x" ("default" when empty).
std::string folderName(const Assignments& a) {
  if (a.empty()) return "default";
  std::string s;
  for (const auto& [k, v] : a) {
    if (!s.empty()) s += '_';
    s += k + "=" + v;
  }
  return fileSafe(s);
}

std::string readableText(const Assignments& a) {
  if (a.empty()) return "default";
  std::string s;
  for (const auto& [k, v] : a) s += (s.empty() ? "" : ",") + k + "=" + v;
  return s;
}

std::string withWorldParameters(const std::string& uri, const Assignments& a) {
  std::string out = uri;
  for (const auto& [k, v] : a) {
    if (!isWorldKey(k)) continue;
    out += (out.find('?') == std::string::npos ? '?' : '&');
    out += k.substr(6) + "=" + v;
  }
  return out;
}


}  // namespace

RunMatrix expandMatrix(const Experiment& e) {
  // Planner-specific keys must name a planner of this experiment (a typo would otherwise silently apply to none).
  auto checkOwner = [&](const std::string& key, int line) {
    const std::string segment = firstSegment(key);
    if (!isPlannerGroup(segment)) return;
    for (const auto& p : e.planners)
      if (plannerGroup(p) == segment) return;
    throw Error(fileError(e.file, line, "key '" + key + "' belongs to planner group '" + segment +
                                            "', which no planner of this experiment has"));
  };
  for (const auto& axis : e.grid) checkOwner(axis.key, axis.line);
  for (std::size_t i = 0; i < e.sets.size(); ++i) checkOwner(e.sets[i].first, e.set_lines[i]);

  // The product is checked before expanding it: ten grid axes of ten values each are a few lines of YAML but
  // 10^10 combinations, which would exhaust memory instead of being refused.
  constexpr double kMaxRuns = 1.0e6;
  double total = static_cast<double>(e.worlds.size()) * static_cast<double>(e.planners.size()) *
                 static_cast<double>(e.seeds.size());
  for (const auto& axis : e.grid) total *= static_cast<double>(axis.values.size());
  if (total > kMaxRuns)
    throw Error(fileError(e.file, "the experiment has " + formatNumber(total) +
                                      " runs (worlds x grid combinations x planners x seeds); at most " +
                                      formatNumber(kMaxRuns) + " are supported"));

  // Grid combinations: the last key varies fastest.
  std::vector<Assignments> combos{{}};
  for (const auto& axis : e.grid) {
    std::vector<Assignments> next;
    for (const auto& c : combos)
      for (const auto& v : axis.values) {
        Assignments a = c;
        a.emplace_back(axis.key, v);
        next.push_back(std::move(a));
      }
    combos = std::move(next);
  }

  RunMatrix m;
  std::map<std::string, std::size_t> by_dir;
  for (std::size_t w = 0; w < e.worlds.size(); ++w) {
    const WorldEntry& world = e.worlds[w];
    for (const auto& combo : combos) {
      BenchGroup g;
      g.world = w;
      g.parameters = combo;
      g.parameter_text = readableText(combo);
      g.id = world.id + "__" + folderName(combo);
      for (std::size_t p = 0; p < e.planners.size(); ++p) {
        const PlannerEntry& planner = e.planners[p];
        Assignments own;
        for (const auto& kv : combo)
          if (appliesTo(kv.first, planner)) own.push_back(kv);
        std::vector<std::size_t> runs;
        for (const std::uint64_t seed : e.seeds) {
          const std::string dir = "runs/" + world.id + "/" + planner.label + "/" + folderName(own) + "/seed_" +
                                  std::to_string(seed);
          const auto found = by_dir.find(dir);
          if (found != by_dir.end()) {
            runs.push_back(found->second);
            continue;
          }
          BenchRun r;
          r.index = m.runs.size();
          r.world = w;
          r.planner = p;
          r.seed = seed;
          r.world_uri = withWorldParameters(world.uri, own);
          r.grid = own;
          r.dir = dir;
          r.args = {"--world", r.world_uri, "--planner", planner.name, "--profile", e.profile, "--seed",
                    std::to_string(seed)};
          if (e.max_frames) r.args.insert(r.args.end(), {"--max-frames", std::to_string(*e.max_frames)});
          for (const auto& f : e.config_files) r.args.insert(r.args.end(), {"--config", f});
          auto addSet = [&](const std::string& k, const std::string& v) {
            if (!isWorldKey(k) && appliesTo(k, planner)) r.args.insert(r.args.end(), {"--set", k + "=" + v});
          };
          for (const auto& [k, v] : e.sets) addSet(k, v);
          for (const auto& [k, v] : planner.sets) addSet(k, v);
          for (const auto& [k, v] : own) addSet(k, v);
          if (world.start) {
            std::string s, g2;
            for (double x : *world.start) s += (s.empty() ? "" : ",") + formatNumber(x);
            for (double x : *world.goal) g2 += (g2.empty() ? "" : ",") + formatNumber(x);
            r.args.insert(r.args.end(), {"--start", s, "--goal", g2});
          }
          for (const auto& point : world.via)
            r.args.insert(r.args.end(), {"--via", formatNumber(point[0]) + "," + formatNumber(point[1])});
          if (!world.scen.empty()) r.args.insert(r.args.end(), {"--scen", world.scen, "--query", std::to_string(world.query)});
          by_dir.emplace(dir, r.index);
          runs.push_back(r.index);
          m.runs.push_back(std::move(r));
        }
        g.runs.push_back(std::move(runs));
      }
      m.groups.push_back(std::move(g));
    }
  }
  return m;
}

std::vector<RunSettings> validateMatrix(const Experiment& e, const RunMatrix& m) {
  std::vector<RunSettings> settings(m.runs.size());
  std::map<std::string, RunSettings> by_key;  // (planner, grid values) -> settings: seeds share them
  for (const BenchRun& r : m.runs) {
    const PlannerEntry& p = e.planners[r.planner];
    const std::string key = p.label + "|" + readableText(r.grid);
    if (const auto it = by_key.find(key); it != by_key.end()) {
      settings[r.index] = it->second;
      continue;
    }
    std::unique_ptr<planners::PlannerFactory> factory;
    try {
      factory = planners::plannerFactory(p.name);
    } catch (const Error& err) {
      throw Error(fileError(e.file, p.line, err.what()));
    }
    navigation::RunConfig config = navigation::runProfile(e.profile);
    io::ParamTable table;
    navigation::RunConfigBinding binding(table, config);
    const std::string prefix = navigation::plannerKeyPrefix(p.name);
    factory->bind(table, prefix);
    for (const auto& f : e.config_files) table.loadYaml(f);  // names the file and line itself
    auto apply = [&](const std::string& k, const std::string& v, int line, const char* where) {
      if (isWorldKey(k) || !appliesTo(k, p)) return;
      try {
        table.set(k + "=" + v);
      } catch (const Error& err) {
        throw Error(fileError(e.file, line, std::string(where) + ": " + err.what()));
      }
    };
    for (std::size_t i = 0; i < e.sets.size(); ++i) apply(e.sets[i].first, e.sets[i].second, e.set_lines[i], "set");
    for (const auto& [k, v] : p.sets) apply(k, v, p.line, "planner set");
    for (const auto& [k, v] : r.grid) {
      int line = 0;
      for (const auto& axis : e.grid)
        if (axis.key == k) line = axis.line;
      apply(k, v, line, "grid");
    }
    binding.applyTo(config);
    try {
      navigation::NavigationAgent agent(config.agent, factory->make());  // the components check their values
    } catch (const Error& err) {
      throw Error(fileError(e.file, p.line, "planner '" + p.label + "' with " + readableText(r.grid) + ": " + err.what()));
    }
    const nlohmann::json all = table.toJson();
    settings[r.index].planner = navigation::plannerSettings(all.contains(prefix) ? all[prefix] : nlohmann::json::object());
    // A planner seed no config file or set gave: navigate gives it the run's --seed (NavigateCommand).
    const bool seed_given = table.assigned(prefix + ".seed");
    for (auto& [k, v] : settings[r.index].planner)
      if (k == "seed" && !seed_given) v = "the run's seed";
    settings[r.index].max_frames = e.max_frames ? *e.max_frames : config.episode.max_frames;
    settings[r.index].frame_period_s = config.episode.frame_period_s;
    by_key.emplace(key, settings[r.index]);
  }

  // Each world (with each set of world parameters) loads and has a start and goal; runs of one world are
  // neighbours in the matrix, so the last world loaded is kept.
  std::set<std::string> checked;
  std::string loaded_uri;
  std::unique_ptr<world::World> world;
  for (const BenchRun& r : m.runs) {
    const WorldEntry& w = e.worlds[r.world];
    if (!checked.insert(r.world_uri + "|" + w.scen + "|" + std::to_string(w.query)).second) continue;
    try {
      if (!world || loaded_uri != r.world_uri) {
        world = std::make_unique<world::World>(world::loadWorld(r.world_uri));
        loaded_uri = r.world_uri;
      }
      if (!w.scen.empty()) {
        std::string path;
        Options options;
        world::splitUri(r.world_uri, path, options);
        const auto queries = world::loadMovingAiScenarios(w.scen, *world, options.getDouble("cell_size", 1.0));
        if (w.query >= static_cast<int>(queries.size()))
          throw Error(w.scen + ": query " + std::to_string(w.query) + " is not a scenario line (the file has " +
                      std::to_string(queries.size()) + ", counted from 0)");
      } else if (!w.start && world->queries().empty()) {
        throw Error(r.world_uri + ": the world has no default start and goal; give start and goal");
      }
    } catch (const Error& err) {
      throw Error(fileError(e.file, w.line, err.what()));
    }
  }
  return settings;
}

}  // namespace hitmap::bench
