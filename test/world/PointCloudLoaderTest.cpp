// loadPcdWorld() and loadOctomapWorld(): small files written here with known content, the two real files of
// ../shared/data checked against truth computed by this test (its own PCD parser, OctoMap's own queries), and
// bad input that must throw hitmap::Error naming the file.

#include <octomap/OcTree.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Options.h"
#include "hitmap/common/Rng.h"
#include "hitmap/common/Timer.h"
#include "hitmap/world/WorldLoader.h"
#include "support/SharedData.h"

namespace fs = std::filesystem;
using hitmap::Options;
using hitmap::world::loadOctomapWorld;
using hitmap::world::loadPcdWorld;
using hitmap::world::World;

namespace {

const char* const kVelodyne = "clouds/outdoor_velodyne/251370668.pcd";
const char* const kFr079 = "clouds/fr079/geb079.bt";

class PointCloudLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("hitmap_pcl_" + std::string(info->name()) + "_" + std::to_string(hitmap::Rng(std::random_device{}()).next()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  fs::path dir_;
};

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const hitmap::Error& e) {
    return e.what();
  }
  return "(no hitmap::Error thrown)";
}

// The message names the file and says what is wrong.
void expectError(const std::function<void()>& f, const std::string& path, const std::string& what) {
  const std::string message = errorOf(f);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find(what), std::string::npos) << message;
}

std::string pcdHeader(const std::string& fields, std::size_t points, const std::string& data) {
  std::string sizes, types, counts;
  std::istringstream names(fields);
  for (std::string f; names >> f;) {
    sizes += " 4";
    types += " F";
    counts += " 1";
  }
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE" + sizes + "\nTYPE" +
         types + "\nCOUNT" + counts + "\nWIDTH " + std::to_string(points) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(points) + "\nDATA " + data + "\n";
}

std::string binaryPcd(const std::vector<hitmap::Vec3>& points) {
  std::string out = pcdHeader("x y z", points.size(), "binary");
  for (const auto& p : points) {
    const float xyz[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
    out.append(reinterpret_cast<const char*>(xyz), sizeof(xyz));
  }
  return out;
}

// A PCD body read by this test's own code: float fields x, y, z at their offsets (binary or ascii DATA).
struct Cloud {
  std::vector<hitmap::Vec3> points;
};

Cloud parsePcd(const std::string& path) {
  const std::string bytes = readAll(path);
  std::istringstream in(bytes);
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::size_t n = 0;
  std::string data, line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "FIELDS") {
      for (std::string w; words >> w;) fields.push_back(w);
    } else if (key == "SIZE") {
      for (int v; words >> v;) sizes.push_back(v);
    } else if (key == "COUNT") {
      for (int v; words >> v;) counts.push_back(v);
    } else if (key == "POINTS") {
      words >> n;
    } else if (key == "DATA") {
      words >> data;
      break;
    }
  }
  EXPECT_EQ(data, "binary") << "this parser reads binary PCD only";
  std::size_t step = 0;
  int ox = -1, oy = -1, oz = -1;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i] == "x") ox = static_cast<int>(step);
    if (fields[i] == "y") oy = static_cast<int>(step);
    if (fields[i] == "z") oz = static_cast<int>(step);
    step += static_cast<std::size_t>(sizes[i] * counts[i]);
  }
  const std::size_t body = static_cast<std::size_t>(in.tellg());
  EXPECT_GE(bytes.size(), body + n * step);
  Cloud cloud;
  for (std::size_t i = 0; i < n && body + (i + 1) * step <= bytes.size(); ++i) {
    float x, y, z;
    std::memcpy(&x, bytes.data() + body + i * step + ox, 4);
    std::memcpy(&y, bytes.data() + body + i * step + oy, 4);
    std::memcpy(&z, bytes.data() + body + i * step + oz, 4);
    cloud.points.emplace_back(x, y, z);
  }
  return cloud;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

// --- Small files with known content ------------------------------------------------------------------------

