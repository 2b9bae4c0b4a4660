// loadPcdWorld(): a PCD point cloud through PCL into the height field (HeightFieldBuilder holds the algorithm).
// PCL headers stay in this file: they are slow to compile.

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/world/HeightFieldBuilder.h"
#include "hitmap/world/WorldLoader.h"

namespace hitmap::world {

namespace {

// PCL reports parse errors on stderr; the Error we throw says it in one line, so PCL is silenced meanwhile.
class QuietPcl {
 public:
  QuietPcl() : previous_(pcl::console::getVerbosityLevel()) { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  ~QuietPcl() { pcl::console::setVerbosityLevel(previous_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL previous_;
};

bool hasField(const pcl::PCLPointCloud2& header, const std::string& name) {
  for (const auto& f : header.fields)
    if (f.name == name) return true;
  return false;
}

// A body shorter than the header promises. PCL 1.13 refuses it too, but only says so on the console; checking
// first gives the message the CLI prints, and guards PCL versions that read past the end of the map.
void checkBodySize(const std::string& path, const pcl::PCLPointCloud2& header, int data_type, unsigned data_idx) {
  std::error_code ec;
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(fileError(path, "cannot read file size: " + ec.message()));
  const std::uintmax_t points = static_cast<std::uintmax_t>(header.width) * header.height;
  if (data_type == 1) {
    const std::uintmax_t need = data_idx + points * header.point_step;
    if (file_size < need)
      throw Error(fileError(path, "truncated binary PCD: header promises " + std::to_string(points) + " points (" +
                                      std::to_string(need) + " bytes) but the file has " +
                                      std::to_string(file_size) + " bytes"));
  } else if (data_type == 2) {
    std::ifstream in(path, std::ios::binary);
    in.seekg(data_idx);
    std::uint32_t sizes[2] = {0, 0};  // compressed, uncompressed
    in.read(reinterpret_cast<char*>(sizes), sizeof(sizes));
    if (!in || file_size < data_idx + sizeof(sizes) + sizes[0])
      throw Error(fileError(path, "truncated binary_compressed PCD: the compressed body is shorter than its header says"));
  }
}

// PCL's readHeader() itself resizes the cloud's buffer to WIDTH x HEIGHT x point size, so a header of a few bytes
// could make it allocate gigabytes (fuzzing found it). This scans the header first and refuses a point count the
// body cannot hold: binary bodies hold every byte, ascii ones at least two characters per value ("0 "), and
// binary_compressed ones (LZF expands at most about 100 times) at most 128 times their size. Headers it cannot
// make sense of are left to PCL, which refuses them.
void checkPromisedSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint64_t> sizes, counts;
  std::uint64_t width = 0, height = 1, points = 0;
  std::string line, data;
  std::uint64_t header_bytes = 0;
  while (data.empty() && std::getline(in, line)) {
    header_bytes += line.size() + 1;
    std::istringstream words(line);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    std::vector<std::uint64_t>* list = key == "SIZE" ? &sizes : key == "COUNT" ? &counts : nullptr;
    std::uint64_t v = 0;
    if (list) {
      while (words >> v) list->push_back(v);
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (!(words >> v)) return;
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = v;
    } else if (key == "DATA") {
      words >> data;
    }
  }
  if (data.empty() || sizes.empty()) return;
  std::uint64_t values = 0, point_bytes = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const std::uint64_t count = i < counts.size() ? counts[i] : 1;
    if (count > (1u << 24) || sizes[i] > 8) return;  // nonsense PCL refuses itself
    values += count;
    point_bytes += count * sizes[i];
  }
  std::error_code ec;
  const std::uint64_t file_size = std::filesystem::file_size(path, ec);
  if (ec) return;
  const std::uint64_t body = file_size > header_bytes ? file_size - header_bytes : 0;
  const long double promised = std::max(static_cast<long double>(width) * height, static_cast<long double>(points));
  const long double need = data == "ascii"    ? promised * values * 2.0L - 1.0L
                           : data == "binary" ? promised * point_bytes
                                              : promised * point_bytes / 128.0L;
  if (data == "binary" && promised > 0 && need > static_cast<long double>(body))  // checkBodySize's message
    throw Error(fileError(path, "truncated binary PCD: header promises " +
                                    std::to_string(static_cast<std::uint64_t>(promised)) + " points (" +
                                    std::to_string(static_cast<std::uint64_t>(header_bytes + need)) +
                                    " bytes) but the file has " + std::to_string(file_size) + " bytes"));
  if (promised > 0 && need > static_cast<long double>(body))
    throw Error(fileError(path, "header promises " + std::to_string(static_cast<std::uint64_t>(promised)) +
                                    " points of " + std::to_string(point_bytes) + " bytes, more than the " +
                                    std::to_string(body) + " bytes of " + data + " data after the header can hold"));
}

}  // namespace

World loadPcdWorld(const std::string& path, const Options& options) {
  const HeightFieldBuilder::Params params = HeightFieldBuilder::paramsFromOptions(options, path, 1);
  // Drivers write "no return" as (0, 0, 0); a real return at the sensor's own position cannot happen.
  const bool drop_origin = options.getBool("drop_origin", true);

  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(fileError(path, "cannot open point cloud: no such file"));

  pcl::PointCloud<pcl::PointXYZ> cloud;
  {
    QuietPcl quiet;
    pcl::PCDReader reader;
    pcl::PCLPointCloud2 header;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0, data_type = 0;
    unsigned int data_idx = 0;
    checkPromisedSize(path);
    try {
      if (reader.readHeader(path, header, origin, orientation, version, data_type, data_idx) < 0)
        throw Error(fileError(path, "not a readable PCD file (bad or missing header)"));
      if (header.fields.empty())  // PCL accepts a file without any header line as a cloud of no fields
        throw Error(fileError(path, "not a readable PCD file (no FIELDS line in the header)"));
      if (!hasField(header, "x") || !hasField(header, "y") || !hasField(header, "z"))
        throw Error(fileError(path, "PCD has no x, y, z fields"));
      if (static_cast<std::uintmax_t>(header.width) * header.height == 0)
        throw Error(fileError(path, "point cloud is empty (0 points)"));
      checkBodySize(path, header, data_type, data_idx);
      if (pcl::io::loadPCDFile(path, cloud) < 0) throw Error(fileError(path, "PCL cannot parse the point data"));
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {  // pcl::PCLException and friends
      throw Error(fileError(path, std::string("PCL cannot parse the file: ") + e.what()));
    }
  }
  if (cloud.empty()) throw Error(fileError(path, "point cloud is empty (0 points)"));

  HeightFieldBuilder builder(params);
  std::size_t non_finite = 0, at_origin = 0;
  for (const pcl::PointXYZ& p : cloud.points) {
    if (drop_origin && p.x == 0.0f && p.y == 0.0f && p.z == 0.0f) {
      ++at_origin;
      continue;
    }
    if (!builder.addPoint(p.x, p.y, p.z)) ++non_finite;
  }
  if (builder.empty())
    throw Error(fileError(path, "point cloud has no usable points (" + std::to_string(cloud.size()) + " points: " +
                                    std::to_string(non_finite) + " NaN/inf, " + std::to_string(at_origin) +
                                    " at (0, 0, 0))"));

  World world = builder.build(std::filesystem::path(path).stem().string(), path);
  if (non_finite > 0)
    world.warnings().push_back(fileError(path, std::to_string(non_finite) + " of " + std::to_string(cloud.size()) +
                                                   " points are NaN/inf and were dropped"));
  if (at_origin > 0)
    world.warnings().push_back(fileError(path, std::to_string(at_origin) + " of " + std::to_string(cloud.size()) +
                                                   " points at exactly (0, 0, 0) (no-return marker) were dropped; "
                                                   "drop_origin=false keeps them"));
  return world;
}

}  // namespace hitmap::world
