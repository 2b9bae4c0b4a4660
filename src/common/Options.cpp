#include "hitmap/common/Options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "hitmap/common/Error.h"

namespace hitmap {

Options Options::parse(const std::string& query, const std::string& context) {
  Options options(context);
  std::size_t begin = 0;
  while (begin < query.size()) {
    std::size_t end = query.find('&', begin);
    if (end == std::string::npos) end = query.size();
    const std::string item = query.substr(begin, end - begin);
    if (!item.empty()) {
      const std::size_t eq = item.find('=');
      if (eq == std::string::npos || eq == 0)
        throw Error(context + ": option '" + item + "' is not of the form key=value");
      options.set(item.substr(0, eq), item.substr(eq + 1));
    }
    begin = end + 1;
  }
  return options;
}

const std::string* Options::lookup(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) return nullptr;
  used_.insert(key);
  return &it->second;
}

double Options::getDouble(const std::string& key, double fallback) const {
  const std::string* text = lookup(key);
  if (!text) return fallback;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text->c_str(), &end);
  if (text->empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value))
    throw Error(context_ + ": option '" + key + "' must be a finite number, got '" + *text + "'");
  return value;
}

int Options::getInt(const std::string& key, int fallback) const {
  const std::string* text = lookup(key);
  if (!text) return fallback;
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text->c_str(), &end, 10);
  if (text->empty() || *end != '\0' || errno == ERANGE || value < -2147483647L || value > 2147483647L)
    throw Error(context_ + ": option '" + key + "' must be an integer, got '" + *text + "'");
  return static_cast<int>(value);
}

bool Options::getBool(const std::string& key, bool fallback) const {
  const std::string* text = lookup(key);
  if (!text) return fallback;
  if (*text == "1" || *text == "true" || *text == "yes") return true;
  if (*text == "0" || *text == "false" || *text == "no") return false;
  throw Error(context_ + ": option '" + key + "' must be true or false, got '" + *text + "'");
}

std::string Options::getString(const std::string& key, const std::string& fallback) const {
  const std::string* text = lookup(key);
  return text ? *text : fallback;
}

void Options::requireAllUsed() const {
  std::string unknown;
  for (const auto& [key, value] : values_) {
    if (used_.count(key)) continue;
    unknown += (unknown.empty() ? "'" : ", '") + key + "'";
  }
  if (!unknown.empty()) throw Error(context_ + ": unknown option " + unknown);
}

}  // namespace hitmap
