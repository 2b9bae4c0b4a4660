// io::ParamTable: dotted keys bound to Params fields, set from YAML files (nested or dotted) and --set, every
// kind of bad input refused with a message naming the file:line (or the --set) and the key, and the listing
// and the JSON echo read back to the same values.
#include "hitmap/io/ParamTable.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "support/Expect.h"

using hitmap::io::ParamTable;
using hitmap::test::errorOf;
using hitmap::test::expectContains;
using hitmap::test::ScratchDir;

namespace {

// One field of each type, in two groups and at the top, as a command's Params would be.
struct Fields {
  double size_m = 5.0;
  double resolution_m = 0.1;
  double max_variance_m2 = std::numeric_limits<double>::infinity();
  int radius_cells = 2;
  std::size_t max_points = 1000;
  bool edge_is_frontier = false;
  std::string name = "bugtrap";
  std::string sensor = "depth_camera";
};

// Builds the table over f (the choice is bound by hand, HITMAP_PARAM binds the rest under their names).
void bind(ParamTable& t, Fields& f) {
  t.addChoice("sensor", &f.sensor, {"depth_camera", "lidar"}, "which sensor");
  HITMAP_PARAM(t, "elevation", f, size_m, "window side");
  HITMAP_PARAM(t, "elevation", f, resolution_m, "cell side");
  HITMAP_PARAM(t, "traversability", f, max_variance_m2, "variance gate (.inf: none)",
               ParamTable::NonFinite::AllowInfinity);
  HITMAP_PARAM(t, "traversability", f, radius_cells, "window radius");
  HITMAP_PARAM(t, "elevation", f, max_points, "point budget");
  HITMAP_PARAM(t, "frontiers.wave", f, edge_is_frontier, "window edge counts as unknown");
  HITMAP_PARAM(t, "", f, name, "world name");
}

struct Table {
  Fields f;
  ParamTable t;
  Table() { bind(t, f); }
};

}  // namespace

TEST(ParamTable, KeysAreTheFieldNamesUnderTheirPrefixInOrder) {
  Table x;
  EXPECT_EQ(x.t.keys(), (std::vector<std::string>{"sensor", "elevation.size_m", "elevation.resolution_m",
                                                  "traversability.max_variance_m2", "traversability.radius_cells",
                                                  "elevation.max_points", "frontiers.wave.edge_is_frontier", "name"}));
  EXPECT_TRUE(x.t.has("elevation.size_m"));
  EXPECT_FALSE(x.t.has("elevation"));
  EXPECT_EQ(ParamTable::join("", "a"), "a");
  EXPECT_EQ(ParamTable::join("a.b", "c"), "a.b.c");
}

TEST(ParamTable, SetWritesEachType) {
  Table x;
  x.t.set("elevation.size_m=4.5");
  x.t.set(" elevation.resolution_m = 2e-1 ");  // spaces trimmed, exponent form
  x.t.set("traversability.radius_cells=-3");
  x.t.set("elevation.max_points=18446744073709551615");
  x.t.set("frontiers.wave.edge_is_frontier=yes");
  x.t.set("name=my world=2");  // everything after the first '=' is the value
  x.t.set("sensor=lidar");
  x.t.set("traversability.max_variance_m2=12");
  EXPECT_EQ(x.f.size_m, 4.5);
  EXPECT_EQ(x.f.resolution_m, 0.2);
  EXPECT_EQ(x.f.radius_cells, -3);
  EXPECT_EQ(x.f.max_points, std::numeric_limits<std::size_t>::max());
  EXPECT_TRUE(x.f.edge_is_frontier);
  EXPECT_EQ(x.f.name, "my world=2");
  EXPECT_EQ(x.f.sensor, "lidar");
  EXPECT_EQ(x.f.max_variance_m2, 12.0);
  // Later wins; the bool spellings; infinity where the field allows it.
  x.t.set("elevation.size_m=6");
  EXPECT_EQ(x.f.size_m, 6.0);
  for (const auto& [text, value] : std::vector<std::pair<std::string, bool>>{
           {"true", true}, {"False", false}, {"on", true}, {"off", false}, {"1", true}, {"0", false}, {"NO", false}}) {
    x.t.set("frontiers.wave.edge_is_frontier=" + text);
    EXPECT_EQ(x.f.edge_is_frontier, value) << text;
  }
  for (const char* inf : {"inf", ".inf", "+.Inf", "Infinity"}) {
    x.f.max_variance_m2 = 0.0;
    x.t.set(std::string("traversability.max_variance_m2=") + inf);
    EXPECT_EQ(x.f.max_variance_m2, std::numeric_limits<double>::infinity()) << inf;
  }
  x.t.set("traversability.max_variance_m2=-.inf");
  EXPECT_EQ(x.f.max_variance_m2, -std::numeric_limits<double>::infinity());
  x.t.set("name=");  // an empty string is a string
  EXPECT_EQ(x.f.name, "");
}

