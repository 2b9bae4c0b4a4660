#include "hitmap/bench/Experiment.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "hitmap/common/Error.h"
#include "hitmap/navigation/RunConfig.h"

namespace hitmap::bench {

namespace {

namespace fs = std::filesystem;

int lineOf(const YAML::Node& n) { return n.Mark().is_null() ? 0 : n.Mark().line + 1; }

// Reads one experiment file, with the file and line in every message.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const {
    throw Error(fileError(file_, lineOf(at), what));
  }

  std::string scalar(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, "'" + key + "' must be a single value, not " + kind(n));
    return n.Scalar();
  }
  long integer(const YAML::Node& n, const std::string& key, long min_value) const {
    const std::string s = scalar(n, key);
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0') fail(n, "'" + key + "' must be an integer, got '" + s + "'");
    if (v < min_value) fail(n, "'" + key + "' must be >= " + std::to_string(min_value) + ", got " + s);
    return v;
  }
  double real(const YAML::Node& n, const std::string& key) const {
    const std::string s = scalar(n, key);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) fail(n, "'" + key + "' must be a finite number, got '" + s + "'");
    return v;
  }
  // A list of scalars (a single scalar is a list of one); never empty.
  std::vector<std::string> scalars(const YAML::Node& n, const std::string& key) const {
    std::vector<std::string> out;
    if (n.IsScalar()) return {n.Scalar()};
    if (!n.IsSequence()) fail(n, "'" + key + "' must be a value or a list of values, not " + kind(n));
    for (const auto& item : n) out.push_back(scalar(item, key + "[]"));
    if (out.empty()) fail(n, "'" + key + "' is an empty list");
    return out;
  }
  // key: value pairs of a `set:` map (nested maps joined by dots).
  void assignments(const YAML::Node& n, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out,
                   std::vector<int>* lines = nullptr) const {
    if (!n.IsMap()) fail(n, "'" + (prefix.empty() ? std::string("set") : prefix) + "' must be a map of key: value");
    for (const auto& kv : n) {
      const YAML::Node k = kv.first, v = kv.second;
      const std::string key = prefix.empty() ? k.Scalar() : prefix + "." + k.Scalar();
      if (v.IsMap()) {
        assignments(v, key, out, lines);
        continue;
      }
      out.emplace_back(key, scalar(v, key));
      if (lines) lines->push_back(lineOf(k));
    }
  }
  void onlyKeys(const YAML::Node& map, const std::set<std::string>& known, const std::string& where) const {
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    for (const auto& kv : map)
      if (!known.count(kv.first.Scalar()))
        fail(kv.first, "unknown key '" + kv.first.Scalar() + "' in " + where + " (known: " + list + ")");
  }
  // A relative path is relative to the experiment file's folder, made absolute (a run's command must not depend
  // on the directory bench was started from: resume compares it). scene: URIs and absolute paths stay as they are.
  std::string resolve(const std::string& path) const {
    if (path.rfind("scene:", 0) == 0 || fs::path(path).is_absolute()) return path;
    return fs::absolute(fs::path(file_).parent_path() / path).lexically_normal().string();
  }
  static std::string kind(const YAML::Node& n) {
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a map";
    if (n.IsNull()) return "nothing";
    return "'" + n.Scalar() + "'";
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// A name from free text (fileSafe), without leading '.' or '_' (no hidden folders), "world" when nothing is left.
std::string safeName(const std::string& text) {
  std::string s = fileSafe(text);
  while (!s.empty() && (s.front() == '.' || s.front() == '_')) s.erase(s.begin());
  return s.empty() ? "world" : s;
}

std::vector<double> numbers(const Reader& r, const YAML::Node& n, const std::string& key, std::size_t min_n,
                            std::size_t max_n) {
  if (!n.IsSequence() || n.size() < min_n || n.size() > max_n)
    r.fail(n, "'" + key + "' must be a list of " + std::to_string(min_n) +
                  (max_n > min_n ? " or " + std::to_string(max_n) : std::string()) + " numbers");
  std::vector<double> v;
  for (const auto& item : n) v.push_back(r.real(item, key));
  return v;
}

// [a, b, c] or {first: F, count: N} as integers >= min_value.
std::vector<long> integerList(const Reader& r, const YAML::Node& n, const std::string& key, long min_value) {
  std::vector<long> out;
  if (n.IsMap()) {
    r.onlyKeys(n, {"first", "count"}, "'" + key + "'");
    if (!n["first"] || !n["count"]) r.fail(n, "'" + key + "' as a map needs first and count");
    const long first = r.integer(n["first"], key + ".first", min_value);
    const long count = r.integer(n["count"], key + ".count", 1);
    // A few bytes must not ask for billions of entries (memory) or run past the largest integer (overflow).
    constexpr long kMaxCount = 100000;
    if (count > kMaxCount)
      r.fail(n["count"],
             "'" + key + ".count' must be at most " + std::to_string(kMaxCount) + ", got " + std::to_string(count));
    if (first > std::numeric_limits<long>::max() - count)
      r.fail(n["first"], "'" + key + "' runs past the largest integer (first " + std::to_string(first) + ", count " +
                             std::to_string(count) + ")");
    for (long i = 0; i < count; ++i) out.push_back(first + i);
    return out;
  }
  if (n.IsScalar()) return {r.integer(n, key, min_value)};
  if (!n.IsSequence() || n.size() == 0) r.fail(n, "'" + key + "' must be a list of integers or {first, count}");
  for (const auto& item : n) out.push_back(r.integer(item, key, min_value));
  return out;
}

}  // namespace

