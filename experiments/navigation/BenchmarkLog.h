#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace hitmap::navigation {

// An OMPL benchmark log (the text format ompl::tools::Benchmark writes and ompl_benchmark_statistics reads,
// DESIGN 7 and 8) of navigation runs: one experiment, one block per planner, one row per run, per-frame progress.
//
// Names carry their SQL type as OMPL's do ("path length m REAL"); the statistics script turns spaces into
// underscores for the column. Values are written as given: the builders below make them single tokens without
// the separators the format uses ("; " between run values, "," and ";" in progress rows).
struct LogColumn {
  std::string name;   // "frames INTEGER"
  std::string value;  // "" for unknown (NULL)
};

struct LogRun {
  std::vector<LogColumn> columns;                  // the same names, in the same order, for every run of a block
  std::vector<std::vector<std::string>> progress;  // one row per frame, in the order of LogPlanner::progress_names
};

struct LogPlanner {
  std::string name;                                           // "exploration_hitmap"
  std::vector<std::pair<std::string, std::string>> settings;  // the planner's parameters (common properties)
  std::vector<std::string> progress_names;                    // "time REAL" first
  std::vector<LogRun> runs;
};

struct LogExperiment {
  std::string name;
  std::vector<LogColumn> properties;  // experiment properties: "world TEXT" = "scene:bugtrap" (empty ones are left out)
  std::string setup;                  // free text (several lines)
  std::string seed = "0";
  double time_limit_s = 0.0;          // simulated time limit of a run
  double total_time_s = 0.0;          // wall time spent on the runs
  std::vector<LogPlanner> planners;
};

// The log's text. The first line names HiTMap's version (OMPL 1.5.2 writes an empty one, DESIGN 7).
std::string formatBenchmarkLog(const LogExperiment& experiment);

// The run columns of a navigation run from its summary.json: time REAL (wall s), solved BOOLEAN, termination
// ENUM (index in terminationNames()), seed INTEGER, the summary's numbers, and error TEXT (empty unless failed).
std::vector<LogColumn> runColumns(const nlohmann::json& summary);

// A planner's parameters (its group of the run's config JSON) as the common properties of its block: flattened
// keys ("w_d", "explore.min_gain"), sorted, booleans 0/1, numbers at full precision.
std::vector<std::pair<std::string, std::string>> plannerSettings(const nlohmann::json& planner_config);

// goal, collision, timeout, stuck, gave_up, error: the values of the termination ENUM, in order.
const std::vector<std::string>& terminationNames();

// The progress columns (runProgress fills them in this order): time REAL (simulated s), frame ms, map bytes,
// active bytes, vertices, submaps, frontier clusters, correction, loop accepted, loop rejected.
const std::vector<std::string>& progressNames();

// Reads a log formatBenchmarkLog wrote (the experiment's name, properties, seed, limits and every planner block;
// not the host and date). Throws hitmap::Error naming file and line for text that is not such a log (a truncated
// one included).
LogExperiment parseBenchmarkLog(const std::string& text, const std::string& file);

// A value as one token of the log: ';' and ',' become ' ', line breaks and '|' become ' ', so no separator of
// the format appears inside a value.
std::string logToken(std::string text);

}  // namespace hitmap::navigation
