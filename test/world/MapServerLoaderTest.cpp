#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "hitmap/common/Error.h"
#include "hitmap/world/WorldLoader.h"
#include "support/Expect.h"
#include "support/SharedData.h"

using hitmap::Options;
using hitmap::world::loadMapServerWorld;
using hitmap::world::World;
namespace fs = std::filesystem;

using hitmap::test::errorOf;
using hitmap::test::expectContains;
using hitmap::test::ScratchDir;

namespace {

// --- The test's own readers, independent of the loader -----------------------------------------------------

struct TestPgm {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row 0 = top
  int at(int col, int row) const { return pixels[static_cast<std::size_t>(row) * width + col]; }
};

TestPgm readTestPgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  in >> magic;
  EXPECT_EQ(magic, "P5") << path;
  std::vector<int> numbers;
  while (numbers.size() < 3) {
    in >> std::ws;
    if (in.peek() == '#') {
      std::string comment;
      std::getline(in, comment);
      continue;
    }
    int v = 0;
    in >> v;
    numbers.push_back(v);
  }
  in.get();  // the single whitespace before the samples
  TestPgm pgm;
  pgm.width = numbers[0];
  pgm.height = numbers[1];
  EXPECT_EQ(numbers[2], 255) << path;
  pgm.pixels.resize(static_cast<std::size_t>(pgm.width) * pgm.height);
  in.read(reinterpret_cast<char*>(pgm.pixels.data()), static_cast<std::streamsize>(pgm.pixels.size()));
  EXPECT_EQ(in.gcount(), static_cast<std::streamsize>(pgm.pixels.size())) << path;
  return pgm;
}

struct TestYaml {
  std::string image;
  double resolution = 0, origin_x = 0, origin_y = 0, occupied = 0, free = 0;
  int negate = 0;
};

// "key: value" lines as the two shared YAMLs have them.
TestYaml readTestYaml(const std::string& path) {
  TestYaml y;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t colon = line.find(':');
    const std::string key = line.substr(0, colon);
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(' '));
    if (key == "image") y.image = value;
    if (key == "resolution") y.resolution = std::stod(value);
    if (key == "negate") y.negate = std::stoi(value);
    if (key == "occupied_thresh") y.occupied = std::stod(value);
    if (key == "free_thresh") y.free = std::stod(value);
    if (key == "origin") {
      for (char& c : value)
        if (c == '[' || c == ']' || c == ',') c = ' ';
      std::istringstream s(value);
      s >> y.origin_x >> y.origin_y;
    }
  }
  return y;
}

enum class Px { kFree, kOccupied, kUnknown };

Px trinaryClass(int v, const TestYaml& y) {
  const double p = (255.0 - v) / 255.0;
  if (p > y.occupied) return Px::kOccupied;
  if (p < y.free) return Px::kFree;
  return Px::kUnknown;
}

struct Counts {
  std::size_t free = 0, occupied = 0, unknown = 0;
};

Counts countTrinary(const TestPgm& pgm, const TestYaml& y) {
  Counts c;
  for (std::uint8_t v : pgm.pixels) {
    const Px k = trinaryClass(v, y);
    (k == Px::kFree ? c.free : k == Px::kOccupied ? c.occupied : c.unknown)++;
  }
  return c;
}

// Centre of pixel (col, row) in world metres: the origin is the lower-left pixel, row 0 the top.
hitmap::Vec2 pixelCentre(const TestYaml& y, const TestPgm& pgm, int col, int row) {
  return {y.origin_x + (col + 0.5) * y.resolution, y.origin_y + (pgm.height - row - 0.5) * y.resolution};
}

// --- Temp files and error checks --------------------------------------------------------------------------

std::string pgmBytes(int w, int h, const std::vector<int>& v) {
  std::string s = "P5\n# test\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  for (int x : v) s.push_back(static_cast<char>(x));
  return s;
}

std::string yamlFor(const std::string& image, const std::string& extra = "", const std::string& mode = "") {
  return "image: " + image + "\nresolution: 0.1\norigin: [1.5, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n" +
         "free_thresh: 0.196\n" + (mode.empty() ? "" : "mode: " + mode + "\n") + extra;
}