TEST(ParamTable, SetErrorsNameTheSetAndTheKey) {
  Table x;
  const auto err = [&](const std::string& s) { return errorOf([&] { x.t.set(s); }); };
  EXPECT_EQ(err(""), "--set '': expected key=value, got nothing");
  EXPECT_EQ(err("  "), "--set '  ': expected key=value, got nothing");
  EXPECT_EQ(err("elevation.size_m"), "--set 'elevation.size_m': expected key=value (no '=')");
  EXPECT_EQ(err("=5"), "--set '=5': the key before '=' is empty");
  EXPECT_EQ(err("elevation.size_m=abc"),
            "--set 'elevation.size_m=abc': elevation.size_m: expected a number, got 'abc'");
  EXPECT_EQ(err("elevation.size_m="), "--set 'elevation.size_m=': elevation.size_m: expected a number, got ''");
  EXPECT_EQ(err("elevation.size_m=5m"), "--set 'elevation.size_m=5m': elevation.size_m: expected a number, got '5m'");
  EXPECT_EQ(err("elevation.size_m=inf"),
            "--set 'elevation.size_m=inf': elevation.size_m: expected a finite number, got 'inf'");
  EXPECT_EQ(err("elevation.size_m=nan"),
            "--set 'elevation.size_m=nan': elevation.size_m: expected a finite number, got 'nan'");
  EXPECT_EQ(err("elevation.size_m=1e999"),
            "--set 'elevation.size_m=1e999': elevation.size_m: the number '1e999' is out of the range of a double");
  EXPECT_EQ(err("traversability.max_variance_m2=.nan"),
            "--set 'traversability.max_variance_m2=.nan': traversability.max_variance_m2: expected a number or +-inf, "
            "got '.nan'");
  EXPECT_EQ(err("traversability.radius_cells=2.5"),
            "--set 'traversability.radius_cells=2.5': traversability.radius_cells: expected an integer, got '2.5'");
  EXPECT_EQ(err("traversability.radius_cells=2147483648"),
            "--set 'traversability.radius_cells=2147483648': traversability.radius_cells: the integer 2147483648 is "
            "out of range (-2147483648 to 2147483647)");
  EXPECT_EQ(err("traversability.radius_cells=-99999999999999999999"),
            "--set 'traversability.radius_cells=-99999999999999999999': traversability.radius_cells: the integer "
            "-99999999999999999999 is out of range (-2147483648 to 2147483647)");
  EXPECT_EQ(err("elevation.max_points=-1"),
            "--set 'elevation.max_points=-1': elevation.max_points: expected an integer >= 0, got '-1'");
  EXPECT_EQ(err("elevation.max_points=18446744073709551616"),
            "--set 'elevation.max_points=18446744073709551616': elevation.max_points: the integer "
            "18446744073709551616 is out of range (0 to 18446744073709551615)");
  EXPECT_EQ(err("frontiers.wave.edge_is_frontier=maybe"),
            "--set 'frontiers.wave.edge_is_frontier=maybe': frontiers.wave.edge_is_frontier: expected true or false, "
            "got 'maybe'");
  EXPECT_EQ(err("sensor=sonar"), "--set 'sensor=sonar': sensor: expected one of depth_camera, lidar, got 'sonar'");
  EXPECT_EQ(err("elevation.sise_m=4"),
            "--set 'elevation.sise_m=4': unknown key 'elevation.sise_m' (did you mean "
            "'elevation.size_m'?)");
  // A key without its group suggests the grouped key.
  EXPECT_EQ(err("radius_cells=4"),
            "--set 'radius_cells=4': unknown key 'radius_cells' (did you mean 'traversability.radius_cells'?)");
  EXPECT_EQ(err("elevation=4"),
            "--set 'elevation=4': 'elevation' is a group of keys (elevation.size_m, "
            "elevation.resolution_m, elevation.max_points); set one of them");
  // None of the refused values changed a field.
  const Fields defaults;
  EXPECT_EQ(x.f.size_m, defaults.size_m);
  EXPECT_EQ(x.f.radius_cells, defaults.radius_cells);
  EXPECT_EQ(x.f.max_points, defaults.max_points);
  EXPECT_EQ(x.f.sensor, defaults.sensor);
}