TEST_F(PointCloudLoader, AsciiPcdWithNanPointsGivesExactWorld) {
  // A 1 x 0.5 m floor at z = -1.2 (points at the cell centres of a 0.1 m grid) with a post of height 0.4 at
  // cell (3, 2), two NaN points and one inf point.
  std::string body = "0 2 -1.2 7\n0.999 2.499 -1.2 7\n";  // the corners: 10 x 5 cells from (0, 2)
  int points = 2;
  for (int iy = 0; iy < 5; ++iy) {
    for (int ix = 0; ix < 10; ++ix) {
      body += std::to_string(0.05 + 0.1 * ix) + " " + std::to_string(2.05 + 0.1 * iy) + " -1.2 7\n";
      ++points;
    }
  }
  body += "0.35 2.25 -0.8 7\nnan nan nan 7\n0.5 nan 1 7\ninf 0 0 7\n";
  points += 4;
  const std::string path = write("floor.pcd", pcdHeader("x y z intensity", points, "ascii") + body);
  const World w = loadPcdWorld(path, Options(path));
  EXPECT_EQ(w.name(), "floor");
  EXPECT_EQ(w.source(), path);
  EXPECT_NEAR(w.bounds().min_x, 0.0, 1e-6);
  EXPECT_NEAR(w.bounds().min_y, 2.0, 1e-6);
  EXPECT_EQ(w.sizeX(), 10);
  EXPECT_EQ(w.sizeY(), 5);
  EXPECT_EQ(w.voidCellCount(), 0u);
  EXPECT_EQ(w.blockedCellCount(), 1u);
  EXPECT_FLOAT_EQ(w.ground(3, 2), -1.2f);
  EXPECT_FLOAT_EQ(w.top(3, 2), -0.8f);
  EXPECT_FLOAT_EQ(w.ground(0, 0), -1.2f);
  ASSERT_EQ(w.warnings().size(), 1u);
  EXPECT_NE(w.warnings()[0].find("3 of 56 points are NaN/inf"), std::string::npos) << w.warnings()[0];
}

TEST_F(PointCloudLoader, BinaryPcdReadsEveryOption) {
  std::vector<hitmap::Vec3> pts;
  for (int i = 0; i < 20; ++i) pts.emplace_back(0.01 * i, 0.0, 0.0);
  pts.emplace_back(0.05, 0.0, -0.5);  // a low outlier
  pts.emplace_back(0.0, 0.0, 0.0);    // the no-return marker, dropped by default
  const std::string path = write("line.pcd", binaryPcd(pts));
  Options options(path);
  options.set("resolution", "0.2");
  options.set("ceiling", "0.3");
  options.set("min_points", "3");
  options.set("ground_band", "0.05");
  options.set("fill_holes", "0");
  options.set("drop_origin", "true");
  const World w = loadPcdWorld(path, options);
  EXPECT_NO_THROW(options.requireAllUsed());  // what loadWorld() checks after the loader
  EXPECT_DOUBLE_EQ(w.resolution(), 0.2);
  EXPECT_EQ(w.sizeX(), 1);
  EXPECT_FLOAT_EQ(w.ground(0, 0), 0.0f);  // the outlier is not dense enough
  ASSERT_EQ(w.warnings().size(), 1u);
  EXPECT_NE(w.warnings()[0].find("(0, 0, 0)"), std::string::npos);

  Options unknown(path);
  unknown.set("resolutoin", "0.2");
  loadPcdWorld(path, unknown);
  expectError([&] { unknown.requireAllUsed(); }, path, "unknown option 'resolutoin'");
}