Options opts(std::initializer_list<std::pair<std::string, std::string>> kv) {
  Options o("test");
  for (const auto& [k, v] : kv) o.set(k, v);
  return o;
}

// Height of the world at a pixel of a small test image laid out like yamlFor() (origin (1.5, -2), 0.1 m).
double heightAtPixel(const World& w, int image_h, int col, int row) {
  return w.surfaceHeight(1.5 + (col + 0.5) * 0.1, -2.0 + (image_h - row - 0.5) * 0.1);
}

// --- Real maps ------------------------------------------------------------------------------------------

void checkRealMap(const std::string& yaml_rel, const std::string& expected_name) {
  const std::string yaml = hitmap::test::sharedData(yaml_rel);
  const TestYaml y = readTestYaml(yaml);
  const TestPgm pgm = readTestPgm((fs::path(yaml).parent_path() / y.image).string());
  const Counts c = countTrinary(pgm, y);
  SCOPED_TRACE(yaml_rel + ": " + std::to_string(pgm.width) + "x" + std::to_string(pgm.height) + " occupied " +
               std::to_string(c.occupied) + " free " + std::to_string(c.free) + " unknown " +
               std::to_string(c.unknown));

  const World w = loadMapServerWorld(yaml, Options(yaml));
  EXPECT_EQ(w.name(), expected_name);
  EXPECT_EQ(w.source(), yaml);
  EXPECT_TRUE(w.warnings().empty());
  ASSERT_EQ(w.sizeX(), pgm.width);
  ASSERT_EQ(w.sizeY(), pgm.height);
  EXPECT_DOUBLE_EQ(w.resolution(), y.resolution);
  EXPECT_NEAR(w.bounds().min_x, y.origin_x, 1e-12);
  EXPECT_NEAR(w.bounds().min_y, y.origin_y, 1e-12);
  EXPECT_NEAR(w.bounds().max_x, y.origin_x + pgm.width * y.resolution, 1e-9);
  EXPECT_NEAR(w.bounds().max_y, y.origin_y + pgm.height * y.resolution, 1e-9);
  EXPECT_EQ(w.cellCount(), pgm.pixels.size());
  EXPECT_EQ(w.blockedCellCount(), c.occupied + c.unknown);  // unknown is blocked by default
  EXPECT_EQ(w.voidCellCount(), 0u);
  EXPECT_FLOAT_EQ(static_cast<float>(w.maxTop()), 1.0f);

  const World open = loadMapServerWorld(yaml, opts({{"unknown", "free"}, {"wall_height", "0.3"}}));
  EXPECT_EQ(open.blockedCellCount(), c.occupied);
  EXPECT_EQ(open.cellCount() - open.blockedCellCount(), c.free + c.unknown);
  EXPECT_FLOAT_EQ(static_cast<float>(open.maxTop()), 0.3f);

  // The row flip: an occupied pixel whose vertical mirror is free lands on a wall, its mirror on floor.
  int checked = 0;
  for (int row = 0; row < pgm.height && checked < 3; ++row) {
    for (int col = 0; col < pgm.width && checked < 3; ++col) {
      const int mirror = pgm.height - 1 - row;
      if (trinaryClass(pgm.at(col, row), y) != Px::kOccupied || trinaryClass(pgm.at(col, mirror), y) != Px::kFree)
        continue;
      SCOPED_TRACE("pixel col " + std::to_string(col) + " row " + std::to_string(row));
      const hitmap::Vec2 p = pixelCentre(y, pgm, col, row);
      int ix = -1, iy = -1;
      ASSERT_TRUE(open.cellOf(p.x(), p.y(), ix, iy));
      EXPECT_EQ(ix, col);
      EXPECT_EQ(iy, pgm.height - 1 - row);
      EXPECT_TRUE(open.isBlocked(ix, iy));
      EXPECT_FLOAT_EQ(static_cast<float>(open.surfaceHeight(p.x(), p.y())), 0.3f);
      const hitmap::Vec2 q = pixelCentre(y, pgm, col, mirror);
      EXPECT_DOUBLE_EQ(open.surfaceHeight(q.x(), q.y()), 0.0);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3);
  // The top-left pixel is the north-west cell, the bottom-right one the south-east cell.
  const auto classAt = [&](int col, int row) { return trinaryClass(pgm.at(col, row), y); };
  EXPECT_EQ(w.isBlocked(0, pgm.height - 1), classAt(0, 0) != Px::kFree);
  EXPECT_EQ(open.isBlocked(pgm.width - 1, 0), classAt(pgm.width - 1, pgm.height - 1) == Px::kOccupied);
}

}  // namespace

