// Moving AI benchmark grids (.map) and scenarios (.scen), https://movingai.com/benchmarks/formats.html.
//
// A map cell of cell_size metres becomes k x k world cells (k = cell_size / resolution, a whole number).
// The world's origin (0, 0) is the lower-left corner: map row 0 (the first row in the file) is the north
// edge, so map (col, row) covers x in [col * cs, (col + 1) * cs), y in [(H - 1 - row) * cs, (H - row) * cs).

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/world/WorldLoader.h"

namespace hitmap::world {

namespace {

// The file's lines without line ends (LF or CRLF) and trailing blanks; files in the wild have both.
std::vector<std::string> readLines(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fileError(path, "cannot open the " + what + " (missing or unreadable)"));
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    std::size_t end = line.size();
    while (end > 0 && (line[end - 1] == '\r' || line[end - 1] == ' ' || line[end - 1] == '\t')) --end;
    line.resize(end);
    lines.push_back(line);
  }
  return lines;
}

std::vector<std::string> splitFields(const std::string& line) {
  // Fields are tab-separated in the benchmark files; a tab-free line is split at blanks.
  std::vector<std::string> fields;
  const bool tabs = line.find('\t') != std::string::npos;
  if (tabs) {
    std::size_t begin = 0;
    while (true) {
      const std::size_t end = line.find('\t', begin);
      std::string field = line.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
      const std::size_t a = field.find_first_not_of(' ');
      const std::size_t b = field.find_last_not_of(' ');
      fields.push_back(a == std::string::npos ? "" : field.substr(a, b - a + 1));
      if (end == std::string::npos) break;
      begin = end + 1;
    }
  } else {
    std::istringstream in(line);
    std::string field;
    while (in >> field) fields.push_back(field);
  }
  return fields;
}

bool parseInt(const std::string& text, long& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtol(text.c_str(), &end, 10);
  return *end == '\0' && errno != ERANGE;
}

bool parseDouble(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return *end == '\0' && errno != ERANGE && std::isfinite(value);
}

std::string describeChar(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x21 && u < 0x7f) return std::string("'") + c + "'";
  static const char* const kHex = "0123456789abcdef";
  return std::string("byte 0x") + kHex[u >> 4] + kHex[u & 15];
}

// Passability for a ground robot, per the benchmark's legend: '.' and 'G' ground, 'S' swamp (passable from
// terrain); '@' and 'O' out of bounds, 'T' trees. 'W' is water, traversable only for agents already in the
// water and not passable from terrain: a ground robot cannot enter it, so it is blocked here.
int passability(char c) {
  switch (c) {
    case '.':
    case 'G':
    case 'S':
      return 1;
    case '@':
    case 'O':
    case 'T':
    case 'W':
      return 0;
    default:
      return -1;
  }
}

struct MapHeader {
  long height = -1;
  long width = -1;
  std::size_t first_row = 0;  // index into the lines
};

MapHeader readHeader(const std::string& path, const std::vector<std::string>& lines) {
  MapHeader h;
  bool have_type = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    const std::vector<std::string> f = splitFields(lines[i]);
    if (f.size() == 1 && f[0] == "map") {
      if (!have_type) throw Error(fileError(path, line_no, "'map' before the 'type octile' header line"));
      if (h.height < 0) throw Error(fileError(path, line_no, "header has no 'height H' line before 'map'"));
      if (h.width < 0) throw Error(fileError(path, line_no, "header has no 'width W' line before 'map'"));
      h.first_row = i + 1;
      return h;
    }
    if (f.size() != 2)
      throw Error(
          fileError(path, line_no,
                    "bad header line '" + lines[i] + "' (expected 'type octile', 'height H', 'width W', then 'map')"));
    if (i == 0 && f[0] != "type")
      throw Error(fileError(path, line_no, "a Moving AI map starts with 'type octile', got '" + lines[i] + "'"));
    if (f[0] == "type") {
      if (have_type) throw Error(fileError(path, line_no, "duplicate 'type' header line"));
      if (f[1] != "octile")
        throw Error(fileError(path, line_no, "unsupported map type '" + f[1] + "' (expected octile)"));
      have_type = true;
    } else if (f[0] == "height" || f[0] == "width") {
      long& target = f[0] == "height" ? h.height : h.width;
      if (target >= 0) throw Error(fileError(path, line_no, "duplicate '" + f[0] + "' header line"));
      long v = 0;
      if (!parseInt(f[1], v) || v <= 0 || v > 1000000)
        throw Error(fileError(path, line_no, "'" + f[0] + "' must be a positive integer, got '" + f[1] + "'"));
      target = v;
    } else {
      throw Error(fileError(
          path, line_no,
          "unknown header line '" + lines[i] + "' (expected 'type octile', 'height H', 'width W', then 'map')"));
    }
  }
  throw Error(fileError(path,
                        "header ends without a 'map' line (expected 'type octile', 'height H', 'width W', "
                        "'map', then the rows)"));
}

}  // namespace