TEST(ParamTable, YamlNestedAndDottedKeysAreTheSame) {
  ScratchDir dir;
  Table nested, dotted, mixed;
  nested.t.loadYaml(dir.write("nested.yaml",
                              "# a comment\n"
                              "sensor: lidar\n"
                              "elevation:\n"
                              "  size_m: 15\n"
                              "  resolution_m: 0.2\n"
                              "  max_points: 7\n"
                              "traversability: {max_variance_m2: .inf, radius_cells: 3}\n"
                              "frontiers:\n"
                              "  wave:\n"
                              "    edge_is_frontier: true\n"
                              "name: \"the: world\"\n"));
  dotted.t.loadYaml(dir.write("dotted.yaml",
                              "sensor: lidar\nelevation.size_m: 15\nelevation.resolution_m: 0.2\n"
                              "elevation.max_points: 7\ntraversability.max_variance_m2: .inf\n"
                              "traversability.radius_cells: 3\nfrontiers.wave.edge_is_frontier: true\n"
                              "name: 'the: world'\n"));
  mixed.t.loadYaml(dir.write("mixed.yaml",
                             "sensor: lidar\nelevation: {size_m: 15, resolution_m: 0.2, max_points: 7}\n"
                             "traversability: {max_variance_m2: .inf, radius_cells: 3}\n"
                             "frontiers: {wave.edge_is_frontier: true}\nname: 'the: world'\n"));
  for (const Table* x : {&nested, &dotted, &mixed}) {
    EXPECT_EQ(x->f.sensor, "lidar");
    EXPECT_EQ(x->f.size_m, 15.0);
    EXPECT_EQ(x->f.resolution_m, 0.2);
    EXPECT_EQ(x->f.max_points, 7u);
    EXPECT_EQ(x->f.max_variance_m2, std::numeric_limits<double>::infinity());
    EXPECT_EQ(x->f.radius_cells, 3);
    EXPECT_TRUE(x->f.edge_is_frontier);
    EXPECT_EQ(x->f.name, "the: world");
  }
  // Keys the file leaves out keep their values; an empty file and an empty group change nothing.
  Table partial;
  partial.t.loadYaml(dir.write("partial.yaml", "elevation:\n  size_m: 3\ntraversability:\n"));
  EXPECT_EQ(partial.f.size_m, 3.0);
  EXPECT_EQ(partial.f.resolution_m, 0.1);
  EXPECT_EQ(partial.f.radius_cells, 2);
  partial.t.loadYaml(dir.write("empty.yaml", ""));
  partial.t.loadYaml(dir.write("comments.yaml", "# nothing\n"));
  EXPECT_EQ(partial.f.size_m, 3.0);
}