TEST(MapServerLoader, Turtlebot3WorldMatchesItsPixels) {
  HITMAP_REQUIRE_SHARED_DATA("maps/turtlebot3_world/turtlebot3_world.yaml");
  checkRealMap("maps/turtlebot3_world/turtlebot3_world.yaml", "turtlebot3_world");
}

TEST(MapServerLoader, WillowGarageMatchesItsPixels) {
  HITMAP_REQUIRE_SHARED_DATA("maps/willow_garage/willow-full-0.05.yaml");
  checkRealMap("maps/willow_garage/willow-full-0.05.yaml", "willow-full-0.05");
}

TEST(MapServerLoader, WillowGarageInScaleModeWallsFromCostAtLeastFifty) {
  HITMAP_REQUIRE_SHARED_DATA("maps/willow_garage/willow-full-0.05.pgm");
  const std::string pgm_path = hitmap::test::sharedData("maps/willow_garage/willow-full-0.05.pgm");
  const TestPgm pgm = readTestPgm(pgm_path);
  std::size_t walls = 0;
  for (std::uint8_t v : pgm.pixels) {
    const double p = (255.0 - v) / 255.0;
    const double cost = 99.0 * (p - 0.196) / (0.65 - 0.196);
    if (p > 0.65 || (p >= 0.196 && cost >= 50.0)) ++walls;
  }
  ScratchDir dir;
  const std::string yaml = dir.write("willow_scale.yaml", yamlFor(pgm_path, "", "scale"));
  const World w = loadMapServerWorld(yaml, Options(yaml));
  SCOPED_TRACE("walls " + std::to_string(walls));
  EXPECT_EQ(w.blockedCellCount(), walls);
  // Scale mode leaves no unknown band, so the unknown option changes nothing.
  EXPECT_EQ(loadMapServerWorld(yaml, opts({{"unknown", "free"}})).blockedCellCount(), walls);
}

TEST(MapServerLoader, NegateSwapsFreeAndOccupied) {
  HITMAP_REQUIRE_SHARED_DATA("maps/turtlebot3_world/turtlebot3_world.pgm");
  const std::string pgm_path = hitmap::test::sharedData("maps/turtlebot3_world/turtlebot3_world.pgm");
  const TestPgm pgm = readTestPgm(pgm_path);
  TestYaml y;
  y.occupied = 0.65;
  y.free = 0.196;
  Counts c;
  for (std::uint8_t v : pgm.pixels) {
    const Px k = trinaryClass(255 - v, y);
    (k == Px::kFree ? c.free : k == Px::kOccupied ? c.occupied : c.unknown)++;
  }
  ScratchDir dir;
  std::string text = yamlFor(pgm_path);
  text.replace(text.find("negate: 0"), 9, "negate: 1");
  const std::string yaml = dir.write("negated.yaml", text);
  SCOPED_TRACE("negated occupied " + std::to_string(c.occupied) + " unknown " + std::to_string(c.unknown));
  EXPECT_EQ(loadMapServerWorld(yaml, Options(yaml)).blockedCellCount(), c.occupied + c.unknown);
  EXPECT_EQ(loadMapServerWorld(yaml, opts({{"unknown", "free"}})).blockedCellCount(), c.occupied);
}

// --- Small images with hand-computed classes --------------------------------------------------------------

