#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/world/WorldLoader.h"
#include "support/Expect.h"
#include "support/SharedData.h"

using hitmap::Options;
using hitmap::Vec2;
using hitmap::world::loadMovingAiScenarios;
using hitmap::world::loadMovingAiWorld;
using hitmap::world::World;
using hitmap::world::WorldQuery;
namespace fs = std::filesystem;

using hitmap::test::errorOf;
using hitmap::test::expectContains;
using hitmap::test::ScratchDir;

namespace {

const char* const kArena = "movingai/arena/arena.map";
const char* const kArenaScen = "movingai/arena/arena.map.scen";
const char* const kMaze = "movingai/maze512-32-9/maze512-32-9.map";
const char* const kMazeScen = "movingai/maze512-32-9/maze512-32-9.map.scen";

// --- The test's own readers, independent of the loader -----------------------------------------------------

std::vector<std::string> fileLines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

struct TestMap {
  int width = 0, height = 0;
  std::vector<std::string> rows;  // row 0 = top (north)
  bool blocked(int col, int row) const {
    const char c = rows[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)];
    return c == '@' || c == 'O' || c == 'T' || c == 'W';
  }
  std::size_t blockedCount() const {
    std::size_t n = 0;
    for (int r = 0; r < height; ++r)
      for (int c = 0; c < width; ++c) n += blocked(c, r) ? 1 : 0;
    return n;
  }
};

TestMap readTestMap(const std::string& path) {
  const std::vector<std::string> lines = fileLines(path);
  TestMap m;
  EXPECT_EQ(lines.at(0), "type octile");
  EXPECT_EQ(lines.at(1).substr(0, 7), "height ");
  EXPECT_EQ(lines.at(2).substr(0, 6), "width ");
  EXPECT_EQ(lines.at(3), "map");
  m.height = std::stoi(lines[1].substr(7));
  m.width = std::stoi(lines[2].substr(6));
  m.rows.assign(lines.begin() + 4, lines.begin() + 4 + m.height);
  return m;
}

struct TestScen {
  int width, height, sx, sy, gx, gy;
  double optimal;
};

std::vector<TestScen> readTestScen(const std::string& path) {
  std::vector<TestScen> out;
  const std::vector<std::string> lines = fileLines(path);
  EXPECT_EQ(lines.at(0), "version 1");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    std::istringstream in(lines[i]);
    int bucket;
    std::string map;
    TestScen s{};
    in >> bucket >> map >> s.width >> s.height >> s.sx >> s.sy >> s.gx >> s.gy >> s.optimal;
    EXPECT_FALSE(in.fail()) << path << " line " << i + 1;
    out.push_back(s);
  }
  return out;
}

// Centre of map cell (col, row) in world metres.
Vec2 cellCentre(const TestMap& m, double cs, int col, int row) {
  return {(col + 0.5) * cs, (m.height - row - 0.5) * cs};
}

bool blockedAt(const World& w, const Vec2& p) {
  int ix = -1, iy = -1;
  EXPECT_TRUE(w.cellOf(p.x(), p.y(), ix, iy)) << p.transpose();
  return w.isBlocked(ix, iy);
}

// --- Temp files and error checks --------------------------------------------------------------------------