World loadMovingAiWorld(const std::string& path, const Options& options) {
  const double cell_size = options.getDouble("cell_size", 1.0);
  if (!(cell_size > 0.0)) throw Error(fileError(path, "option 'cell_size' must be positive (metres per map cell)"));
  const double resolution = options.getDouble("resolution", cell_size);
  if (!(resolution > 0.0)) throw Error(fileError(path, "option 'resolution' must be positive (metres)"));
  const double ratio = cell_size / resolution;
  const long k = std::lround(ratio);
  if (k < 1 || std::abs(ratio - static_cast<double>(k)) > 1e-6 * ratio) {
    std::ostringstream what;
    what << "option 'resolution' (" << resolution << " m) must divide 'cell_size' (" << cell_size
         << " m) into a whole number of world cells";
    throw Error(fileError(path, what.str()));
  }
  const double wall_height = options.getDouble("wall_height", 1.0);
  if (!(wall_height > 0.0)) throw Error(fileError(path, "option 'wall_height' must be positive (metres)"));

  const std::vector<std::string> lines = readLines(path, "Moving AI map");
  const MapHeader h = readHeader(path, lines);
  if (static_cast<double>(h.width) * h.height * k * k > 4.0e8) {
    std::ostringstream what;
    what << "map of " << h.width << " x " << h.height << " cells at " << k << " x " << k
         << " world cells each is too large; use a coarser resolution";
    throw Error(fileError(path, what.str()));
  }

  // The rows' count and widths are checked before the world is allocated: otherwise a few header bytes
  // ("height 20000", "width 20000") make the loader allocate gigabytes before it notices the rows are missing.
  for (long row = 0; row < h.height; ++row) {
    const std::size_t li = h.first_row + static_cast<std::size_t>(row);
    if (li >= lines.size())
      throw Error(
          fileError(path, static_cast<int>(li) + 1,
                    "file ends after " + std::to_string(row) + " of the " + std::to_string(h.height) + " map rows"));
    if (static_cast<long>(lines[li].size()) != h.width)
      throw Error(fileError(path, static_cast<int>(li) + 1,
                            "map row " + std::to_string(row) + " has " + std::to_string(lines[li].size()) +
                                " cells, the header says width " + std::to_string(h.width)));
  }

  World world(std::filesystem::path(path).stem().string(), path, 0.0, 0.0, static_cast<int>(h.width * k),
              static_cast<int>(h.height * k), cell_size / static_cast<double>(k));
  const auto top = static_cast<float>(wall_height);
  std::size_t water = 0;
  for (long row = 0; row < h.height; ++row) {
    const std::size_t li = h.first_row + static_cast<std::size_t>(row);
    const std::string& text = lines[li];
    const int line_no = static_cast<int>(li) + 1;
    const long iy0 = (h.height - 1 - row) * k;
    for (long col = 0; col < h.width; ++col) {
      const int pass = passability(text[static_cast<std::size_t>(col)]);
      if (pass < 0)
        throw Error(fileError(path, line_no,
                              "unexpected " + describeChar(text[static_cast<std::size_t>(col)]) + " at column " +
                                  std::to_string(col + 1) + " (expected . G S passable or @ O T W blocked)"));
      if (pass == 1) continue;
      water += text[static_cast<std::size_t>(col)] == 'W' ? 1 : 0;
      for (long dy = 0; dy < k; ++dy)
        for (long dx = 0; dx < k; ++dx)
          world.setCell(static_cast<int>(col * k + dx), static_cast<int>(iy0 + dy), 0.0f, top);
    }
  }
  for (std::size_t li = h.first_row + static_cast<std::size_t>(h.height); li < lines.size(); ++li)
    if (!lines[li].empty())
      throw Error(
          fileError(path, static_cast<int>(li) + 1, "more rows than the header's height " + std::to_string(h.height)));
  if (water > 0)
    world.warnings().push_back(
        fileError(path, std::to_string(water) + " water cells ('W') are blocked: a ground robot cannot enter them"));
  return world;
}