TEST(ParamTable, YamlErrorsNameFileLineAndKey) {
  ScratchDir dir;
  Table x;
  const auto err = [&](const std::string& name, const std::string& content) {
    const std::string path = dir.write(name, content);
    return std::make_pair(path, errorOf([&] { x.t.loadYaml(path); }));
  };
  {
    const auto [p, e] = err("unknown.yaml", "elevation:\n  size_m: 4\n  sise_m: 3\n");
    EXPECT_EQ(e, p + ":3: unknown key 'elevation.sise_m' (did you mean 'elevation.size_m'?)");
  }
  {
    const auto [p, e] = err("ungrouped.yaml", "\n\nsize_m: 4\n");
    EXPECT_EQ(e, p + ":3: unknown key 'size_m' (did you mean 'elevation.size_m'?)");
  }
  {
    const auto [p, e] = err("type.yaml", "elevation:\n  resolution_m: 0.1\n  size_m: abc\n");
    EXPECT_EQ(e, p + ":3: elevation.size_m: expected a number, got 'abc'");
  }
  {
    const auto [p, e] = err("list.yaml", "elevation:\n  size_m: [1, 2]\n");
    EXPECT_EQ(e, p + ":2: elevation.size_m: expected a number, got a list");
  }
  {
    const auto [p, e] = err("blocklist.yaml", "sensor:\n  - lidar\n");
    EXPECT_EQ(e, p + ":2: sensor: expected one of depth_camera, lidar, got a list");
  }
  {
    const auto [p, e] = err("map.yaml", "name: {a: 1}\n");
    EXPECT_EQ(e, p + ":1: name: expected a string, got a map");
  }
  {
    const auto [p, e] = err("null.yaml", "traversability:\n  radius_cells:\n");
    expectContains(e, {p + ":2: traversability.radius_cells: expected an integer, got nothing (null)"});
  }
  {
    const auto [p, e] = err("group.yaml", "elevation: 5\n");
    EXPECT_EQ(e, p + ":1: 'elevation' is a group of keys (elevation.size_m, elevation.resolution_m, "
                     "elevation.max_points): expected a map, got '5'");
  }
  {
    const auto [p, e] = err("inf.yaml", "elevation:\n  size_m: .inf\n");
    EXPECT_EQ(e, p + ":2: elevation.size_m: expected a finite number, got '.inf'");
  }
  {
    const auto [p, e] = err("range.yaml", "traversability:\n  radius_cells: 99999999999\n");
    EXPECT_EQ(e, p + ":2: traversability.radius_cells: the integer 99999999999 is out of range (-2147483648 to "
                     "2147483647)");
  }
  {
    const auto [p, e] = err("bool.yaml", "frontiers:\n  wave:\n    edge_is_frontier: 2\n");
    EXPECT_EQ(e, p + ":3: frontiers.wave.edge_is_frontier: expected true or false, got '2'");
  }
  {
    const auto [p, e] = err("dup.yaml", "elevation:\n  size_m: 4\n  size_m: 5\n");
    EXPECT_EQ(e, p + ":3: duplicate key 'elevation.size_m' (first given on line 2)");
  }
  {
    const auto [p, e] = err("dupgroup.yaml", "elevation:\n  size_m: 4\nname: a\nelevation:\n  resolution_m: 0.2\n");
    EXPECT_EQ(e, p + ":4: duplicate key 'elevation' (first given on line 1)");
  }
  {
    const auto [p, e] = err("dupdotted.yaml", "elevation:\n  size_m: 4\nelevation.size_m: 5\n");
    EXPECT_EQ(e, p + ":3: duplicate key 'elevation.size_m' (first given on line 2)");
  }
  {
    const auto [p, e] = err("malformed.yaml", "elevation: {size_m: 4\n");
    expectContains(e, {p + ":2: malformed YAML"});
  }
  {
    const auto [p, e] = err("tabs.yaml", "elevation:\n  size_m: 4\n bad: [\n");
    expectContains(e, {p + ":", "malformed YAML"});
  }
  {
    const auto [p, e] = err("top.yaml", "- elevation.size_m: 4\n");
    EXPECT_EQ(e, p + ":1: expected a map of keys (key: value) at the top, got a list");
  }
  {
    const auto [p, e] = err("docs.yaml", "name: a\n---\nname: b\n");
    EXPECT_EQ(e, p + ":3: more than one YAML document (one map of keys)");
  }
  {
    const auto [p, e] = err("complexkey.yaml", "? [a, b]\n: 1\n");
    EXPECT_EQ(e, p + ":1: a key must be a name, got a list");
  }
  const std::string missing = dir.file("missing.yaml");
  EXPECT_EQ(errorOf([&] { x.t.loadYaml(missing); }), missing + ": cannot open the config file (no such file)");
  EXPECT_EQ(errorOf([&] { x.t.loadYaml(""); }), "the config file name is empty");
  EXPECT_EQ(errorOf([&] { x.t.loadYaml(dir.path().string()); }),
            dir.path().string() + ": is a directory, not a config file");
  // A failed file changes nothing, not even the keys before the bad one.
  const auto [p, e] = err("late.yaml", "elevation:\n  size_m: 9\n  resolution_m: x\n");
  EXPECT_EQ(e, p + ":3: elevation.resolution_m: expected a number, got 'x'");
  EXPECT_EQ(x.f.size_m, 5.0);
}