Options opts(std::initializer_list<std::pair<std::string, std::string>> kv) {
  Options o("test");
  for (const auto& [k, v] : kv) o.set(k, v);
  return o;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void checkRealMap(const std::string& rel, double cs, double resolution) {
  const std::string path = hitmap::test::sharedData(rel);
  const TestMap m = readTestMap(path);
  const int k = static_cast<int>(std::lround(cs / resolution));
  SCOPED_TRACE(rel + " " + std::to_string(m.width) + "x" + std::to_string(m.height) + " blocked " +
               std::to_string(m.blockedCount()) + " cell_size " + std::to_string(cs) + " k " + std::to_string(k));
  const World w = loadMovingAiWorld(
      path,
      opts({{"cell_size", std::to_string(cs)}, {"resolution", std::to_string(resolution)}, {"wall_height", "0.7"}}));
  EXPECT_EQ(w.name(), fs::path(path).stem().string());
  EXPECT_EQ(w.source(), path);
  EXPECT_TRUE(w.warnings().empty());
  ASSERT_EQ(w.sizeX(), m.width * k);
  ASSERT_EQ(w.sizeY(), m.height * k);
  EXPECT_NEAR(w.resolution(), resolution, 1e-12);
  EXPECT_DOUBLE_EQ(w.bounds().min_x, 0.0);
  EXPECT_DOUBLE_EQ(w.bounds().min_y, 0.0);
  EXPECT_NEAR(w.bounds().max_x, m.width * cs, 1e-9);
  EXPECT_NEAR(w.bounds().max_y, m.height * cs, 1e-9);
  EXPECT_EQ(w.cellCount(), static_cast<std::size_t>(m.width) * m.height * k * k);
  EXPECT_EQ(w.blockedCellCount(), m.blockedCount() * k * k);
  EXPECT_FLOAT_EQ(static_cast<float>(w.maxTop()), 0.7f);
  // Row flip: blocked map cells whose vertical mirror is passable, checked at all k x k sub-cells.
  int checked = 0;
  for (int row = 0; row < m.height && checked < 4; ++row) {
    for (int col = 0; col < m.width && checked < 4; ++col) {
      if (!m.blocked(col, row) || m.blocked(col, m.height - 1 - row)) continue;
      SCOPED_TRACE("map col " + std::to_string(col) + " row " + std::to_string(row));
      for (int dy = 0; dy < k; ++dy) {
        for (int dx = 0; dx < k; ++dx) {
          const Vec2 p(col * cs + (dx + 0.5) * resolution, (m.height - 1 - row) * cs + (dy + 0.5) * resolution);
          EXPECT_TRUE(blockedAt(w, p));
          EXPECT_FALSE(blockedAt(w, Vec2(p.x(), m.height * cs - p.y())));  // the mirror cell
        }
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4);
}

}  // namespace

TEST(MovingAiLoader, ArenaMatchesItsCharacters) {
  HITMAP_REQUIRE_SHARED_DATA(kArena);
  checkRealMap(kArena, 1.0, 1.0);
  checkRealMap(kArena, 0.5, 0.25);
  checkRealMap(kArena, 0.6, 0.1);

  // Looked up by hand: row 7 (file line 12) is "T.......................TT......................T", with trees at
  // columns 24 and 25; row 41 is open at those columns. Map (24, 7) covers x [24, 25), y [41, 42).
  const TestMap m = readTestMap(hitmap::test::sharedData(kArena));
  ASSERT_EQ(m.rows[7], "T.......................TT......................T");
  ASSERT_EQ(m.rows[41][24], '.');
  const World w = loadMovingAiWorld(hitmap::test::sharedData(kArena), Options("arena"));
  EXPECT_TRUE(w.isBlocked(24, 41));
  EXPECT_TRUE(w.isBlocked(25, 41));
  EXPECT_FALSE(w.isBlocked(23, 41));
  EXPECT_FALSE(w.isBlocked(24, 7));
  EXPECT_DOUBLE_EQ(w.surfaceHeight(24.5, 41.5), 1.0);
  EXPECT_DOUBLE_EQ(w.surfaceHeight(24.5, 7.5), 0.0);
}

TEST(MovingAiLoader, Maze512MatchesItsCharacters) {
  HITMAP_REQUIRE_SHARED_DATA(kMaze);
  checkRealMap(kMaze, 1.0, 1.0);
  checkRealMap(kMaze, 0.2, 0.1);
}

TEST(MovingAiLoader, EveryTerrainCharacterHasItsPassability) {
  ScratchDir dir;
  // Width before height is tolerated too.
  const std::string path = dir.write("terrain.map", "type octile\nwidth 7\nheight 2\nmap\n.GS@OTW\n@@@@@@.\n");
  const World w = loadMovingAiWorld(path, Options(path));
  ASSERT_EQ(w.sizeX(), 7);
  ASSERT_EQ(w.sizeY(), 2);
  const bool expected_top[7] = {false, false, false, true, true, true, true};
  for (int col = 0; col < 7; ++col) EXPECT_EQ(w.isBlocked(col, 1), expected_top[col]) << "column " << col;
  for (int col = 0; col < 6; ++col) EXPECT_TRUE(w.isBlocked(col, 0));
  EXPECT_FALSE(w.isBlocked(6, 0));
  EXPECT_EQ(w.name(), "terrain");
  ASSERT_EQ(w.warnings().size(), 1u);
  expectContains(w.warnings()[0], {path, "1 water cells ('W') are blocked"});
}

TEST(MovingAiLoader, CrlfAndTrailingBlanksLoadTheSameWorld) {
  HITMAP_REQUIRE_SHARED_DATA(kArena);
  const std::string lf = readAll(hitmap::test::sharedData(kArena));
  std::string crlf;
  for (char c : lf) crlf += c == '\n' ? std::string("  \r\n") : std::string(1, c);
  ScratchDir dir;
  const std::string path = dir.write("arena_crlf.map", crlf);
  const World a = loadMovingAiWorld(hitmap::test::sharedData(kArena), Options("lf"));
  const World b = loadMovingAiWorld(path, Options(path));
  ASSERT_EQ(a.sizeX(), b.sizeX());
  ASSERT_EQ(a.sizeY(), b.sizeY());
  int differ = 0;
  for (int iy = 0; iy < a.sizeY(); ++iy)
    for (int ix = 0; ix < a.sizeX(); ++ix) differ += a.isBlocked(ix, iy) != b.isBlocked(ix, iy);
  EXPECT_EQ(differ, 0);

  // The scenario file with CRLF gives the same queries.
  const std::string scen_lf = readAll(hitmap::test::sharedData(kArenaScen));
  std::string scen_crlf;
  for (char c : scen_lf) scen_crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const std::string scen = dir.write("arena_crlf.map.scen", scen_crlf);
  const auto qa = loadMovingAiScenarios(hitmap::test::sharedData(kArenaScen), a, 1.0);
  const auto qb = loadMovingAiScenarios(scen, b, 1.0);
  ASSERT_EQ(qa.size(), qb.size());
  for (std::size_t i = 0; i < qa.size(); ++i) {
    EXPECT_EQ(qa[i].start, qb[i].start);
    EXPECT_EQ(qa[i].goal, qb[i].goal);
    EXPECT_EQ(qa[i].optimal_length_m, qb[i].optimal_length_m);
  }
}

namespace {

void checkScenarios(const std::string& map_rel, const std::string& scen_rel, double cs) {
  const std::string map_path = hitmap::test::sharedData(map_rel);
  const std::string scen_path = hitmap::test::sharedData(scen_rel);
  const TestMap m = readTestMap(map_path);
  const std::vector<TestScen> expected = readTestScen(scen_path);
  std::size_t data_lines = 0;
  for (const auto& line : fileLines(scen_path)) data_lines += line.empty() ? 0 : 1;
  SCOPED_TRACE(scen_rel + " cell_size " + std::to_string(cs));

  const World w = loadMovingAiWorld(map_path, opts({{"cell_size", std::to_string(cs)}}));
  const std::vector<WorldQuery> q = loadMovingAiScenarios(scen_path, w, cs);
  ASSERT_EQ(q.size(), data_lines - 1);
  ASSERT_EQ(q.size(), expected.size());
  for (std::size_t i : {std::size_t{0}, q.size() - 1}) {
    SCOPED_TRACE("query " + std::to_string(i));
    const TestScen& s = expected[i];
    EXPECT_DOUBLE_EQ(q[i].start.x(), (s.sx + 0.5) * cs);
    EXPECT_DOUBLE_EQ(q[i].start.y(), (m.height - s.sy - 0.5) * cs);
    EXPECT_DOUBLE_EQ(q[i].goal.x(), (s.gx + 0.5) * cs);
    EXPECT_DOUBLE_EQ(q[i].goal.y(), (m.height - s.gy - 0.5) * cs);
    EXPECT_DOUBLE_EQ(q[i].optimal_length_m, s.optimal * cs);
  }
  // Every start and goal is on a passable map cell, and so on a free world cell.
  std::size_t bad = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const TestScen& s = expected[i];
    bad += m.blocked(s.sx, s.sy) || m.blocked(s.gx, s.gy);
    bad += blockedAt(w, q[i].start) || blockedAt(w, q[i].goal);
    const Vec2 cs_start = cellCentre(m, cs, s.sx, s.sy);
    bad += (q[i].start - cs_start).norm() > 1e-12;
  }
  EXPECT_EQ(bad, 0u);
}

}  // namespace

TEST(MovingAiLoader, ArenaScenariosAreFreeCellCentres) {
  HITMAP_REQUIRE_SHARED_DATA(kArenaScen);
  checkScenarios(kArena, kArenaScen, 1.0);
  checkScenarios(kArena, kArenaScen, 0.5);
  // First line, by hand: "0 maps/dao/arena.map 49 49 1 11 1 12 1": start column 1 row 11 -> (1.5, 37.5).
  const World w = loadMovingAiWorld(hitmap::test::sharedData(kArena), opts({{"cell_size", "0.5"}}));
  const auto q = loadMovingAiScenarios(hitmap::test::sharedData(kArenaScen), w, 0.5);
  ASSERT_EQ(q.size(), 160u);
  EXPECT_DOUBLE_EQ(q[0].start.x(), 0.75);
  EXPECT_DOUBLE_EQ(q[0].start.y(), 18.75);
  EXPECT_DOUBLE_EQ(q[0].goal.y(), 18.25);
  EXPECT_DOUBLE_EQ(q[0].optimal_length_m, 0.5);
}

TEST(MovingAiLoader, Maze512ScenariosAreFreeCellCentres) {
  HITMAP_REQUIRE_SHARED_DATA(kMazeScen);
  checkScenarios(kMaze, kMazeScen, 1.0);
  checkScenarios(kMaze, kMazeScen, 0.25);
}

// --- Bad input ----------------------------------------------------------------------------------------------

TEST(MovingAiLoader, MapErrorsNameTheFileAndTheLine) {
  ScratchDir dir;
  struct Case {
    std::string name, content;
    std::vector<std::string> expected;
  };
  const std::string head = "type octile\nheight 3\nwidth 4\nmap\n";
  const std::vector<Case> cases = {
      {"bad_char", head + "....\n..x.\n....\n", {":6:", "unexpected 'x' at column 3"}},
      {"tab_char", head + "....\n.\t..\n....\n", {":6:", "unexpected byte 0x09 at column 2"}},
      {"short_row", head + "....\n...\n....\n", {":6:", "map row 1 has 3 cells", "width 4"}},
      {"long_row", head + "....\n.....\n....\n", {":6:", "map row 1 has 5 cells"}},
      {"missing_rows", head + "....\n....\n", {":7:", "file ends after 2 of the 3 map rows"}},
      {"extra_rows", head + "....\n....\n....\n....\n", {":8:", "more rows than the header's height 3"}},
      {"no_type", "height 3\nwidth 4\nmap\n....\n....\n....\n", {":1:", "starts with 'type octile'"}},
      {"other_type", "type hex\nheight 3\nwidth 4\nmap\n", {":1:", "unsupported map type 'hex'"}},
      {"height_text",
       "type octile\nheight three\nwidth 4\nmap\n",
       {":2:", "'height' must be a positive integer", "three"}},
      {"width_zero", "type octile\nheight 3\nwidth 0\nmap\n", {":3:", "'width' must be a positive integer"}},
      {"no_width", "type octile\nheight 3\nmap\n....\n", {":3:", "no 'width W' line"}},
      {"no_map_line", "type octile\nheight 3\nwidth 4\n", {"without a 'map' line"}},
      {"unknown_header", "type octile\nheight 3\nwidth 4\ncolour 5\nmap\n", {":4:", "unknown header line 'colour 5'"}},
      {"row_as_header", "type octile\nheight 3\nwidth 4\n....\n", {":4:", "bad header line '....'"}},
      {"empty", "", {"without a 'map' line"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.write(c.name + ".map", c.content);
    const std::string message = errorOf([&] { loadMovingAiWorld(path, Options(path)); });
    expectContains(message, {path});
    for (const auto& part : c.expected) expectContains(message, {part});
  }
  const std::string missing = dir.file("absent.map");
  expectContains(errorOf([&] { loadMovingAiWorld(missing, Options(missing)); }), {missing, "cannot open"});
}

TEST(MovingAiLoader, BadOptionsAreRefused) {
  ScratchDir dir;
  const std::string path = dir.write("small.map", "type octile\nheight 2\nwidth 2\nmap\n..\n.@\n");
  expectContains(errorOf([&] {
                   loadMovingAiWorld(path, opts({{"cell_size", "1.0"}, {"resolution", "0.3"}}));
                 }),
                 {path, "'resolution' (0.3 m) must divide 'cell_size' (1 m)"});
  expectContains(errorOf([&] {
                   loadMovingAiWorld(path, opts({{"cell_size", "0.5"}, {"resolution", "1.0"}}));
                 }),
                 {path, "must divide 'cell_size'"});
  expectContains(errorOf([&] {
                   loadMovingAiWorld(path, opts({{"cell_size", "0"}}));
                 }),
                 {path, "'cell_size' must be positive"});
  expectContains(errorOf([&] {
                   loadMovingAiWorld(path, opts({{"cell_size", "-1"}}));
                 }),
                 {path, "'cell_size' must be positive"});
  expectContains(errorOf([&] {
                   loadMovingAiWorld(path, opts({{"wall_height", "0"}}));
                 }),
                 {path, "'wall_height' must be positive"});
  // 0.3 / 0.1 is 2.9999999999999996 in doubles: still three cells.
  const World w = loadMovingAiWorld(path, opts({{"cell_size", "0.3"}, {"resolution", "0.1"}}));
  EXPECT_EQ(w.sizeX(), 6);
  EXPECT_EQ(w.blockedCellCount(), 9u);
  EXPECT_TRUE(w.isBlocked(5, 0));
  EXPECT_FALSE(w.isBlocked(2, 0));
}

TEST(MovingAiLoader, ScenarioErrorsNameTheFileAndTheLine) {
  ScratchDir dir;
  const std::string map = dir.write("small.map", "type octile\nheight 3\nwidth 4\nmap\n....\n....\n....\n");
  const World w = loadMovingAiWorld(map, Options(map));
  const std::string good = "0\tsmall.map\t4\t3\t0\t0\t3\t2\t3.6";
  struct Case {
    std::string name, content;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"map_size",
       "version 1\n" + good + "\n0\tsmall.map\t5\t3\t0\t0\t3\t2\t3.6\n",
       {":3:", "map size 5 x 3 does not match the world 'small' (4 x 3 cells of 1 m)"}},
      {"start_x_out",
       "version 1\n0\tsmall.map\t4\t3\t4\t0\t3\t2\t3.6\n",
       {":2:", "start (4, 0) is outside the 4 x 3 map"}},
      {"goal_y_out", "version 1\n0\tsmall.map\t4\t3\t0\t0\t3\t-1\t3.6\n", {":2:", "goal (3, -1) is outside"}},
      {"too_few", "version 1\n0\tsmall.map\t4\t3\t0\t0\t3\n", {":2:", "expected 9 fields", "got 7"}},
      {"too_many", "version 1\n" + good + "\t9\n", {":2:", "expected 9 fields", "got 10"}},
      {"not_number",
       "version 1\n0\tsmall.map\t4\t3\tzero\t0\t3\t2\t3.6\n",
       {":2:", "'start_x' must be an integer", "zero"}},
      {"bad_length", "version 1\n0\tsmall.map\t4\t3\t0\t0\t3\t2\tlong\n", {":2:", "'optimal_length' must be", "long"}},
      {"no_version", good + "\n", {":1:", "expected 'version 1'"}},
      {"version_2", "version 2\n" + good + "\n", {":1:", "expected 'version 1'"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.write(c.name + ".scen", c.content);
    const std::string message = errorOf([&] { loadMovingAiScenarios(path, w, 1.0); });
    expectContains(message, {path});
    for (const auto& part : c.expected) expectContains(message, {part});
  }
  // A good file, space separated and "version 1.0", loads; with the wrong cell size the map size differs.
  const std::string ok = dir.write("ok.scen", "version 1.0\r\n0 small.map 4 3 0 0 3 2 3.6\r\n\r\n");
  const auto q = loadMovingAiScenarios(ok, w, 1.0);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_DOUBLE_EQ(q[0].start.x(), 0.5);
  EXPECT_DOUBLE_EQ(q[0].start.y(), 2.5);
  EXPECT_DOUBLE_EQ(q[0].goal.x(), 3.5);
  EXPECT_DOUBLE_EQ(q[0].goal.y(), 0.5);
  EXPECT_DOUBLE_EQ(q[0].optimal_length_m, 3.6);
  expectContains(errorOf([&] { loadMovingAiScenarios(ok, w, 0.5); }),
                 {ok, ":2:", "map size 4 x 3 does not match", "8 x 6"});
  expectContains(errorOf([&] { loadMovingAiScenarios(ok, w, 0.0); }), {ok, "cell size must be positive"});
  const std::string missing = dir.file("absent.scen");
  expectContains(errorOf([&] { loadMovingAiScenarios(missing, w, 1.0); }), {missing, "cannot open"});
}