std::string plannerGroup(const PlannerEntry& p) { return navigation::plannerKeyPrefix(p.name); }

Experiment loadExperiment(const std::string& path) {
  if (!fs::is_regular_file(path)) throw Error(fileError(path, "cannot read the experiment file (no such file)"));
  const Reader r(path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(fileError(path, e.mark.line + 1, "malformed YAML: " + e.msg));
  }
  if (!root.IsMap()) r.fail(root, "an experiment file is a map (name, worlds, planners, ...)");
  r.onlyKeys(root, {"name", "description", "profile", "max_frames", "seeds", "config", "set", "worlds", "planners", "grid"},
             "the experiment");
  Experiment e;
  e.file = path;
  if (!root["name"]) r.fail(root, "the experiment needs a 'name'");
  e.name = r.scalar(root["name"], "name");
  if (e.name.empty() || safeName(e.name) != e.name)
    r.fail(root["name"], "'name' must be letters, digits, '.', '_', '-' (it names files), got '" + e.name + "'");
  if (root["description"]) e.description = r.scalar(root["description"], "description");
  if (root["profile"]) {
    e.profile = r.scalar(root["profile"], "profile");
    if (e.profile != "sim" && e.profile != "real") r.fail(root["profile"], "'profile' must be sim or real, got '" + e.profile + "'");
  }
  if (root["max_frames"]) e.max_frames = static_cast<int>(r.integer(root["max_frames"], "max_frames", 1));
  if (root["seeds"]) {
    e.seeds.clear();
    std::set<long> seen;
    for (long s : integerList(r, root["seeds"], "seeds", 0)) {
      if (!seen.insert(s).second) r.fail(root["seeds"], "seed " + std::to_string(s) + " is listed twice");
      e.seeds.push_back(static_cast<std::uint64_t>(s));
    }
  }
  if (root["config"])
    for (const auto& f : r.scalars(root["config"], "config")) {
      const std::string resolved = r.resolve(f);
      if (!fs::is_regular_file(resolved)) r.fail(root["config"], "config file '" + f + "' not found");
      e.config_files.push_back(resolved);
    }
  if (root["set"]) r.assignments(root["set"], "", e.sets, &e.set_lines);

  if (!root["worlds"] || !root["worlds"].IsSequence() || root["worlds"].size() == 0)
    r.fail(root["worlds"] ? root["worlds"] : root, "the experiment needs 'worlds': a non-empty list");
  std::set<std::string> world_ids;
  for (const auto& w : root["worlds"]) {
    WorldEntry base;
    base.line = lineOf(w);
    std::string name;
    std::vector<long> queries;
    if (w.IsScalar()) {
      base.uri = w.Scalar();
    } else if (w.IsMap()) {
      r.onlyKeys(w, {"world", "name", "start", "goal", "via", "scen", "queries"}, "a world");
      if (!w["world"]) r.fail(w, "a world entry needs 'world' (a file or scene:NAME)");
      base.uri = r.scalar(w["world"], "world");
      if (w["name"]) name = r.scalar(w["name"], "name");
      if (w["start"]) base.start = numbers(r, w["start"], "start", 2, 3);
      if (w["goal"]) base.goal = numbers(r, w["goal"], "goal", 2, 2);
      if (base.start.has_value() != base.goal.has_value()) r.fail(w, "a world entry gives both start and goal or neither");
      if (w["via"]) {
        if (!w["via"].IsSequence() || w["via"].size() == 0) r.fail(w["via"], "'via' must be a list of [x, y] points");
        for (const auto& point : w["via"]) base.via.push_back(numbers(r, point, "via[]", 2, 2));
      }
      if (w["scen"]) {
        base.scen = r.resolve(r.scalar(w["scen"], "scen"));
        if (!fs::is_regular_file(base.scen)) r.fail(w["scen"], "scenario file '" + w["scen"].Scalar() + "' not found");
        queries = w["queries"] ? integerList(r, w["queries"], "queries", 0) : std::vector<long>{0};
      } else if (w["queries"]) {
        r.fail(w["queries"], "'queries' needs 'scen' (a Moving AI scenario file)");
      }
      if (base.start && !base.scen.empty()) r.fail(w, "a world entry gives start/goal or scen, not both");
    } else {
      r.fail(w, "a world is a URI or a map with 'world', not " + Reader::kind(w));
    }
    if (base.uri.empty()) r.fail(w, "empty world");
    base.uri = r.resolve(base.uri);
    const std::string stem = name.empty() ? safeName(fs::path(base.uri.rfind("scene:", 0) == 0 ? base.uri.substr(6) : base.uri)
                                                        .filename().string()) : name;
    if (safeName(stem) != stem) r.fail(w, "world name '" + stem + "' must be letters, digits, '.', '_', '-', '=', '+'");
    const std::vector<long> each = queries.empty() ? std::vector<long>{-1} : queries;
    for (long q : each) {
      WorldEntry entry = base;
      entry.query = static_cast<int>(q);
      entry.id = q < 0 ? stem : stem + "_q" + std::to_string(q);
      if (!world_ids.insert(entry.id).second)
        r.fail(w, "two worlds have the id '" + entry.id + "'; give one a 'name'");
      e.worlds.push_back(std::move(entry));
    }
  }

  if (!root["planners"] || !root["planners"].IsSequence() || root["planners"].size() == 0)
    r.fail(root["planners"] ? root["planners"] : root, "the experiment needs 'planners': a non-empty list");
  std::set<std::string> labels;
  for (const auto& p : root["planners"]) {
    PlannerEntry entry;
    entry.line = lineOf(p);
    if (p.IsScalar()) {
      entry.name = p.Scalar();
    } else if (p.IsMap()) {
      r.onlyKeys(p, {"name", "label", "set"}, "a planner");
      if (!p["name"]) r.fail(p, "a planner entry needs 'name'");
      entry.name = r.scalar(p["name"], "name");
      if (p["label"]) entry.label = r.scalar(p["label"], "label");
      if (p["set"]) r.assignments(p["set"], "", entry.sets);
    } else {
      r.fail(p, "a planner is a name or a map with 'name', not " + Reader::kind(p));
    }
    if (entry.label.empty()) entry.label = safeName(entry.name);
    if (safeName(entry.label) != entry.label)
      r.fail(p, "planner label '" + entry.label + "' must be letters, digits, '.', '_', '-'");
    if (!labels.insert(entry.label).second)
      r.fail(p, "two planners have the label '" + entry.label + "'; give one a 'label'");
    e.planners.push_back(std::move(entry));
  }

  if (root["grid"]) {
    if (!root["grid"].IsMap()) r.fail(root["grid"], "'grid' must be a map of key: [values]");
    std::set<std::string> keys;
    for (const auto& kv : root["grid"]) {
      GridAxis axis;
      axis.key = kv.first.Scalar();
      axis.line = lineOf(kv.first);
      axis.values = r.scalars(kv.second, "grid." + axis.key);
      if (!keys.insert(axis.key).second) r.fail(kv.first, "grid key '" + axis.key + "' given twice");
      std::set<std::string> distinct(axis.values.begin(), axis.values.end());
      if (distinct.size() != axis.values.size()) r.fail(kv.second, "grid key '" + axis.key + "' lists a value twice");
      e.grid.push_back(std::move(axis));
    }
  }
  return e;
}

std::string fileSafe(const std::string& text) {
  std::string s = text;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '=' || c == '-' || c == '+'))
      c = '_';
  return s;
}

}  // namespace hitmap::bench
