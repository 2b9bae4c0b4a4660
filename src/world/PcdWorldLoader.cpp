// loadPcdWorld(): a PCD point cloud through PCL into the height field (HeightFieldBuilder holds the algorithm).
// PCL headers stay in this file: they are slow to compile.

#include <pcl/common/io.h>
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
                                      std::to_string(need) + " bytes) but the file has " + std::to_string(file_size) +
                                      " bytes"));
  } else if (data_type == 2) {
    std::ifstream in(path, std::ios::binary);
    in.seekg(data_idx);
    std::uint32_t sizes[2] = {0, 0};  // compressed, uncompressed
    in.read(reinterpret_cast<char*>(sizes), sizeof(sizes));
    if (!in || file_size < data_idx + sizeof(sizes) + sizes[0])
      throw Error(
          fileError(path, "truncated binary_compressed PCD: the compressed body is shorter than its header says"));
  }
}

// PCL's readHeader() itself resizes the cloud's buffer to WIDTH x HEIGHT x point size, so a header of a few bytes
// could make it allocate gigabytes (fuzzing found it). This scans the header first and refuses a point count the
// body cannot hold: binary bodies hold every byte, ascii ones at least two characters per value ("0 "), and
// binary_compressed ones (LZF expands at most about 100 times) at most 128 times their size. The numbers of
// WIDTH, HEIGHT, POINTS, SIZE and COUNT must be plain whole numbers within PCL's range: PCL reads them with
// `istream >> int`, which turns a word like 1333...3 into INT_MAX, and then allocates for it (fuzzing found a
// 36-point file asking for 154 GB). Other headers it cannot make sense of are left to PCL, which refuses them.
constexpr std::uint64_t kMaxHeaderNumber = 2147483647;  // PCL's int
constexpr std::uint64_t kMaxFieldCount = 1u << 24;      // values of one field in a point
constexpr std::uint64_t kMaxFieldBytes = 8;             // a double

void checkPromisedSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint64_t> sizes, counts;
  std::vector<std::string> fields, types;
  std::uint64_t width = 0, height = 1, points = 0;
  std::string line, data;
  std::uint64_t read_bytes = 0, header_bytes = 0;
  // As PCL reads a header: line by line up to the first line that is no header line (DATA does not end it: a later
  // DATA line moves the body, a later FIELDS line replaces the fields).
  while (std::getline(in, line)) {
    read_bytes += line.size() + 1;
    std::istringstream words(line);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    auto wholeNumber = [&](const std::string& word, std::uint64_t max) {
      const std::string shown = word.size() > 24 ? word.substr(0, 21) + "..." : word;
      if (word.empty() || word.size() > 19 || word.find_first_not_of("0123456789") != std::string::npos)
        throw Error(fileError(path, "header line " + key + ": '" + shown + "' is not a whole number"));
      const std::uint64_t v = std::stoull(word);
      if (v > max)
        throw Error(fileError(path, "header line " + key + ": " + word + " is more than " + std::to_string(max)));
      return v;
    };
    // PCL matches the start of the first word ("SIZEUNT 1 1 1" is a SIZE line, "DATAscii" a DATA line): so do we.
    auto is = [&](const char* prefix) { return key.rfind(prefix, 0) == 0; };
    std::string word;
    if (is("VERSION") || is("VIEWPOINT")) {
      continue;
    } else if (is("FIELDS") || is("COLUMNS")) {
      fields.clear();
      while (words >> word) fields.push_back(word);
    } else if (is("SIZE") || is("COUNT")) {
      std::vector<std::uint64_t>& list = is("SIZE") ? sizes : counts;
      list.clear();
      while (words >> word) list.push_back(wholeNumber(word, is("SIZE") ? kMaxFieldBytes : kMaxFieldCount));
    } else if (is("TYPE")) {
      types.clear();
      while (words >> word) types.push_back(word);
    } else if (is("WIDTH") || is("HEIGHT") || is("POINTS")) {
      if (!(words >> word)) return;
      (is("WIDTH") ? width : is("HEIGHT") ? height : points) = wholeNumber(word, kMaxHeaderNumber);
    } else if (is("DATA")) {
      words >> word;  // PCL: binary_compressed, binary, anything else is ascii
      data = word.rfind("binary_compressed", 0) == 0 ? "binary_compressed"
             : word.rfind("binary", 0) == 0          ? "binary"
                                                     : "ascii";
      header_bytes = read_bytes;
    } else {
      break;
    }
  }
  // PCL maps x, y and z onto PointXYZ's floats whatever their SIZE says: a SIZE 1 field is copied 4 bytes wide, past
  // the end of its buffer (ASan, fuzzing). Each field needs its SIZE and TYPE (and COUNT when given), and x, y, z
  // must be floats.
  if (!fields.empty()) {
    auto mismatch = [&](const char* what, std::size_t n) {
      return Error(fileError(path, "not a readable PCD file (" + std::to_string(fields.size()) + " FIELDS but " +
                                       std::to_string(n) + " " + what + " values)"));
    };
    if (sizes.size() != fields.size()) throw mismatch("SIZE", sizes.size());
    if (types.size() != fields.size()) throw mismatch("TYPE", types.size());
    if (!counts.empty() && counts.size() != fields.size()) throw mismatch("COUNT", counts.size());
    for (std::size_t i = 0; i < fields.size(); ++i)
      if ((fields[i] == "x" || fields[i] == "y" || fields[i] == "z") &&
          (types[i] != "F" || sizes[i] != 4 || (!counts.empty() && counts[i] != 1)))
        throw Error(fileError(path, "field " + fields[i] + " must be a float (TYPE F, SIZE 4, COUNT 1), got TYPE " +
                                        types[i] + ", SIZE " + std::to_string(sizes[i]) + ", COUNT " +
                                        std::to_string(counts.empty() ? 1 : counts[i])));
  }
  if (data.empty() || sizes.empty()) return;
  std::uint64_t values = 0, point_bytes = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const std::uint64_t count = i < counts.size() ? counts[i] : 1;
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