namespace {
// 4 x 3 pixels. With thresholds (0.65, 0.196): 89 -> p 0.651 occupied, 90 -> 0.647 unknown, 205 -> 0.196078
// unknown, 206 -> 0.192 free.
const std::vector<int> kPixels = {0,   254, 205, 89,   //
                                  90,  206, 255, 100,  //
                                  254, 254, 0,   254};
// 1 wall, 0 floor, -1 unknown.
const std::vector<int> kTrinary = {1,  0, -1, 1,   //
                                   -1, 0, 0,  -1,  //
                                   0,  0, 1,  0};

void expectCells(const World& w, const std::vector<int>& classes, bool unknown_blocked, float wall = 1.0f) {
  ASSERT_EQ(w.sizeX(), 4);
  ASSERT_EQ(w.sizeY(), 3);
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 4; ++col) {
      const int k = classes[static_cast<std::size_t>(row) * 4 + col];
      const bool wall_here = k == 1 || (k == -1 && unknown_blocked);
      EXPECT_FLOAT_EQ(static_cast<float>(heightAtPixel(w, 3, col, row)), wall_here ? wall : 0.0f)
          << "pixel col " << col << " row " << row;
    }
  }
}
}  // namespace

TEST(MapServerLoader, SmallPgmLandsOnTheRightCells) {
  ScratchDir dir;
  dir.write("tiny.pgm", pgmBytes(4, 3, kPixels));
  const std::string yaml = dir.write("tiny.yaml", yamlFor("tiny.pgm"));
  const World w = loadMapServerWorld(yaml, Options(yaml));
  EXPECT_EQ(w.name(), "tiny");
  EXPECT_NEAR(w.bounds().min_x, 1.5, 1e-12);
  EXPECT_NEAR(w.bounds().max_x, 1.9, 1e-12);
  EXPECT_NEAR(w.bounds().min_y, -2.0, 1e-12);
  EXPECT_NEAR(w.bounds().max_y, -1.7, 1e-12);
  expectCells(w, kTrinary, true);
  expectCells(loadMapServerWorld(yaml, opts({{"unknown", "free"}, {"wall_height", "2.5"}})), kTrinary, false, 2.5f);
  // Pixel (col 3, row 0), the top-right, is the north-east cell (3, 2).
  EXPECT_TRUE(w.isBlocked(3, 2));
  EXPECT_FALSE(w.isBlocked(3, 0));
}

TEST(MapServerLoader, AsciiPgmAnd16BitPgmReadLikeBinary) {
  ScratchDir dir;
  std::string ascii = "P2\n4 3\n# comment between header fields\n255\n";
  for (int v : kPixels) ascii += std::to_string(v) + " ";
  dir.write("ascii.pgm", ascii);
  const std::string yaml = dir.write("ascii.yaml", yamlFor("ascii.pgm"));
  expectCells(loadMapServerWorld(yaml, Options(yaml)), kTrinary, true);

  std::string wide = "P5\n4 3\n65535\n";
  for (int v : kPixels) {
    const int w16 = v * 257;  // the same shade at 16 bit
    wide.push_back(static_cast<char>(w16 >> 8));
    wide.push_back(static_cast<char>(w16 & 255));
  }
  dir.write("wide.pgm", wide);
  const std::string yaml16 = dir.write("wide.yaml", yamlFor("wide.pgm"));
  expectCells(loadMapServerWorld(yaml16, Options(yaml16)), kTrinary, true);
}

TEST(MapServerLoader, PngChannelsAreAveragedAndAlphaMeansUnknown) {
  ScratchDir dir;
  cv::Mat gray(3, 4, CV_8UC1);
  for (int i = 0; i < 12; ++i) gray.at<std::uint8_t>(i / 4, i % 4) = static_cast<std::uint8_t>(kPixels[i]);
  ASSERT_TRUE(cv::imwrite(dir.file("gray.png"), gray));
  const std::string yaml = dir.write("gray.yaml", yamlFor("gray.png"));
  expectCells(loadMapServerWorld(yaml, Options(yaml)), kTrinary, true);

  // Colour: (0, 0, 255) averages to 85 (p 0.667, occupied); (255, 255, 0) to 170 (p 0.333, unknown).
  cv::Mat colour(3, 4, CV_8UC4, cv::Scalar(254, 254, 254, 255));
  colour.at<cv::Vec4b>(0, 0) = cv::Vec4b(0, 0, 255, 255);
  colour.at<cv::Vec4b>(0, 1) = cv::Vec4b(255, 255, 0, 255);
  colour.at<cv::Vec4b>(1, 2) = cv::Vec4b(254, 254, 254, 128);  // free shade, half transparent: unknown
  colour.at<cv::Vec4b>(2, 3) = cv::Vec4b(0, 0, 0, 254);        // occupied shade, not quite opaque: unknown
  ASSERT_TRUE(cv::imwrite(dir.file("colour.png"), colour));
  const std::string cyaml = dir.write("colour.yaml", yamlFor("colour.png"));
  const std::vector<int> expected = {1, -1, 0,  0,  //
                                     0, 0,  -1, 0,  //
                                     0, 0,  0,  -1};
  expectCells(loadMapServerWorld(cyaml, Options(cyaml)), expected, true);
  expectCells(loadMapServerWorld(cyaml, opts({{"unknown", "free"}})), expected, false);
}

