#include "hitmap/navigation/BenchmarkLog.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iomanip>
#include <sstream>

#include "hitmap/common/Error.h"

namespace hitmap::navigation {

namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s << std::setprecision(12) << v;
  return s.str();
}

// A summary field as a log value: null -> "" (NULL), booleans 0/1, strings as one token.
std::string field(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_float()) return number(v.get<double>());
  if (v.is_string()) return logToken(v.get<std::string>());
  return v.dump();
}

std::string spaced(std::string key) {
  std::replace(key.begin(), key.end(), '_', ' ');
  return key;
}

}  // namespace

std::string logToken(std::string text) {
  for (char& c : text)
    if (c == ';' || c == ',' || c == '\n' || c == '\r' || c == '|') c = ' ';
  return text;
}

std::vector<std::pair<std::string, std::string>> plannerSettings(const nlohmann::json& planner_config) {
  std::vector<std::pair<std::string, std::string>> settings;
  const nlohmann::json flat = planner_config.flatten();  // items() must not outlive it
  for (const auto& item : flat.items()) {
    std::string key = item.key().substr(1);  // a JSON pointer: "/explore/min_gain"
    std::replace(key.begin(), key.end(), '/', '.');
    settings.emplace_back(key, item.value().is_string() ? item.value().get<std::string>() : field(item.value()));
  }
  std::sort(settings.begin(), settings.end());
  return settings;
}

const std::vector<std::string>& terminationNames() {
  static const std::vector<std::string> names = {"goal", "collision", "timeout", "stuck", "gave_up", "error"};
  return names;
}

const std::vector<std::string>& progressNames() {
  static const std::vector<std::string> names = {
      "time REAL",          "frame ms REAL",        "map bytes INTEGER",   "active bytes INTEGER",
      "vertices INTEGER",   "submaps INTEGER",      "frontier clusters INTEGER", "correction BOOLEAN",
      "loop accepted BOOLEAN", "loop rejected BOOLEAN"};
  return names;
}

std::vector<LogColumn> runColumns(const nlohmann::json& s) {
  const std::string termination = s.value("termination", std::string("error"));
  const auto& names = terminationNames();
  const auto it = std::find(names.begin(), names.end(), termination);
  const auto index = it == names.end() ? names.size() - 1 : static_cast<std::size_t>(it - names.begin());
  auto get = [&](const char* key) { return s.contains(key) ? field(s.at(key)) : std::string(); };
  std::vector<LogColumn> run = {
      {"time REAL", get("wall_time_s")},
      {"solved BOOLEAN", termination == "goal" ? "1" : "0"},
      {"termination ENUM", std::to_string(index)},
      {"seed INTEGER", get("seed")},
  };
  for (const char* key :
       {"frames", "collisions", "loops_detected", "loops_accepted", "loops_rejected", "loops_false",
        "loops_false_accepted", "loops_true_rejected", "loops_skipped", "waypoints_reached", "map_bytes_peak",
        "map_bytes_final", "active_bytes_peak", "reversals", "vertices", "submaps", "submaps_retired"})
    run.push_back({spaced(key) + " INTEGER", get(key)});
  for (const char* key : {"sim_time_s", "path_length_m", "optimal_length_m", "final_distance_m", "frame_ms_p50",
                          "frame_ms_p95", "frame_ms_max", "real_time_factor"})
    run.push_back({spaced(key) + " REAL", get(key)});
  run.push_back({"error TEXT", get("error")});
  return run;
}