// What PCL made of the header, as its read() will use it: pcl::fromPCLPointCloud2 copies x, y, z as floats from
// each point's field offsets, for width x height points of point_step bytes, without checking that layout against
// the fields or the buffer readHeader() sized from POINTS (fuzzing: heap-buffer-overflows in PCL on headers that
// contradict themselves). Every field must end within a point, x, y, z must be one FLOAT32 each, and the buffer
// must hold width x height points.
void checkParsedLayout(const std::string& path, const pcl::PCLPointCloud2& header) {
  for (const pcl::PCLPointField& f : header.fields) {
    const std::uint64_t end =
        static_cast<std::uint64_t>(f.offset) + static_cast<std::uint64_t>(pcl::getFieldSize(f.datatype)) * f.count;
    if (end > header.point_step)
      throw Error(fileError(path, "not a readable PCD file (field " + f.name + " ends at byte " + std::to_string(end) +
                                      " of a " + std::to_string(header.point_step) + "-byte point)"));
    if ((f.name == "x" || f.name == "y" || f.name == "z") &&
        (f.datatype != pcl::PCLPointField::FLOAT32 || f.count != 1))
      throw Error(fileError(path, "field " + f.name + " must be one float (TYPE F, SIZE 4, COUNT 1)"));
  }
  const std::uint64_t need = static_cast<std::uint64_t>(header.width) * header.height * header.point_step;
  if (header.data.size() < need)
    throw Error(fileError(path, "not a readable PCD file (WIDTH x HEIGHT = " +
                                    std::to_string(static_cast<std::uint64_t>(header.width) * header.height) +
                                    " points, but POINTS makes room for " +
                                    std::to_string(header.point_step ? header.data.size() / header.point_step : 0) +
                                    ")"));
}

}  // namespace

World loadPcdWorld(const std::string& path, const Options& options) {
  const HeightFieldBuilder::Params params = HeightFieldBuilder::paramsFromOptions(options, path, 1);
  // Drivers write "no return" as (0, 0, 0); a real return at the sensor's own position cannot happen.
  const bool drop_origin = options.getBool("drop_origin", true);

  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(fileError(path, "cannot open point cloud: no such file"));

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
      checkParsedLayout(path, header);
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
    throw Error(fileError(path, "point cloud has no usable points (" + std::to_string(cloud.size()) +
                                    " points: " + std::to_string(non_finite) + " NaN/inf, " +
                                    std::to_string(at_origin) + " at (0, 0, 0))"));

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