TEST(MapServerLoader, ScaleModeSplitsTheBandAtCostFifty) {
  // The band's cost 99 (p - 0.196) / 0.454 reaches 50 at p = 0.42529, between v = 146 (p 0.4275, cost 50.5,
  // wall) and v = 147 (p 0.4235, cost 49.6, floor).
  ScratchDir dir;
  dir.write("scale.pgm", pgmBytes(4, 3,
                                  {146, 147, 0, 254,   //
                                   205, 90, 128, 160,  //
                                   206, 89, 200, 60}));
  const std::string yaml = dir.write("scale.yaml", yamlFor("scale.pgm", "", "scale"));
  // 205: p 0.196078, cost 0.017 floor; 90: cost 98.2 wall; 128: cost 65.9 wall; 160: cost 38.5 floor;
  // 200: p 0.2157, cost 4.3 floor; 60: p 0.765 occupied.
  const std::vector<int> expected = {1, 0, 1, 0,  //
                                     0, 1, 1, 0,  //
                                     0, 1, 0, 1};
  expectCells(loadMapServerWorld(yaml, Options(yaml)), expected, true);
}

TEST(MapServerLoader, RawModeReadsOccupancyPercent) {
  ScratchDir dir;
  dir.write("raw.pgm", pgmBytes(4, 3,
                                {0, 49, 50, 100,    //
                                 101, 255, 65, 10,  //
                                 20, 99, 1, 254}));
  // negate is ignored in raw mode (with a warning), as nav2 does.
  std::string text = yamlFor("raw.pgm", "", "raw");
  text.replace(text.find("negate: 0"), 9, "negate: 1");
  const std::string yaml = dir.write("raw.yaml", text);
  const std::vector<int> expected = {0,  0,  1, 1,  //
                                     -1, -1, 1, 0,  //
                                     0,  1,  0, -1};
  const World w = loadMapServerWorld(yaml, Options(yaml));
  expectCells(w, expected, true);
  expectCells(loadMapServerWorld(yaml, opts({{"unknown", "free"}})), expected, false);
  ASSERT_EQ(w.warnings().size(), 1u);
  expectContains(w.warnings()[0], {yaml, "negate is ignored in raw mode"});
}

TEST(MapServerLoader, UnknownKeysAndOriginYawAreWarnings) {
  ScratchDir dir;
  dir.write("tiny.pgm", pgmBytes(4, 3, kPixels));
  std::string text = yamlFor("tiny.pgm", "frame_id: map\n");
  text.replace(text.find("0.0]"), 4, "0.5]");
  const std::string yaml = dir.write("warn.yaml", text);
  const World w = loadMapServerWorld(yaml, Options(yaml));
  ASSERT_EQ(w.warnings().size(), 2u);
  expectContains(w.warnings()[0], {yaml + ":7:", "unknown key 'frame_id'"});
  expectContains(w.warnings()[1], {yaml + ":3:", "origin yaw 0.5", "ignored"});
  expectCells(w, kTrinary, true);  // the yaw does not rotate the grid
}

// --- Bad input ----------------------------------------------------------------------------------------------