std::vector<WorldQuery> loadMovingAiScenarios(const std::string& scen_path, const World& map_world,
                                              double cell_size_m) {
  if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m))
    throw Error(fileError(scen_path, "cell size must be positive (metres per map cell)"));
  // The world's size in map cells; a world that is not a whole number of cells cannot be this map.
  const Bounds2 b = map_world.bounds();
  const double wx = b.sizeX() / cell_size_m, wy = b.sizeY() / cell_size_m;
  const long map_w = std::lround(wx), map_h = std::lround(wy);
  if (std::abs(wx - map_w) > 1e-6 * wx || std::abs(wy - map_h) > 1e-6 * wy) {
    std::ostringstream what;
    what << "world '" << map_world.name() << "' (" << b.sizeX() << " x " << b.sizeY() << " m) is not a whole number of "
         << cell_size_m << " m map cells";
    throw Error(fileError(scen_path, what.str()));
  }

  const std::vector<std::string> lines = readLines(scen_path, "Moving AI scenario file");
  std::size_t first = 0;
  while (first < lines.size() && lines[first].empty()) ++first;
  const std::vector<std::string> version =
      first < lines.size() ? splitFields(lines[first]) : std::vector<std::string>{};
  if (version.size() != 2 || version[0] != "version" || (version[1] != "1" && version[1] != "1.0"))
    throw Error(fileError(
        scen_path, static_cast<int>(first) + 1,
        "expected 'version 1' as the first line, got '" + (first < lines.size() ? lines[first] : std::string()) + "'"));

  static const char* const kNames[] = {"bucket",  "map",    "width",  "height",        "start_x",
                                       "start_y", "goal_x", "goal_y", "optimal_length"};
  std::vector<WorldQuery> queries;
  for (std::size_t li = first + 1; li < lines.size(); ++li) {
    if (lines[li].empty()) continue;
    const int line_no = static_cast<int>(li) + 1;
    const std::vector<std::string> f = splitFields(lines[li]);
    if (f.size() != 9)
      throw Error(fileError(scen_path, line_no,
                            "expected 9 fields (bucket map width height start_x start_y goal_x "
                            "goal_y optimal_length), got " +
                                std::to_string(f.size())));
    long v[9] = {};
    for (int i : {0, 2, 3, 4, 5, 6, 7})
      if (!parseInt(f[i], v[i]))
        throw Error(fileError(scen_path, line_no,
                              std::string("field '") + kNames[i] + "' must be an integer, got '" + f[i] + "'"));
    double optimal = 0.0;
    if (!parseDouble(f[8], optimal) || optimal < 0.0)
      throw Error(
          fileError(scen_path, line_no, "field 'optimal_length' must be a non-negative number, got '" + f[8] + "'"));
    if (v[2] != map_w || v[3] != map_h) {
      std::ostringstream what;
      what << "map size " << v[2] << " x " << v[3] << " does not match the world '" << map_world.name() << "' ("
           << map_w << " x " << map_h << " cells of " << cell_size_m << " m)";
      throw Error(fileError(scen_path, line_no, what.str()));
    }
    for (int i : {4, 6}) {
      if (v[i] < 0 || v[i] >= map_w || v[i + 1] < 0 || v[i + 1] >= map_h) {
        std::ostringstream what;
        what << (i == 4 ? "start" : "goal") << " (" << v[i] << ", " << v[i + 1] << ") is outside the " << map_w << " x "
             << map_h << " map";
        throw Error(fileError(scen_path, line_no, what.str()));
      }
    }
    // x is the column, y the row from the top; the world's y grows northwards.
    auto centre = [&](long x, long y) {
      return Vec2(b.min_x + (static_cast<double>(x) + 0.5) * cell_size_m,
                  b.min_y + (static_cast<double>(map_h - y) - 0.5) * cell_size_m);
    };
    WorldQuery q;
    q.start = centre(v[4], v[5]);
    q.goal = centre(v[6], v[7]);
    q.optimal_length_m = optimal * cell_size_m;
    queries.push_back(q);
  }
  return queries;
}

}  // namespace hitmap::world
