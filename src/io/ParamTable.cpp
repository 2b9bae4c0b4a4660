#include "hitmap/io/ParamTable.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <type_traits>

#include "hitmap/common/Error.h"

namespace hitmap::io {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::vector<std::string> segments(const std::string& key) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t dot = key.find('.', begin);
    out.push_back(key.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin));
    if (dot == std::string::npos) return out;
    begin = dot + 1;
  }
}

bool validKey(const std::string& key) {
  for (const auto& s : segments(key)) {
    if (s.empty()) return false;
    for (char c : s)
      if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_'))
        return false;
  }
  return true;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// The shortest text that reads back as the same double ("5.0", "0.1", "1.3439035240356338").
std::string formatDouble(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (std::isnan(v)) return ".nan";
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  // Plain decimals read better than exponents for the magnitudes parameters have (10000.0, not 1e+04).
  if (s.find('e') != std::string::npos && std::abs(v) >= 1e-4 && std::abs(v) < 1e15) {
    for (int decimals = 0; decimals <= 20; ++decimals) {
      std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
    s = buf;
  }
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

// A string as YAML: plain when it cannot be mistaken for another type, double-quoted otherwise.
std::string formatString(const std::string& s) {
  static const char* const kReserved[] = {"true", "false", "yes", "no", "on", "off", "y", "n", "null", "~"};
  bool plain = !s.empty() && (std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_');
  for (char c : s)
    plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/');
  for (const char* r : kReserved) plain = plain && lower(s) != r;
  if (plain) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

int lineOf(const YAML::Node& node) { return node.Mark().is_null() ? 0 : node.Mark().line + 1; }

std::string kindOf(const YAML::Node& node) {
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  if (node.IsNull()) return "nothing (null)";
  return "'" + node.Scalar() + "'";
}

}  // namespace

// --- Binding ------------------------------------------------------------------------------------------------

std::string ParamTable::join(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

void ParamTable::addEntry(Entry entry) {
  const std::string& key = entry.key;
  if (!validKey(key))
    throw Error("ParamTable: key '" + key + "' is not dotted lower-case names ([a-z0-9_]+ joined by '.')");
  if (std::visit([](auto* p) { return p == nullptr; }, entry.field))
    throw Error("ParamTable: key '" + key + "' is bound to a null field");
  if (find(key)) throw Error("ParamTable: key '" + key + "' is bound twice");
  if (isGroup(key)) throw Error("ParamTable: key '" + key + "' is already a group (" + groupMembers(key) + ")");
  for (const auto& e : entries_)
    if (key.rfind(e.key + ".", 0) == 0)
      throw Error("ParamTable: key '" + key + "' would make the key '" + e.key + "' a group");
  entries_.push_back(std::move(entry));
}

void ParamTable::add(const std::string& key, double* field, const std::string& doc, NonFinite non_finite) {
  addEntry({key, field, doc, non_finite, {}});
}
void ParamTable::add(const std::string& key, int* field, const std::string& doc) {
  addEntry({key, field, doc, NonFinite::Refuse, {}});
}
void ParamTable::add(const std::string& key, std::size_t* field, const std::string& doc) {
  addEntry({key, field, doc, NonFinite::Refuse, {}});
}
void ParamTable::add(const std::string& key, bool* field, const std::string& doc) {
  addEntry({key, field, doc, NonFinite::Refuse, {}});
}
void ParamTable::add(const std::string& key, std::string* field, const std::string& doc) {
  addEntry({key, field, doc, NonFinite::Refuse, {}});
}
void ParamTable::addChoice(const std::string& key, std::string* field, const std::vector<std::string>& allowed,
                           const std::string& doc) {
  if (allowed.empty()) throw Error("ParamTable: choice '" + key + "' has no allowed values");
  if (field && std::find(allowed.begin(), allowed.end(), *field) == allowed.end())
    throw Error("ParamTable: choice '" + key + "' holds '" + *field + "', not one of its allowed values");
  addEntry({key, field, doc, NonFinite::Refuse, allowed});
}

// --- Lookup ---------------------------------------------------------------------------------------------------

const ParamTable::Entry* ParamTable::find(const std::string& key) const {
  for (const auto& e : entries_)
    if (e.key == key) return &e;
  return nullptr;
}

bool ParamTable::isGroup(const std::string& key) const {
  for (const auto& e : entries_)
    if (e.key.rfind(key + ".", 0) == 0) return true;
  return false;
}

std::string ParamTable::groupMembers(const std::string& group) const {
  std::string out;
  int shown = 0, more = 0;
  for (const auto& e : entries_) {
    if (e.key.rfind(group + ".", 0) != 0) continue;
    if (shown < 3) {
      out += (shown++ ? ", " : "") + e.key;
    } else {
      ++more;
    }
  }
  return more ? out + ", ... " + std::to_string(more) + " more" : out;
}

// "unknown key 'k' (did you mean 'x'?)": a key that ends in the unknown one wins, its group left out or its
// dots read as underscores (a user who wrote `size_m` means `elevation.size_m`, `robot.radius_m` may mean
// `inflation.robot_radius_m`); otherwise the smallest edit distance.
std::string ParamTable::unknownKey(const std::string& key) const {
  std::string what = "unknown key '" + key + "'";
  if (entries_.empty()) return what + " (no keys are defined)";
  std::string underscored = key;
  std::replace(underscored.begin(), underscored.end(), '.', '_');
  const auto endsIn = [](const std::string& k, const std::string& tail) {
    return k.size() > tail.size() && k.compare(k.size() - tail.size(), tail.size(), tail) == 0 &&
           k[k.size() - tail.size() - 1] == '.';
  };
  const Entry* best = nullptr;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& e : entries_) {
    const std::size_t d = endsIn(e.key, key) ? 0 : endsIn(e.key, underscored) ? 1 : editDistance(key, e.key) + 2;
    if (d < best_distance) {
      best = &e;
      best_distance = d;
    }
  }
  return what + " (did you mean '" + best->key + "'?)";
}

std::vector<std::string> ParamTable::keys() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e.key);
  return out;
}

bool ParamTable::assigned(const std::string& key) const { return assigned_.count(key) != 0; }

bool ParamTable::has(const std::string& key) const { return find(key) != nullptr; }

std::string ParamTable::value(const std::string& key) const {
  const Entry* e = find(key);
  if (!e) throw Error("ParamTable: " + unknownKey(key));
  return text(*e);
}

// --- Typing -------------------------------------------------------------------------------------------------

std::string ParamTable::expected(const Entry& e) {
  if (std::holds_alternative<double*>(e.field))
    return e.non_finite == NonFinite::AllowInfinity ? "expected a number or +-inf" : "expected a number";
  if (std::holds_alternative<int*>(e.field)) return "expected an integer";
  if (std::holds_alternative<std::size_t*>(e.field)) return "expected an integer >= 0";
  if (std::holds_alternative<bool*>(e.field)) return "expected true or false";
  if (e.allowed.empty()) return "expected a string";
  std::string list;
  for (const auto& a : e.allowed) list += (list.empty() ? "" : ", ") + a;
  return "expected one of " + list;
}

bool ParamTable::parse(const Entry& e, const std::string& s, Value& out, std::string& what) {
  const auto fail = [&](const std::string& message) {
    what = message;
    return false;
  };
  const std::string got = ", got '" + s + "'";
  if (std::holds_alternative<double*>(e.field)) {
    const bool allow_inf = e.non_finite == NonFinite::AllowInfinity;
    const std::string non_finite = (allow_inf ? "expected a number or +-inf" : "expected a finite number") + got;
    std::string body = lower(s);
    const bool negative = !body.empty() && body[0] == '-';
    if (!body.empty() && (body[0] == '-' || body[0] == '+')) body.erase(0, 1);
    if (body == ".inf" || body == "inf" || body == "infinity") {
      if (!allow_inf) return fail(non_finite);
      out = negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
      return true;
    }
    if (body == ".nan") return fail(non_finite);
    if (s.empty() || std::isspace(static_cast<unsigned char>(s[0]))) return fail(expected(e) + got);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (*end != '\0') return fail(expected(e) + got);
    if (std::isnan(v) || (std::isinf(v) && errno != ERANGE && !allow_inf)) return fail(non_finite);
    if (errno == ERANGE) return fail("the number '" + s + "' is out of the range of a double");
    out = v;
    return true;
  }
  if (std::holds_alternative<int*>(e.field) || std::holds_alternative<std::size_t*>(e.field)) {
    const bool is_size = std::holds_alternative<std::size_t*>(e.field);
    const std::size_t first = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
    if (first == s.size()) return fail(expected(e) + got);
    for (std::size_t i = first; i < s.size(); ++i)
      if (!std::isdigit(static_cast<unsigned char>(s[i]))) return fail(expected(e) + got);
    errno = 0;
    if (is_size) {
      // strtoull would wrap "-1" around; "-0" is zero.
      if (s[0] == '-' && s.find_first_not_of('0', 1) != std::string::npos) return fail(expected(e) + got);
      const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
      if (errno == ERANGE || v > std::numeric_limits<std::size_t>::max())
        return fail("the integer " + s + " is out of range (0 to " +
                    std::to_string(std::numeric_limits<std::size_t>::max()) + ")");
      out = static_cast<std::size_t>(v);
      return true;
    }
    const long long v = std::strtoll(s.c_str(), nullptr, 10);
    if (errno == ERANGE || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      return fail("the integer " + s + " is out of range (" + std::to_string(std::numeric_limits<int>::min()) + " to " +
                  std::to_string(std::numeric_limits<int>::max()) + ")");
    out = static_cast<int>(v);
    return true;
  }
  if (std::holds_alternative<bool*>(e.field)) {
    const std::string b = lower(s);
    if (b == "true" || b == "yes" || b == "on" || b == "1") {
      out = true;
      return true;
    }
    if (b == "false" || b == "no" || b == "off" || b == "0") {
      out = false;
      return true;
    }
    return fail(expected(e) + got);
  }
  if (!e.allowed.empty() && std::find(e.allowed.begin(), e.allowed.end(), s) == e.allowed.end())
    return fail(expected(e) + got);
  out = s;
  return true;
}

void ParamTable::assign(const Entry& e, const Value& v) {
  assigned_.insert(e.key);
  std::visit(
      [&v](auto* field) {
        using T = std::remove_pointer_t<decltype(field)>;
        *field = std::get<T>(v);
      },
      e.field);
}

std::string ParamTable::text(const Entry& e) {
  if (const auto* d = std::get_if<double*>(&e.field)) return formatDouble(**d);
  if (const auto* i = std::get_if<int*>(&e.field)) return std::to_string(**i);
  if (const auto* z = std::get_if<std::size_t*>(&e.field)) return std::to_string(**z);
  if (const auto* b = std::get_if<bool*>(&e.field)) return **b ? "true" : "false";
  return formatString(*std::get<std::string*>(e.field));
}

// --- Sources ------------------------------------------------------------------------------------------------

void ParamTable::set(const std::string& assignment) {
  const std::string where = "--set '" + assignment + "'";
  if (trim(assignment).empty()) throw Error(where + ": expected key=value, got nothing");
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos) throw Error(where + ": expected key=value (no '=')");
  const std::string key = trim(assignment.substr(0, eq));
  const std::string value = trim(assignment.substr(eq + 1));
  if (key.empty()) throw Error(where + ": the key before '=' is empty");
  const Entry* e = find(key);
  if (!e) {
    if (isGroup(key))
      throw Error(where + ": '" + key + "' is a group of keys (" + groupMembers(key) + "); set one of them");
    throw Error(where + ": " + unknownKey(key));
  }
  Value v;
  std::string what;
  if (!parse(*e, value, v, what)) throw Error(where + ": " + key + ": " + what);
  assign(*e, v);
}

void ParamTable::loadYaml(const std::string& path) {
  if (path.empty()) throw Error("the config file name is empty");
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(fileError(path, "cannot open the config file (no such file)"));
  if (std::filesystem::is_directory(path, ec)) throw Error(fileError(path, "is a directory, not a config file"));
  std::ifstream in(path);
  if (!in) throw Error(fileError(path, "cannot open the config file (unreadable)"));
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(in);
  } catch (const YAML::Exception& e) {
    if (e.mark.is_null()) throw Error(fileError(path, "malformed YAML: " + e.msg));
    throw Error(fileError(path, e.mark.line + 1, "malformed YAML: " + e.msg));
  }
  if (docs.size() > 1) throw Error(fileError(path, lineOf(docs[1]), "more than one YAML document (one map of keys)"));
  if (docs.empty() || docs[0].IsNull()) return;
  const YAML::Node& root = docs[0];
  if (!root.IsMap())
    throw Error(fileError(path, lineOf(root), "expected a map of keys (key: value) at the top, got " + kindOf(root)));

  std::vector<Assignment> pending;
  std::map<std::string, int> given;  // full key -> line: the same key nested and dotted counts twice
  // Walks one map whose keys sit under `prefix`.
  const auto walk = [&](const auto& self, const YAML::Node& map, const std::string& prefix) -> void {
    std::map<std::string, int> seen;
    for (const auto& pair : map) {
      const YAML::Node k = pair.first, v = pair.second;  // copies: yaml-cpp's iterator yields temporaries
      const int key_line = lineOf(k);
      const int value_line = v.IsNull() || v.Mark().is_null() ? key_line : lineOf(v);  // a null sits at the next token
      if (!k.IsScalar()) throw Error(fileError(path, key_line, "a key must be a name, got " + kindOf(k)));
      const std::string name = k.Scalar();
      const std::string full = join(prefix, name);
      if (!seen.emplace(name, key_line).second)
        throw Error(fileError(path, key_line,
                              "duplicate key '" + full + "' (first given on line " + std::to_string(seen[name]) + ")"));
      if (const Entry* e = find(full)) {
        const auto [first, fresh] = given.emplace(full, key_line);
        if (!fresh)
          throw Error(
              fileError(path, key_line,
                        "duplicate key '" + full + "' (first given on line " + std::to_string(first->second) + ")"));
        Value value;
        std::string what;
        if (!v.IsScalar()) throw Error(fileError(path, value_line, full + ": " + expected(*e) + ", got " + kindOf(v)));
        if (!parse(*e, v.Scalar(), value, what)) throw Error(fileError(path, value_line, full + ": " + what));
        pending.push_back({e, std::move(value)});
      } else if (isGroup(full)) {
        if (v.IsNull()) continue;  // an empty group: every key commented out
        if (!v.IsMap())
          throw Error(fileError(
              path, value_line,
              "'" + full + "' is a group of keys (" + groupMembers(full) + "): expected a map, got " + kindOf(v)));
        self(self, v, full);
      } else {
        throw Error(fileError(path, key_line, unknownKey(full)));
      }
    }
  };
  walk(walk, root, "");
  for (const auto& a : pending) assign(*a.entry, a.value);
}

// --- Output -------------------------------------------------------------------------------------------------

std::string ParamTable::listing() const {
  // Groups in the order of their first key; each line "indent name: value", the comments aligned.
  struct Node {
    std::string name;
    const Entry* entry = nullptr;
    std::vector<Node> children;
  };
  Node root;
  for (const auto& e : entries_) {
    Node* node = &root;
    for (const auto& s : segments(e.key)) {
      auto it = std::find_if(node->children.begin(), node->children.end(), [&](const Node& n) { return n.name == s; });
      if (it == node->children.end()) {
        node->children.push_back({s, nullptr, {}});
        it = node->children.end() - 1;
      }
      node = &*it;
    }
    node->entry = &e;
  }
  std::vector<std::pair<std::string, std::string>> lines;  // text, comment
  const auto emit = [&](const auto& self, const Node& node, int depth) -> void {
    for (const auto& child : node.children) {
      const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
      if (!child.entry) {
        lines.emplace_back(indent + child.name + ":", "");
        self(self, child, depth + 1);
        continue;
      }
      std::string comment = child.entry->doc;
      std::replace(comment.begin(), comment.end(), '\n', ' ');
      if (!child.entry->allowed.empty()) {
        std::string list;
        for (const auto& a : child.entry->allowed) list += (list.empty() ? "" : " | ") + a;
        comment += (comment.empty() ? "" : " ") + std::string("(") + list + ")";
      }
      lines.emplace_back(indent + child.name + ": " + text(*child.entry), comment);
    }
  };
  emit(emit, root, 0);
  std::size_t width = 0;
  for (const auto& [t, c] : lines)
    if (!c.empty()) width = std::max(width, std::min<std::size_t>(t.size(), 44));
  std::string out;
  for (const auto& [t, c] : lines) {
    out += t;
    if (!c.empty()) out += std::string(t.size() < width ? width - t.size() : 0, ' ') + "  # " + c;
    out += "\n";
  }
  return out;
}

nlohmann::json ParamTable::toJson() const {
  nlohmann::json root = nlohmann::json::object();
  for (const auto& e : entries_) {
    const auto parts = segments(e.key);
    nlohmann::json* node = &root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) node = &(*node)[parts[i]];
    nlohmann::json& leaf = (*node)[parts.back()];
    std::visit(
        [&leaf](auto* field) {
          using T = std::remove_pointer_t<decltype(field)>;
          if constexpr (std::is_same_v<T, double>) {
            if (std::isinf(*field))
              leaf = *field > 0 ? "inf" : "-inf";
            else
              leaf = *field;
          } else {
            leaf = *field;
          }
        },
        e.field);
  }
  return root;
}

}  // namespace hitmap::io