TEST_F(PointCloudLoader, OctomapCoarseLeavesCoverTheirFootprint) {
  // A floor layer of 0.1 m voxels at z in [0, 0.1) over [0, 1.6) x [0, 0.8), and one solid cube of 0.4 m
  // (4 x 4 x 4 voxels, aligned so that pruning turns it into a single coarse leaf) standing on it.
  octomap::OcTree tree(0.1);
  for (int ix = 0; ix < 16; ++ix)
    for (int iy = 0; iy < 8; ++iy) tree.updateNode(octomap::point3d(0.05f + 0.1f * ix, 0.05f + 0.1f * iy, 0.05f), true);
  for (int ix = 8; ix < 12; ++ix)
    for (int iy = 0; iy < 4; ++iy)
      for (int iz = 1; iz < 5; ++iz)
        tree.updateNode(octomap::point3d(0.05f + 0.1f * ix, 0.05f + 0.1f * iy, 0.05f + 0.1f * iz), true);
  tree.updateNode(octomap::point3d(0.05f, 0.05f, 1.85f), false);  // a free leaf: ignored
  for (int i = 0; i < 4; ++i) tree.updateNode(octomap::point3d(0.05f, 0.75f, 1.55f), true);  // above the cut
  tree.prune();
  int coarse = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
    if (tree.isNodeOccupied(*it) && it.getDepth() < tree.getTreeDepth()) ++coarse;
  ASSERT_GE(coarse, 1) << "the cube should have been pruned into a coarse leaf";
  std::ostringstream bytes;
  ASSERT_TRUE(tree.writeBinary(bytes));
  const std::string path = write("cube.bt", bytes.str());

  Options options(path);
  options.set("resolution", "0.05");  // finer than the voxels: every 0.05 m cell under a voxel is covered
  options.set("ground_band", "0.05");  // keeps the cube's lowest voxel (0.1 m above the floor's) out of the band
  const World w = loadOctomapWorld(path, options);
  EXPECT_EQ(w.name(), "cube");
  EXPECT_EQ(w.source(), path);
  EXPECT_NEAR(w.bounds().min_x, 0.0, 1e-6);
  EXPECT_NEAR(w.bounds().min_y, 0.0, 1e-6);
  ASSERT_EQ(w.sizeX(), 32);
  ASSERT_EQ(w.sizeY(), 16);
  EXPECT_EQ(w.voidCellCount(), 0u);
  std::size_t blocked = 0;
  for (int iy = 0; iy < w.sizeY(); ++iy) {
    for (int ix = 0; ix < w.sizeX(); ++ix) {
      const bool cube = ix >= 16 && ix < 24 && iy < 8;
      EXPECT_NEAR(w.ground(ix, iy), 0.05, 1e-6) << ix << "," << iy;
      EXPECT_NEAR(w.top(ix, iy), cube ? 0.45 : 0.05, 1e-6) << ix << "," << iy;
      blocked += w.isBlocked(ix, iy);
    }
  }
  EXPECT_EQ(blocked, 64u);
}

// --- The real files -----------------------------------------------------------------------------------------

