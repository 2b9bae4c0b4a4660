#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace hitmap {

// String key=value options, as given after '?' in a world URI (`maze.map?cell_size=0.5&seed=3`) or by
// `--set k=v`. Typed getters throw hitmap::Error naming the key and the context; requireAllUsed() refuses
// keys nobody asked for, so a typo never passes unnoticed.
class Options {
 public:
  Options() = default;
  // context names where the options came from ("scene:bugtrap", "maze.map"); it prefixes every message.
  explicit Options(std::string context) : context_(std::move(context)) {}

  // Parses "a=1&b=2" (empty string: no options).
  static Options parse(const std::string& query, const std::string& context);

  void set(const std::string& key, const std::string& value) { values_[key] = value; }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  const std::string& context() const { return context_; }

  double getDouble(const std::string& key, double fallback) const;
  int getInt(const std::string& key, int fallback) const;
  bool getBool(const std::string& key, bool fallback) const;
  std::string getString(const std::string& key, const std::string& fallback) const;

  // Throws if a key was never read by a getter.
  void requireAllUsed() const;

 private:
  const std::string* lookup(const std::string& key) const;

  std::string context_;
  std::map<std::string, std::string> values_;
  mutable std::set<std::string> used_;
};

}  // namespace hitmap