std::string formatBenchmarkLog(const LogExperiment& e) {
  char host[256] = "unknown";
  if (::gethostname(host, sizeof(host) - 1) != 0) std::snprintf(host, sizeof(host), "unknown");
  const std::time_t now = std::time(nullptr);
  char date[64] = "";
  std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M:%S", std::localtime(&now));

  std::ostringstream o;
  o << "HiTMap version 0.1.0\n";
  o << "Experiment " << logToken(e.name) << "\n";
  // The statistics script cannot read an experiment property without a value: an unknown one is left out.
  std::vector<LogColumn> properties;
  for (const auto& p : e.properties)
    if (!p.value.empty()) properties.push_back(p);
  o << properties.size() << " experiment properties\n";
  for (const auto& p : properties) o << p.name << " = " << logToken(p.value) << "\n";
  o << "Running on " << logToken(host) << "\n";
  o << "Starting at " << date << "\n";
  o << "<<<|\n" << e.setup << (e.setup.empty() || e.setup.back() == '\n' ? "" : "\n") << "|>>>\n";
  o << "<<<|\n|>>>\n";
  o << logToken(e.seed) << " is the random seed\n";
  o << number(e.time_limit_s) << " seconds per run\n";
  o << "0 MB per run\n";
  // The statistics script stores one run count per experiment; with blocks of different sizes (a shard) it is
  // left out and the database says -1.
  bool same = !e.planners.empty();
  for (const auto& p : e.planners) same = same && p.runs.size() == e.planners.front().runs.size();
  if (same) o << e.planners.front().runs.size() << " runs per planner\n";
  o << number(e.total_time_s) << " seconds spent to collect the data\n";
  o << "1 enum types\ntermination";
  for (const auto& t : terminationNames()) o << '|' << t;
  o << "\n" << e.planners.size() << " planners\n";
  for (const auto& p : e.planners) {
    o << logToken(p.name) << "\n";
    o << p.settings.size() << " common properties\n";
    for (const auto& [k, v] : p.settings) o << k << " = " << logToken(v) << "\n";
    const std::vector<LogColumn> none;
    const auto& columns = p.runs.empty() ? none : p.runs.front().columns;
    o << columns.size() << " properties for each run\n";
    for (const auto& c : columns) o << c.name << "\n";
    o << p.runs.size() << " runs\n";
    for (const auto& r : p.runs) {
      for (const auto& c : r.columns) o << logToken(c.value) << "; ";
      o << "\n";
    }
    o << p.progress_names.size() << " progress properties for each run\n";
    for (const auto& n : p.progress_names) o << n << "\n";
    o << p.runs.size() << " runs\n";
    for (const auto& r : p.runs) {
      for (const auto& row : r.progress) {
        for (const auto& v : row) o << logToken(v) << ',';
        o << ';';
      }
      o << "\n";
    }
    o << ".\n";
  }
  return o.str();
}

namespace {

// Line-by-line reading with the line number for messages.
class LogReader {
 public:
  LogReader(const std::string& text, const std::string& file) : in_(text), file_(file) {}

  std::string line(const char* what) {
    std::string l;
    if (!std::getline(in_, l)) fail("the log ends where " + std::string(what) + " should be");
    ++line_;
    return l;
  }
  // "N <words>": the count N.
  std::size_t count(const char* words) {
    const std::string l = line(words);
    std::size_t n = 0;
    char rest[64] = "";
    if (std::sscanf(l.c_str(), "%zu %63[^\n]", &n, rest) != 2 || std::string(rest) != words)
      fail("expected '<count> " + std::string(words) + "', got '" + l + "'");
    return n;
  }
  std::string after(const std::string& prefix) {
    const std::string l = line(prefix.c_str());
    if (l.compare(0, prefix.size(), prefix) != 0) fail("expected '" + prefix + "...', got '" + l + "'");
    return l.substr(prefix.size());
  }
  std::string before(const std::string& suffix) {
    const std::string l = line(suffix.c_str());
    if (l.size() < suffix.size() || l.compare(l.size() - suffix.size(), suffix.size(), suffix) != 0)
      fail("expected '...'" + suffix + "', got '" + l + "'");
    return l.substr(0, l.size() - suffix.size());
  }
  std::string multiline() {
    if (line("<<<|") != "<<<|") fail("expected '<<<|'");
    std::string text;
    for (std::string l = line("|>>>"); l != "|>>>"; l = line("|>>>")) text += l + "\n";
    return text;
  }
  [[noreturn]] void fail(const std::string& what) const { throw Error(fileError(file_, line_, what)); }