TEST(ParamTable, AssignedNamesTheKeysASetOrAFileGave) {
  ScratchDir dir;
  Table x;
  EXPECT_FALSE(x.t.assigned("elevation.size_m"));  // its default is no assignment
  x.t.set("elevation.size_m=5");                   // the default's value, given all the same
  EXPECT_TRUE(x.t.assigned("elevation.size_m"));
  x.t.loadYaml(dir.write("a.yaml", "traversability: {radius_cells: 3}\n"));
  EXPECT_TRUE(x.t.assigned("traversability.radius_cells"));
  // A failed set or file assigns nothing.
  EXPECT_THROW(x.t.set("elevation.resolution_m=abc"), hitmap::Error);
  EXPECT_THROW(x.t.loadYaml(dir.write("b.yaml", "sensor: lidar\nelevation: {max_points: -1}\n")), hitmap::Error);
  EXPECT_FALSE(x.t.assigned("elevation.resolution_m"));
  EXPECT_FALSE(x.t.assigned("sensor"));
  EXPECT_FALSE(x.t.assigned("no.such.key"));
}

TEST(ParamTable, ListingReadsBackToTheSameValues) {
  ScratchDir dir;
  Table a;
  a.f.size_m = 1.0 / 3.0;  // needs 16 digits
  a.f.resolution_m = 1e-7;
  a.f.radius_cells = -7;
  a.f.max_points = 123456789012345u;
  a.f.edge_is_frontier = true;
  a.f.name = "yes";  // must be quoted or it would read as a bool elsewhere
  a.f.sensor = "lidar";
  const std::string listing = a.t.listing();
  // Nested groups in first-added order, docs as comments, choices listed.
  expectContains(listing, {"sensor: lidar", "# which sensor (depth_camera | lidar)",
                           "elevation:\n  size_m: ", "# window side", "traversability:\n  max_variance_m2: .inf",
                           "frontiers:\n  wave:\n"
                           "    edge_is_frontier: true",
                           "name: \"yes\""});
  EXPECT_EQ(listing.find("elevation:"), listing.rfind("elevation:"));  // one group, though its keys were split
  Table b;
  b.f.max_variance_m2 = 3.0;
  b.t.loadYaml(dir.write("listing.yaml", listing));
  EXPECT_EQ(b.f.size_m, a.f.size_m);
  EXPECT_EQ(b.f.resolution_m, a.f.resolution_m);
  EXPECT_EQ(b.f.max_variance_m2, a.f.max_variance_m2);
  EXPECT_EQ(b.f.radius_cells, a.f.radius_cells);
  EXPECT_EQ(b.f.max_points, a.f.max_points);
  EXPECT_EQ(b.f.edge_is_frontier, a.f.edge_is_frontier);
  EXPECT_EQ(b.f.name, a.f.name);
  EXPECT_EQ(b.f.sensor, a.f.sensor);
  EXPECT_EQ(b.t.listing(), listing);
  // value() is the listing's text.
  EXPECT_EQ(a.t.value("elevation.size_m"), "0.3333333333333333");
  EXPECT_EQ(a.t.value("elevation.resolution_m"), "1e-07");
  EXPECT_EQ(Table().t.value("elevation.size_m"), "5.0");
  EXPECT_EQ(Table().t.value("elevation.resolution_m"), "0.1");
  EXPECT_EQ(a.t.value("traversability.max_variance_m2"), ".inf");
  expectContains(errorOf([&] { a.t.value("elevation.size"); }), {"unknown key 'elevation.size'"});
}