TEST_F(PointCloudLoader, VelodyneScanBoundsAndGroundMatchTheData) {
  HITMAP_REQUIRE_SHARED_DATA(kVelodyne);
  const std::string path = hitmap::test::sharedData(kVelodyne);
  const Cloud cloud = parsePcd(path);
  ASSERT_EQ(cloud.points.size(), 69088u);
  double min_x = 1e9, min_y = 1e9, max_x = -1e9, max_y = -1e9;
  std::size_t zeros = 0;
  for (const auto& p : cloud.points) {
    if (!p.allFinite()) continue;
    if (p.isZero(0.0)) {
      ++zeros;
      continue;
    }
    min_x = std::min(min_x, p.x());
    min_y = std::min(min_y, p.y());
    max_x = std::max(max_x, p.x());
    max_y = std::max(max_y, p.y());
  }

  // The per-cell comparison below is of the base algorithm; the overhead-only rule has its own test.
  Options options(path);
  options.set("overhead_window", "0");
  hitmap::Timer timer;
  const World w = loadPcdWorld(path, options);
  const double ms = timer.elapsedMs();
  std::cout << "[ info ] " << kVelodyne << ": " << w.sizeX() << " x " << w.sizeY() << " cells, load " << ms
            << " ms, void " << w.voidCellCount() << ", blocked " << w.blockedCellCount() << "\n";
  RecordProperty("load_ms", std::to_string(ms));

  const double res = w.resolution();
  EXPECT_DOUBLE_EQ(res, 0.1);
  EXPECT_NEAR(w.bounds().min_x, min_x, 1e-9);
  EXPECT_NEAR(w.bounds().min_y, min_y, 1e-9);
  EXPECT_GT(w.bounds().max_x, max_x);
  EXPECT_LE(w.bounds().max_x, max_x + res);
  EXPECT_GT(w.bounds().max_y, max_y);
  EXPECT_LE(w.bounds().max_y, max_y + res);
  ASSERT_EQ(w.warnings().size(), 1u);
  EXPECT_NE(w.warnings()[0].find(std::to_string(zeros) + " of 69088 points at exactly (0, 0, 0)"), std::string::npos)
      << w.warnings()[0];

  // Every cell against the points the test placed in it itself: void exactly where no point fell, otherwise
  // the ground lies in [lowest point, lowest point + ground band] (min_points = 1) and top >= ground.
  const auto cellOf = [&](const hitmap::Vec3& p) {
    const int ix = static_cast<int>(std::floor((p.x() - min_x) / res));
    const int iy = static_cast<int>(std::floor((p.y() - min_y) / res));
    return static_cast<std::size_t>(iy) * w.sizeX() + ix;
  };
  std::vector<double> lowest(w.cellCount(), std::numeric_limits<double>::infinity());
  for (const auto& p : cloud.points)
    if (!p.isZero(0.0)) lowest[cellOf(p)] = std::min(lowest[cellOf(p)], p.z());
  std::size_t with_data = 0;
  for (int iy = 0; iy < w.sizeY(); ++iy) {
    for (int ix = 0; ix < w.sizeX(); ++ix) {
      const double low = lowest[w.index(ix, iy)];
      ASSERT_EQ(w.isVoid(ix, iy), std::isinf(low)) << ix << "," << iy;
      if (std::isinf(low)) continue;
      ++with_data;
      ASSERT_GE(w.ground(ix, iy), static_cast<float>(low)) << ix << "," << iy;
      ASSERT_LE(w.ground(ix, iy), static_cast<float>(low + 0.1)) << ix << "," << iy;
      ASSERT_GE(w.top(ix, iy), w.ground(ix, iy));
    }
  }
  EXPECT_EQ(w.voidCellCount(), w.cellCount() - with_data);

  // Ground near the sensor: the points within 3 m of the origin that lie in the lowest 0.15 m band (the
  // first ground ring; the rest within 3 m is the vehicle and a wall). The world's ground under them agrees
  // with their median height to a few cm, and it is nowhere near z = 0 (the sensor is about 1.7 m up).
  double z_low = 1e9;
  for (const auto& p : cloud.points)
    if (!p.isZero(0.0) && std::hypot(p.x(), p.y()) < 3.0) z_low = std::min(z_low, p.z());
  std::vector<double> band_z, world_ground;
  for (const auto& p : cloud.points) {
    if (p.isZero(0.0) || std::hypot(p.x(), p.y()) >= 3.0 || p.z() > z_low + 0.15) continue;
    band_z.push_back(p.z());
    world_ground.push_back(w.groundHeight(p.x(), p.y()));
  }
  ASSERT_GT(band_z.size(), 100u);
  const double truth = median(band_z);
  std::cout << "[ info ] ground band near the origin: " << band_z.size() << " points, median z " << truth
            << ", world ground median " << median(world_ground) << "\n";
  EXPECT_NEAR(median(world_ground), truth, 0.03);
  EXPECT_LT(truth, -1.5);

  // The outdoor ground is not flat. In three 4 m patches (north-east of the sensor, west, south) the 10th
  // percentile of the world's ground matches that of the lowest point per cell (the test's own) within the
  // band, and the ground falls by more than a metre from the south patch to the north-east one.
  struct Patch {
    double x0, x1, y0, y1;
    double truth = 0.0, world = 0.0;
  };
  std::vector<Patch> patches{{4, 8, 1, 4}, {-8, -4, -3, 0}, {-3, 1, -9, -7}};
  const auto p10 = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 10];
  };
  for (Patch& patch : patches) {
    std::vector<double> lows, grounds;
    for (int iy = 0; iy < w.sizeY(); ++iy) {
      for (int ix = 0; ix < w.sizeX(); ++ix) {
        const hitmap::Vec2 c = w.cellCenter(ix, iy);
        if (c.x() < patch.x0 || c.x() >= patch.x1 || c.y() < patch.y0 || c.y() >= patch.y1) continue;
        if (std::isinf(lowest[w.index(ix, iy)])) continue;
        lows.push_back(lowest[w.index(ix, iy)]);
        grounds.push_back(w.ground(ix, iy));
      }
    }
    ASSERT_GT(lows.size(), 50u);
    patch.truth = p10(lows);
    patch.world = p10(grounds);
    std::cout << "[ info ] patch x " << patch.x0 << ".." << patch.x1 << " y " << patch.y0 << ".." << patch.y1 << ": "
              << lows.size() << " cells, lowest-point p10 " << patch.truth << ", world ground p10 " << patch.world << "\n";
    EXPECT_GE(patch.world, patch.truth - 1e-6);
    EXPECT_LE(patch.world, patch.truth + 0.1);
  }
  EXPECT_GT(patches[2].truth - patches[0].truth, 1.0);
}