TEST(MapServerLoader, YamlErrorsNameTheFileTheKeyAndTheLine) {
  ScratchDir dir;
  dir.write("tiny.pgm", pgmBytes(4, 3, kPixels));
  const std::string good = yamlFor("tiny.pgm");
  auto without = [&](const std::string& key) {
    std::istringstream in(good);
    std::string line, out;
    while (std::getline(in, line))
      if (line.rfind(key + ":", 0) != 0) out += line + "\n";
    return out;
  };
  auto with = [&](const std::string& key, const std::string& value) {
    std::istringstream in(good);
    std::string line, out;
    while (std::getline(in, line)) out += (line.rfind(key + ":", 0) == 0 ? key + ": " + value : line) + "\n";
    return out;
  };
  struct Case {
    std::string name, content;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"no_image", without("image"), {"missing required key 'image'"}},
      {"no_resolution", without("resolution"), {"missing required key 'resolution'"}},
      {"no_origin", without("origin"), {"missing required key 'origin'"}},
      {"no_negate", without("negate"), {"missing required key 'negate'"}},
      {"no_occupied", without("occupied_thresh"), {"missing required key 'occupied_thresh'"}},
      {"no_free", without("free_thresh"), {"missing required key 'free_thresh'"}},
      {"resolution_text", with("resolution", "\"abc\""), {":2:", "'resolution' must be a finite number", "abc"}},
      {"resolution_negative", with("resolution", "-0.05"), {":2:", "'resolution' must be positive", "-0.05"}},
      {"resolution_zero", with("resolution", "0"), {":2:", "'resolution' must be positive"}},
      {"origin_two", with("origin", "[1.0, 2.0]"), {":3:", "'origin' must be a list of 3 numbers", "got 2"}},
      {"origin_text", with("origin", "[a, 0, 0]"), {":3:", "'origin' must be a finite number", "'a'"}},
      {"origin_scalar", with("origin", "5"), {":3:", "'origin' must be a list of 3 numbers"}},
      {"negate_maybe", with("negate", "maybe"), {":4:", "'negate' must be 0, 1, true or false", "maybe"}},
      {"negate_two", with("negate", "2"), {":4:", "'negate' must be 0, 1"}},
      {"occupied_above_one", with("occupied_thresh", "1.5"), {":5:", "'occupied_thresh' must lie in [0, 1]"}},
      {"free_negative", with("free_thresh", "-0.1"), {":6:", "'free_thresh' must lie in [0, 1]"}},
      {"free_above_occupied",
       with("free_thresh", "0.7"),
       {":6:", "'free_thresh' (0.7) must be below 'occupied_thresh'"}},
      {"free_equals_occupied", with("free_thresh", "0.65"), {":6:", "must be below 'occupied_thresh'"}},
      {"mode_unknown", good + "mode: fancy\n", {":7:", "'mode' must be trinary, scale or raw", "fancy"}},
      {"image_list", with("image", "[a, b]"), {":1:", "'image' must be a file name"}},
      {"malformed", good + "extra: [unclosed\n", {"malformed YAML"}},
      {"bad_indent", "image: tiny.pgm\n  resolution: 0.1\n", {":2:", "malformed YAML"}},
      {"not_a_map", "- image\n- tiny.pgm\n", {"expected a mapping"}},
      {"empty", "", {"expected a mapping"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string yaml = dir.write(c.name + ".yaml", c.content);
    const std::string message = errorOf([&] { loadMapServerWorld(yaml, Options(yaml)); });
    expectContains(message, {yaml});
    for (const auto& part : c.expected) expectContains(message, {part});
  }
  const std::string missing = dir.file("absent.yaml");
  expectContains(errorOf([&] { loadMapServerWorld(missing, Options(missing)); }), {missing, "cannot open"});
}

TEST(MapServerLoader, ImageErrorsNameTheImageAndTheYaml) {
  ScratchDir dir;
  // Missing image: the message names the image path and the YAML line that refers to it.
  const std::string missing_yaml = dir.write("missing.yaml", yamlFor("nowhere.pgm"));
  expectContains(errorOf([&] { loadMapServerWorld(missing_yaml, Options(missing_yaml)); }),
                 {missing_yaml + ":1:", dir.file("nowhere.pgm"), "not found"});

  // Truncated binary PGM: the header promises 12 pixels, the file holds 7.
  std::string truncated = pgmBytes(4, 3, kPixels);
  truncated.resize(truncated.size() - 5);
  dir.write("short.pgm", truncated);
  const std::string short_yaml = dir.write("short.yaml", yamlFor("short.pgm"));
  expectContains(errorOf([&] { loadMapServerWorld(short_yaml, Options(short_yaml)); }),
                 {dir.file("short.pgm"), short_yaml, "truncated PGM", "12 bytes", "holds 7"});

  // A real map cut in half.
  if (fs::exists(hitmap::test::sharedData("maps/turtlebot3_world/turtlebot3_world.pgm"))) {
    std::ifstream in(hitmap::test::sharedData("maps/turtlebot3_world/turtlebot3_world.pgm"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    dir.write("half.pgm", bytes.substr(0, bytes.size() / 2));
    const std::string half_yaml = dir.write("half.yaml", yamlFor("half.pgm"));
    expectContains(errorOf([&] { loadMapServerWorld(half_yaml, Options(half_yaml)); }),
                   {dir.file("half.pgm"), "truncated PGM", "147456 bytes"});
  }

  // Truncated ASCII PGM, and a header with no size.
  dir.write("short_ascii.pgm", "P2\n4 3\n255\n0 1 2 3 4\n");
  const std::string ascii_yaml = dir.write("short_ascii.yaml", yamlFor("short_ascii.pgm"));
  expectContains(errorOf([&] { loadMapServerWorld(ascii_yaml, Options(ascii_yaml)); }),
                 {dir.file("short_ascii.pgm"), "truncated PGM", "holds 5"});
  dir.write("headless.pgm", "P5\n# nothing else\n");
  const std::string headless_yaml = dir.write("headless.yaml", yamlFor("headless.pgm"));
  expectContains(errorOf([&] { loadMapServerWorld(headless_yaml, Options(headless_yaml)); }),
                 {dir.file("headless.pgm"), "malformed PGM header"});

  // Corrupt PNG: a valid signature followed by garbage; and a valid PNG cut short.
  dir.write("corrupt.png", std::string("\x89PNG\r\n\x1a\n", 8) + std::string(200, 'x'));
  const std::string corrupt_yaml = dir.write("corrupt.yaml", yamlFor("corrupt.png"));
  expectContains(errorOf([&] { loadMapServerWorld(corrupt_yaml, Options(corrupt_yaml)); }),
                 {dir.file("corrupt.png"), corrupt_yaml, "cannot decode"});
  cv::Mat noise(64, 64, CV_8UC1);
  for (int i = 0; i < 64 * 64; ++i)
    noise.at<std::uint8_t>(i / 64, i % 64) = static_cast<std::uint8_t>((i * 7919) % 251);
  std::vector<std::uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", noise, png));
  dir.write("cut.png", std::string(png.begin(), png.begin() + static_cast<long>(png.size() / 2)));
  const std::string cut_yaml = dir.write("cut.yaml", yamlFor("cut.png"));
  expectContains(errorOf([&] { loadMapServerWorld(cut_yaml, Options(cut_yaml)); }),
                 {dir.file("cut.png"), "cannot decode"});

  // An empty image file.
  dir.write("empty.png", "");
  const std::string empty_yaml = dir.write("empty.yaml", yamlFor("empty.png"));
  expectContains(errorOf([&] { loadMapServerWorld(empty_yaml, Options(empty_yaml)); }),
                 {empty_yaml, dir.file("empty.png"), "empty"});
}

TEST(MapServerLoader, BadOptionsAreRefused) {
  ScratchDir dir;
  dir.write("tiny.pgm", pgmBytes(4, 3, kPixels));
  const std::string yaml = dir.write("tiny.yaml", yamlFor("tiny.pgm"));
  expectContains(errorOf([&] {
                   loadMapServerWorld(yaml, opts({{"unknown", "maybe"}}));
                 }),
                 {yaml, "option 'unknown' must be blocked or free", "maybe"});
  expectContains(errorOf([&] {
                   loadMapServerWorld(yaml, opts({{"wall_height", "-1"}}));
                 }),
                 {yaml, "option 'wall_height' must be positive"});
}