TEST(ParamTable, JsonEchoIsNestedAndReadsBackAsYaml) {
  ScratchDir dir;
  Table a;
  a.f.size_m = 0.1 + 0.2;
  a.f.sensor = "lidar";
  a.f.name = "a \"quoted\" name";
  const nlohmann::json j = a.t.toJson();
  EXPECT_EQ(j["elevation"]["size_m"].get<double>(), 0.1 + 0.2);
  EXPECT_EQ(j["elevation"]["max_points"].get<std::size_t>(), 1000u);
  EXPECT_EQ(j["traversability"]["max_variance_m2"], "inf");  // JSON has no infinity
  EXPECT_EQ(j["traversability"]["radius_cells"].get<int>(), 2);
  EXPECT_EQ(j["frontiers"]["wave"]["edge_is_frontier"], false);
  EXPECT_EQ(j["sensor"], "lidar");
  // JSON is YAML: the echo itself is a config file giving the same values.
  Table b;
  b.f.max_variance_m2 = 1.0;
  b.t.loadYaml(dir.write("echo.yaml", j.dump(2)));
  EXPECT_EQ(b.t.toJson(), j);
  EXPECT_EQ(b.f.size_m, 0.1 + 0.2);
  EXPECT_EQ(b.f.name, "a \"quoted\" name");
}

TEST(ParamTable, BindingMistakesAreRefused) {
  Fields f;
  ParamTable t;
  HITMAP_PARAM(t, "a", f, size_m, "doc");
  EXPECT_EQ(errorOf([&] { HITMAP_PARAM(t, "a", f, size_m, "doc"); }), "ParamTable: key 'a.size_m' is bound twice");
  EXPECT_EQ(errorOf([&] { t.add("a", &f.resolution_m, "doc"); }), "ParamTable: key 'a' is already a group (a.size_m)");
  EXPECT_EQ(errorOf([&] { t.add("a.size_m.x", &f.resolution_m, "doc"); }),
            "ParamTable: key 'a.size_m.x' would make the key 'a.size_m' a group");
  for (const char* bad : {"", "A.b", "a..b", "a.", ".a", "a-b", "a b"})
    EXPECT_EQ(errorOf([&] { t.add(bad, &f.resolution_m, "doc"); }),
              std::string("ParamTable: key '") + bad + "' is not dotted lower-case names ([a-z0-9_]+ joined by '.')");
  EXPECT_EQ(errorOf([&] { t.add("b", static_cast<double*>(nullptr), "doc"); }),
            "ParamTable: key 'b' is bound to a null field");
  EXPECT_EQ(errorOf([&] { t.addChoice("c", &f.sensor, {"lidar"}, "doc"); }),
            "ParamTable: choice 'c' holds 'depth_camera', not one of its allowed values");
  EXPECT_EQ(errorOf([&] { t.addChoice("c", &f.sensor, {}, "doc"); }), "ParamTable: choice 'c' has no allowed values");
  EXPECT_EQ(t.keys(), std::vector<std::string>{"a.size_m"});
  EXPECT_EQ(errorOf([&] { ParamTable().set("x=1"); }), "--set 'x=1': unknown key 'x' (no keys are defined)");
}