namespace {

// Heights of the occupied voxels in the column through (x, y), from OctoMap's own point queries (search()
// finds the deepest node holding a point, coarse leaves included), lowest first.
std::vector<double> occupiedColumn(const octomap::OcTree& tree, double x, double y, double z_min, double z_max) {
  std::vector<double> zs;
  const double vox = tree.getResolution();
  for (double z = z_min + 0.5 * vox; z < z_max; z += vox) {
    const octomap::OcTreeNode* node = tree.search(x, y, z);
    if (node && tree.isNodeOccupied(node)) zs.push_back(z);
  }
  return zs;
}

}  // namespace

TEST_F(PointCloudLoader, Fr079CorridorsFreeWallsBlocked) {
  HITMAP_REQUIRE_SHARED_DATA(kFr079);
  const std::string path = hitmap::test::sharedData(kFr079);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(path));
  double min_x = 1e9, min_y = 1e9, max_x = -1e9, max_y = -1e9;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double h = 0.5 * it.getSize();
    min_x = std::min(min_x, it.getX() - h);
    min_y = std::min(min_y, it.getY() - h);
    max_x = std::max(max_x, it.getX() + h);
    max_y = std::max(max_y, it.getY() + h);
  }
  double mx, my, z_min, Mx, My, z_max;
  tree.getMetricMin(mx, my, z_min);
  tree.getMetricMax(Mx, My, z_max);

  hitmap::Timer timer;
  const World w = loadOctomapWorld(path, Options(path));
  const double ms = timer.elapsedMs();
  RecordProperty("load_ms", std::to_string(ms));
  const double res = w.resolution();
  EXPECT_EQ(w.name(), "geb079");
  EXPECT_EQ(w.source(), path);
  EXPECT_NEAR(w.bounds().min_x, min_x, 1e-6);
  EXPECT_NEAR(w.bounds().min_y, min_y, 1e-6);
  EXPECT_GE(w.bounds().max_x, max_x - 1e-6);
  EXPECT_LE(w.bounds().max_x, max_x + res);
  EXPECT_GE(w.bounds().max_y, max_y - 1e-6);
  EXPECT_LE(w.bounds().max_y, max_y + res);

  // Without the ceiling cut (ceiling=10 m is above the building's 2.8 m) the mapped ceiling counts as an
  // obstacle over every corridor and office.
  Options no_cut_options(path);
  no_cut_options.set("ceiling", "10");
  const World no_cut = loadOctomapWorld(path, no_cut_options);
  // Counted over the cells with data in w (overhead-only columns are void there and left out).
  std::size_t with_data = 0, free = 0, free_no_cut = 0;
  ASSERT_EQ(no_cut.cellCount(), w.cellCount());
  for (int iy = 0; iy < w.sizeY(); ++iy)
    for (int ix = 0; ix < w.sizeX(); ++ix) {
      if (w.isVoid(ix, iy)) continue;
      ++with_data;
      free += !w.isBlocked(ix, iy);
      free_no_cut += !no_cut.isBlocked(ix, iy);
    }
  std::cout << "[ info ] " << kFr079 << ": " << w.sizeX() << " x " << w.sizeY() << " cells, load " << ms
            << " ms, " << with_data << " with data, free " << free << ", without the ceiling cut free " << free_no_cut
            << "\n";
  // Measured: 57 % of the cells with data are free with the cut, 25 % without. About 29 % of the voxel
  // columns hold floor and ceiling and nothing between (the corridors and rooms); the cut frees them.
  EXPECT_GT(free, with_data / 2);
  EXPECT_GT(free - free_no_cut, with_data / 5);

  // Column by column through OctoMap's own queries at the cell centres: a column with a floor voxel and an
  // occupied voxel 0.3 to 0.7 m above it is a wall or furniture and its cell must be blocked; a column with a
  // floor voxel and nothing else up to floor + 2 m (the ceiling may follow) is open floor and its cell free.
  std::size_t walls = 0, walls_blocked = 0, floors = 0, floors_free = 0;
  for (int iy = 0; iy < w.sizeY(); iy += 2) {  // every other cell keeps the test fast
    for (int ix = 0; ix < w.sizeX(); ix += 2) {
      const hitmap::Vec2 c = w.cellCenter(ix, iy);
      const std::vector<double> zs = occupiedColumn(tree, c.x(), c.y(), z_min, z_max);
      if (zs.empty() || zs.front() > 0.05) continue;  // no floor voxel (the floor is at z = -0.2 .. 0)
      const double floor_top = zs.front() + 0.1;
      bool wall = false, open = true;
      for (double z : zs) {
        if (z > floor_top && z < zs.front() + 2.0) open = false;
        if (z >= zs.front() + 0.3 && z <= zs.front() + 0.7) wall = true;
      }
      if (wall) {
        ++walls;
        walls_blocked += w.isBlocked(ix, iy);
      }
      if (open) {
        ++floors;
        floors_free += !w.isBlocked(ix, iy);
      }
    }
  }
  std::cout << "[ info ] wall columns " << walls << " (blocked " << walls_blocked << "), open floor columns " << floors
            << " (free " << floors_free << ")\n";
  EXPECT_GT(walls, 500u);
  EXPECT_GT(floors, 2000u);
  EXPECT_GE(walls_blocked, walls * 99 / 100);
  // Measured 91 %: the rest are 0.1 m cells that also take a neighbouring wall or thick-floor column of
  // 0.08 m voxels (at the voxel resolution the next test matches every column exactly).
  EXPECT_GE(floors_free, floors * 85 / 100);
}

