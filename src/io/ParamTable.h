#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace hitmap::io {

// Dotted keys bound to the fields of Params structs (DESIGN 4: the YAML keys are the field names), so a YAML
// file or `--set key=value` can change them and a run can list and echo them.
//
// Keys are lower-case segments joined by dots ("elevation.size_m"); a YAML file gives them as nested maps
// (`elevation: {size_m: 5.0}`), as dotted keys (`elevation.size_m: 5.0`) or both. The table only types the
// values (a number, an integer in range, true/false, one of a list); whether a value makes sense is for the
// component's constructor to say, which already throws naming the field. Every error is a hitmap::Error
// whose message starts with "FILE:LINE:" (YAML) or "--set 'TEXT':" and names the key.
//
// Life cycle: built by whoever owns the Params structs (a command), one bindParams(table, prefix, params) per
// struct; loadYaml() and set() then write the fields in the order they are called (later wins), listing()
// and toJson() read them. The fields must outlive the table. A failed loadYaml() or set() changes nothing.
class ParamTable {
 public:
  enum class NonFinite {
    Refuse,         // only finite numbers
    AllowInfinity,  // also +-inf (YAML .inf / -.inf, or inf); NaN is refused for every field
  };

  // Each add() binds one field under its full key and throws hitmap::Error for a malformed key, a key bound
  // twice, a key that is also a group of other keys ("a" and "a.b"), or a null field.
  void add(const std::string& key, double* field, const std::string& doc, NonFinite non_finite = NonFinite::Refuse);
  void add(const std::string& key, int* field, const std::string& doc);
  void add(const std::string& key, std::size_t* field, const std::string& doc);
  void add(const std::string& key, bool* field, const std::string& doc);
  void add(const std::string& key, std::string* field, const std::string& doc);
  // A string field that takes one of `allowed` (an enum-like choice).
  void addChoice(const std::string& key, std::string* field, const std::vector<std::string>& allowed,
                 const std::string& doc);

  // prefix + "." + name, or name alone for an empty prefix.
  static std::string join(const std::string& prefix, const std::string& name);

  // Applies a YAML file: a map at the top (an empty file changes nothing), nested maps for groups. Refuses
  // (naming FILE:LINE and the key) a missing or unreadable file, malformed YAML, more than one document, an
  // unknown key (suggesting the closest known one), a key given twice, a list or map where a value is
  // expected, a scalar where a group is expected, and values of the wrong type.
  void loadYaml(const std::string& path);

  // Applies one "key=value" (spaces around either are trimmed), as `--set` gives it.
  void set(const std::string& assignment);

  // Keys in the order they were added.
  std::vector<std::string> keys() const;
  bool has(const std::string& key) const;
  // set() or loadYaml() gave the key a value (whatever it is; the bound field's own default does not count).
  bool assigned(const std::string& key) const;
  // The field's current value as listing() writes it (throws for an unknown key).
  std::string value(const std::string& key) const;

  // The current values as a YAML file that loadYaml() reads back to the same values: nested maps in the
  // order groups were first added, one key per line with its doc (and its choices) as a comment.
  std::string listing() const;

  // The current values as nested JSON objects; +-inf (which JSON lacks) as the strings "inf" / "-inf",
  // which loadYaml() accepts, so the JSON text itself is a config file that reproduces the values.
  nlohmann::json toJson() const;

 private:
  using Field = std::variant<double*, int*, std::size_t*, bool*, std::string*>;
  using Value = std::variant<double, int, std::size_t, bool, std::string>;
  struct Entry {
    std::string key;
    Field field;
    std::string doc;
    NonFinite non_finite = NonFinite::Refuse;
    std::vector<std::string> allowed;  // non-empty for a choice
  };
  struct Assignment {
    const Entry* entry;
    Value value;
  };

  void addEntry(Entry entry);
  const Entry* find(const std::string& key) const;
  bool isGroup(const std::string& key) const;
  std::string groupMembers(const std::string& group) const;
  std::string unknownKey(const std::string& key) const;
  // "expected a number", "expected one of a, b", ... for the entry's type.
  static std::string expected(const Entry& e);
  // Parses text for the entry; on failure returns false and sets `what` ("expected a number, got 'abc'").
  static bool parse(const Entry& e, const std::string& text, Value& out, std::string& what);
  void assign(const Entry& e, const Value& v);
  static std::string text(const Entry& e);

  std::vector<Entry> entries_;
  std::set<std::string> assigned_;  // keys a set() or loadYaml() gave a value
};

}  // namespace hitmap::io

// Binds params.field under the key "prefix.field", so the key is the field's name by construction (DESIGN 4).
// The remaining arguments go to ParamTable::add (the doc, and for a double optionally NonFinite).
#define HITMAP_PARAM(table, prefix, params, field, ...) \
  (table).add(::hitmap::io::ParamTable::join((prefix), #field), &(params).field, __VA_ARGS__)
