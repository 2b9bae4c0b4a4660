#include "CliSupport.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace hitmap::cli {

Args::Args(const std::vector<std::string>& argv, const std::vector<std::string>& switches) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.rfind("--", 0) != 0 || a.size() == 2) {
      positionals_.push_back(a);
      continue;
    }
    const std::size_t eq = a.find('=');
    std::string flag = a, value;
    if (eq != std::string::npos) {
      flag = a.substr(0, eq);
      value = a.substr(eq + 1);
    } else if (std::find(switches.begin(), switches.end(), a) != switches.end()) {
      value = "true";
    } else {
      if (i + 1 >= argv.size()) throw UsageError("option " + a + " needs a value");
      value = argv[++i];
    }
    flags_[flag] = value;
    ordered_.emplace_back(flag, value);
  }
}

std::string Args::get(const std::string& flag, const std::string& fallback) const {
  const auto it = flags_.find(flag);
  return it == flags_.end() ? fallback : it->second;
}

std::string Args::require(const std::string& flag) const {
  const auto it = flags_.find(flag);
  if (it == flags_.end()) throw UsageError("missing required option " + flag);
  return it->second;
}

std::vector<std::string> Args::all(const std::string& flag) const {
  std::vector<std::string> out;
  for (const auto& [f, value] : ordered_)
    if (f == flag) out.push_back(value);
  return out;
}

long Args::getInteger(const std::string& flag, long fallback, long min_value) const {
  if (!has(flag)) return fallback;
  const std::string s = get(flag);
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size()) throw UsageError(flag + " '" + s + "' is not an integer");
  if (v < min_value) throw UsageError(flag + " must be >= " + std::to_string(min_value) + " (got " + s + ")");
  return v;
}

double Args::getPositive(const std::string& flag, double fallback) const {
  const double v = getDouble(flag, fallback);
  if (!(v > 0.0)) throw UsageError(flag + " '" + get(flag) + "' is not a positive number");
  return v;
}

double Args::getDouble(const std::string& flag, double fallback) const {
  const auto it = flags_.find(flag);
  if (it == flags_.end()) return fallback;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(it->second.c_str(), &end);
  if (it->second.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw UsageError("option " + flag + " must be a finite number, got '" + it->second + "'");
  return v;
}

void Args::requireKnown(const std::vector<std::string>& known) const {
  for (const auto& [flag, value] : flags_)
    if (std::find(known.begin(), known.end(), flag) == known.end()) throw UsageError("unknown option " + flag);
}

void printJson(const nlohmann::json& j) { std::cout << j.dump() << std::endl; }

}  // namespace hitmap::cli