// At the tree's own resolution every cell is exactly one voxel column: the world must equal the algorithm
// applied to the occupied voxels that OctoMap's point queries find in that column (coarse leaves included).
TEST_F(PointCloudLoader, Fr079AtVoxelResolutionMatchesColumnQueries) {
  HITMAP_REQUIRE_SHARED_DATA(kFr079);
  const std::string path = hitmap::test::sharedData(kFr079);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(path));
  double mx, my, z_min, Mx, My, z_max;
  tree.getMetricMin(mx, my, z_min);
  tree.getMetricMax(Mx, My, z_max);
  Options options(path);
  options.set("resolution", std::to_string(tree.getResolution()));
  options.set("overhead_window", "0");  // the base algorithm; the overhead-only rule has its own test
  const World w = loadOctomapWorld(path, options);
  std::size_t checked = 0;
  for (int iy = 0; iy < w.sizeY(); ++iy) {
    for (int ix = 0; ix < w.sizeX(); ++ix) {
      const hitmap::Vec2 c = w.cellCenter(ix, iy);
      const std::vector<double> zs = occupiedColumn(tree, c.x(), c.y(), z_min, z_max);
      ASSERT_EQ(w.isVoid(ix, iy), zs.empty()) << ix << "," << iy;
      if (zs.empty()) continue;
      double ground = zs.front(), top = zs.front();
      for (double z : zs)
        if (z <= zs.front() + 0.1 + 1e-9) ground = z;
      for (double z : zs)
        if (z < ground + 1.0 - 1e-9) top = z;
      ASSERT_NEAR(w.ground(ix, iy), ground, 1e-4) << ix << "," << iy;
      ASSERT_NEAR(w.top(ix, iy), top, 1e-4) << ix << "," << iy;
      ++checked;
    }
  }
  EXPECT_GT(checked, 30000u);
}

// --- Bad input: hitmap::Error naming the file and what is wrong, never a crash ----------------------------

