#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/world/World.h"

namespace hitmap::cli {

// Bad usage (unknown flag, missing argument): exit code 2, like hitmap::Error.
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& m) : std::runtime_error(m) {}
};

// Command-line arguments after the subcommand: positionals and --flag value pairs (or --flag=value).
// Flags named in `switches` take no value. Unknown flags are refused by requireKnown(). A flag given more
// than once keeps its last value for get(); all() returns every value in order (--set k=v --set k2=v2).
class Args {
 public:
  Args(const std::vector<std::string>& argv, const std::vector<std::string>& switches = {});

  const std::vector<std::string>& positionals() const { return positionals_; }
  bool has(const std::string& flag) const { return flags_.count(flag) != 0; }
  std::string get(const std::string& flag, const std::string& fallback = "") const;
  std::string require(const std::string& flag) const;
  std::vector<std::string> all(const std::string& flag) const;
  double getDouble(const std::string& flag, double fallback) const;
  // An integer flag, at least min_value; UsageError naming the flag otherwise.
  long getInteger(const std::string& flag, long fallback, long min_value) const;
  // A finite number > 0; UsageError naming the flag otherwise.
  double getPositive(const std::string& flag, double fallback) const;
  void requireKnown(const std::vector<std::string>& known) const;

 private:
  std::vector<std::string> positionals_;
  std::map<std::string, std::string> flags_;
  std::vector<std::pair<std::string, std::string>> ordered_;  // every (flag, value) as given
};

// Loads the world at uri; with --scen FILE.scen its queries become the scenario's, query --query K (default 0)
// first. UsageError for --query without --scen; hitmap::Error naming the file for a K the file does not have.
world::World loadWorldWithQueries(const Args& args, const std::string& uri);

// Prints the command's result: the JSON object as the last line on stdout.
void printJson(const nlohmann::json& j);

using Command = int (*)(const std::vector<std::string>& args);

// Subcommands, defined in their own files.
int worldCommand(const std::vector<std::string>& args);
int snapshotCommand(const std::vector<std::string>& args);
int mappingBenchCommand(const std::vector<std::string>& args);
int queryBenchCommand(const std::vector<std::string>& args);
int navigateCommand(const std::vector<std::string>& args);
int benchCommand(const std::vector<std::string>& args);

}  // namespace hitmap::cli