 private:
  std::istringstream in_;
  std::string file_;
  int line_ = 0;
};

std::vector<std::string> splitOn(const std::string& s, const std::string& sep) {
  std::vector<std::string> out;
  std::size_t from = 0;
  for (std::size_t at = s.find(sep); at != std::string::npos; at = s.find(sep, from)) {
    out.push_back(s.substr(from, at - from));
    from = at + sep.size();
  }
  if (from < s.size()) out.push_back(s.substr(from));
  return out;
}

double toNumber(LogReader& r, const std::string& text) {
  if (text.empty()) return 0.0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0') r.fail("'" + text + "' is not a number");
  return v;
}

}  // namespace

LogExperiment parseBenchmarkLog(const std::string& text, const std::string& file) {
  LogReader r(text, file);
  LogExperiment e;
  r.line("the version");
  e.name = r.after("Experiment ");
  for (std::size_t i = 0, n = r.count("experiment properties"); i < n; ++i) {
    const std::string l = r.line("an experiment property");
    const auto at = l.find(" = ");
    if (at == std::string::npos) r.fail("expected 'NAME TYPE = VALUE', got '" + l + "'");
    e.properties.push_back({l.substr(0, at), l.substr(at + 3)});
  }
  r.after("Running on ");
  r.after("Starting at ");
  e.setup = r.multiline();
  r.multiline();  // cpu info
  e.seed = r.before(" is the random seed");
  e.time_limit_s = toNumber(r, r.before(" seconds per run"));
  r.before(" MB per run");
  std::string l = r.line("the total time");
  const std::string per_planner = " runs per planner";
  if (l.size() > per_planner.size() && l.compare(l.size() - per_planner.size(), per_planner.size(), per_planner) == 0)
    l = r.line("the total time");
  const std::string spent = " seconds spent to collect the data";
  if (l.size() < spent.size() || l.compare(l.size() - spent.size(), spent.size(), spent) != 0)
    r.fail("expected '<seconds>" + spent + "', got '" + l + "'");
  e.total_time_s = toNumber(r, l.substr(0, l.size() - spent.size()));
  for (std::size_t i = 0, n = r.count("enum types"); i < n; ++i) r.line("an enum");
  for (std::size_t p = 0, np = r.count("planners"); p < np; ++p) {
    LogPlanner planner;
    planner.name = r.line("a planner name");
    for (std::size_t i = 0, n = r.count("common properties"); i < n; ++i) {
      const std::string s = r.line("a planner property");
      const auto at = s.find(" = ");
      if (at == std::string::npos) r.fail("expected 'KEY = VALUE', got '" + s + "'");
      planner.settings.emplace_back(s.substr(0, at), s.substr(at + 3));
    }
    std::vector<std::string> names;
    for (std::size_t i = 0, n = r.count("properties for each run"); i < n; ++i) names.push_back(r.line("a column"));
    const std::size_t runs = r.count("runs");
    for (std::size_t i = 0; i < runs; ++i) {
      const std::string row = r.line("a run");
      if (row.size() < 2 || row.compare(row.size() - 2, 2, "; ") != 0) r.fail("a run row must end in '; '");
      const auto values = splitOn(row, "; ");
      if (values.size() != names.size())
        r.fail("a run has " + std::to_string(values.size()) + " values for " + std::to_string(names.size()) + " columns");
      LogRun run;
      for (std::size_t c = 0; c < names.size(); ++c) run.columns.push_back({names[c], values[c]});
      planner.runs.push_back(std::move(run));
    }
    for (std::size_t i = 0, n = r.count("progress properties for each run"); i < n; ++i)
      planner.progress_names.push_back(r.line("a progress column"));
    if (r.count("runs") != runs) r.fail("the progress rows are not one per run");
    for (std::size_t i = 0; i < runs; ++i) {
      for (const auto& sample : splitOn(r.line("progress"), ";")) {
        if (sample.empty() || sample.back() != ',') r.fail("a progress sample must end in ','");
        auto values = splitOn(sample, ",");
        if (values.size() != planner.progress_names.size()) r.fail("a progress sample has the wrong size");
        planner.runs[i].progress.push_back(std::move(values));
      }
    }
    if (r.line("'.'") != ".") r.fail("expected '.' after the planner's runs");
    e.planners.push_back(std::move(planner));
  }
  return e;
}

}  // namespace hitmap::navigation