// Columns where only the ceiling was seen must not become free floor at ceiling height: with the rule on
// (default, 1 m window) a cell is void exactly when, without it, its ground lies more than the ceiling cut
// (1 m) above the lowest ground within 1 m (10 cells at 0.1 m), recomputed here by brute force.
TEST_F(PointCloudLoader, Fr079OverheadOnlyColumnsAreVoid) {
  HITMAP_REQUIRE_SHARED_DATA(kFr079);
  const std::string path = hitmap::test::sharedData(kFr079);
  Options off(path);
  off.set("overhead_window", "0");
  const World base = loadOctomapWorld(path, off);
  const World w = loadOctomapWorld(path, Options(path));
  ASSERT_EQ(base.cellCount(), w.cellCount());
  const int r = 10;
  std::size_t overhead = 0;
  for (int iy = 0; iy < w.sizeY(); ++iy) {
    for (int ix = 0; ix < w.sizeX(); ++ix) {
      if (base.isVoid(ix, iy)) {
        ASSERT_TRUE(w.isVoid(ix, iy)) << ix << "," << iy;
        continue;
      }
      float low = base.ground(ix, iy);
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
          if (base.isInside(ix + dx, iy + dy) && !base.isVoid(ix + dx, iy + dy))
            low = std::min(low, base.ground(ix + dx, iy + dy));
      const bool expect_void = base.ground(ix, iy) > low + 1.0f;
      overhead += expect_void;
      ASSERT_EQ(w.isVoid(ix, iy), expect_void) << ix << "," << iy;
      if (!expect_void) {
        ASSERT_EQ(w.ground(ix, iy), base.ground(ix, iy));
        ASSERT_EQ(w.top(ix, iy), base.top(ix, iy));
      }
    }
  }
  std::cout << "[ info ] " << kFr079 << ": " << overhead << " overhead-only cells made void\n";
  EXPECT_GT(overhead, 1000u);  // the building has large areas where the laser saw the ceiling only
}

TEST_F(PointCloudLoader, TruncatedBinaryPcdIsRefused) {
  std::vector<hitmap::Vec3> pts;
  for (int i = 0; i < 100; ++i) pts.emplace_back(0.1 * i, 0.05 * i, 0.0);
  const std::string whole = binaryPcd(pts);
  for (const std::size_t cut : {whole.size() - 1, whole.size() - 600, whole.find("DATA binary\n") + 12}) {
    const std::string path = write("cut" + std::to_string(cut) + ".pcd", whole.substr(0, cut));
    expectError([&] { loadPcdWorld(path, Options(path)); }, path, "truncated binary PCD");
  }
  if (fs::exists(hitmap::test::sharedData(kVelodyne))) {
    const std::string real = readAll(hitmap::test::sharedData(kVelodyne));
    const std::string path = write("velodyne_half.pcd", real.substr(0, real.size() / 2));
    expectError([&] { loadPcdWorld(path, Options(path)); }, path, "truncated binary PCD");
  }
}

TEST_F(PointCloudLoader, MalformedPcdIsRefused) {
  const std::string garbage = write("garbage.pcd", "this is not a point cloud\n\x01\x02\x03 at all\n");
  expectError([&] { loadPcdWorld(garbage, Options(garbage)); }, garbage, "not a readable PCD file");

  const std::string bad_header =
      write("bad_header.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                              "POINTS 2\nDATA ascii\n0 0 0\n1 1 1\n");
  expectError([&] { loadPcdWorld(bad_header, Options(bad_header)); }, bad_header, "not a readable PCD file");

  const std::string no_xyz = write("no_xyz.pcd", "VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                                 "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expectError([&] { loadPcdWorld(no_xyz, Options(no_xyz)); }, no_xyz, "no x, y, z fields");

  const std::string empty = write("empty.pcd", pcdHeader("x y z", 0, "ascii"));
  expectError([&] { loadPcdWorld(empty, Options(empty)); }, empty, "empty (0 points)");

  const std::string empty_file = write("zero_bytes.pcd", "");
  expectError([&] { loadPcdWorld(empty_file, Options(empty_file)); }, empty_file, "not a readable PCD file");

  const std::string nan_only = write("nan.pcd", pcdHeader("x y z", 3, "ascii") + "nan nan nan\nnan 1 2\n3 inf 4\n");
  expectError([&] { loadPcdWorld(nan_only, Options(nan_only)); }, nan_only, "no usable points (3 points: 3 NaN/inf");

  const std::string missing = (dir_ / "missing.pcd").string();
  expectError([&] { loadPcdWorld(missing, Options(missing)); }, missing, "no such file");

  const std::string ok = write("ok.pcd", binaryPcd({{0, 0, 1}, {1, 1, 1}}));
  for (const char* value : {"0", "-0.1"}) {
    Options options(ok);
    options.set("resolution", value);
    expectError([&] { loadPcdWorld(ok, options); }, ok, "option 'resolution' must be a positive number");
  }
}

namespace {

std::string smallTreeBytes() {
  octomap::OcTree tree(0.1);
  for (int ix = 0; ix < 20; ++ix)
    for (int iy = 0; iy < 20; ++iy) tree.updateNode(octomap::point3d(0.1f * ix, 0.1f * iy, 0.0f), iy % 3 != 0);
  std::ostringstream out;
  tree.writeBinary(out);
  return out.str();
}

}  // namespace

TEST_F(PointCloudLoader, MalformedOctomapIsRefused) {
  const std::string whole = smallTreeBytes();
  const std::size_t data = whole.find("\ndata\n") + 6;
  ASSERT_NE(data, std::string::npos + 6);
  const std::string good = write("good.bt", whole);
  EXPECT_NO_THROW(loadOctomapWorld(good, Options(good)));

  for (const std::size_t cut : {data, data + 1, data + (whole.size() - data) / 2, whole.size() - 1}) {
    const std::string path = write("cut" + std::to_string(cut) + ".bt", whole.substr(0, cut));
    expectError([&] { loadOctomapWorld(path, Options(path)); }, path, "truncated OctoMap file");
  }
  const std::string header_only = write("header_only.bt", whole.substr(0, data - 6));
  expectError([&] { loadOctomapWorld(header_only, Options(header_only)); }, header_only, "no 'data' line");
  if (fs::exists(hitmap::test::sharedData(kFr079))) {
    const std::string real = readAll(hitmap::test::sharedData(kFr079));
    const std::string path = write("fr079_half.bt", real.substr(0, real.size() / 2));
    expectError([&] { loadOctomapWorld(path, Options(path)); }, path, "truncated OctoMap file");
  }

  std::string wrong = whole;
  wrong.replace(0, wrong.find('\n'), "# Octomap OcTree file");
  const std::string wrong_path = write("wrong.bt", wrong);
  expectError([&] { loadOctomapWorld(wrong_path, Options(wrong_path)); }, wrong_path + ":1:",
              "first line must be '# Octomap OcTree binary file'");
  const std::string text = write("text.bt", "hello\n");
  expectError([&] { loadOctomapWorld(text, Options(text)); }, text, "not an OctoMap binary tree");

  // Extra bytes after the header's size: the node count no longer matches.
  std::string bigger = whole;
  const std::size_t size_at = bigger.find("\nsize ") + 6;
  bigger.replace(size_at, bigger.find('\n', size_at) - size_at, "999999");
  const std::string bigger_path = write("bigger.bt", bigger);
  expectError([&] { loadOctomapWorld(bigger_path, Options(bigger_path)); }, bigger_path, "header says 999999 nodes");

  std::string bad_res = whole;
  const std::size_t res_at = bad_res.find("\nres ") + 5;
  bad_res.replace(res_at, bad_res.find('\n', res_at) - res_at, "-1");
  const std::string bad_res_path = write("bad_res.bt", bad_res);
  const auto res_line = std::count(bad_res.begin(), bad_res.begin() + static_cast<long>(res_at), '\n') + 1;
  expectError([&] { loadOctomapWorld(bad_res_path, Options(bad_res_path)); },
              bad_res_path + ":" + std::to_string(res_line) + ":", "bad value in OctoMap header line 'res -1'");

  // Free voxels only: nothing to build a world from.
  octomap::OcTree free_tree(0.1);
  free_tree.updateNode(octomap::point3d(0.0f, 0.0f, 0.0f), false);
  std::ostringstream free_bytes;
  free_tree.writeBinary(free_bytes);
  const std::string free_path = write("free.bt", free_bytes.str());
  expectError([&] { loadOctomapWorld(free_path, Options(free_path)); }, free_path, "no occupied voxels");

  const std::string missing = (dir_ / "missing.bt").string();
  expectError([&] { loadOctomapWorld(missing, Options(missing)); }, missing, "no such file");

  for (const char* value : {"0", "-2"}) {
    Options options(good);
    options.set("resolution", value);
    expectError([&] { loadOctomapWorld(good, options); }, good, "option 'resolution' must be a positive number");
  }
}
