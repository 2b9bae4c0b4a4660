// ROS map_server maps (YAML + PGM/PNG) as a World: one world cell per pixel.
//
// Pixel semantics follow map_server (ROS 1 image_loader.cpp, nav2 map_io.cpp). Every mode is reduced to the
// value map_server would publish in its OccupancyGrid (0..100, or -1 for unknown); a cell is a wall when
// that value is >= 50 (more likely occupied than free), free below 50, and unknown at -1:
//   trinary: p = (255 - v) / 255 with v the channel average (after negate); p > occupied_thresh -> 100,
//            p < free_thresh -> 0, otherwise -1. A pixel whose alpha is below full is -1 (transparent = no
//            data; nav2 does this in scale mode, we do it in trinary too).
//   scale:   as trinary, but the band between the thresholds takes 99 * (p - free) / (occ - free); alpha below
//            full is -1 as in nav2.
//   raw:     the pixel is the published value itself: 0..100 an occupancy percent, anything above 100
//            (255 is how a saved -1 comes back) unknown. negate and alpha are ignored, as in nav2.
// Unknown cells become walls unless the option unknown=free is given.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "hitmap/common/Error.h"
#include "hitmap/world/WorldLoader.h"

namespace hitmap::world {

namespace {

enum class MapMode { kTrinary, kScale, kRaw };

// The YAML's content after validation.
struct MapYaml {
  std::string image_path;  // resolved against the YAML's folder
  int image_line = -1;     // line of the image key, so a missing image points at it
  double resolution_m = 0.0;
  double origin_x = 0.0, origin_y = 0.0, origin_yaw = 0.0;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
  std::vector<std::string> warnings;
};

// A decoded image: per pixel the channel average scaled to 0..255 (kept fractional, as map_server averages
// in double) and whether the pixel is fully opaque.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<float> value;
  std::vector<std::uint8_t> opaque;  // empty when the image has no alpha channel
};

constexpr double kMaxPixels = 4.0e8;  // World's own cell limit; checked before allocating

// --- YAML ------------------------------------------------------------------------------------------------

int lineOf(const YAML::Node& node) { return node.Mark().is_null() ? -1 : node.Mark().line + 1; }

[[noreturn]] void failAt(const std::string& file, const YAML::Node& node, const std::string& what) {
  const int line = lineOf(node);
  throw Error(line > 0 ? fileError(file, line, what) : fileError(file, what));
}

std::string scalarText(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

YAML::Node requiredKey(const std::string& file, const YAML::Node& doc, const std::string& key) {
  const YAML::Node node = doc[key];
  if (!node || node.IsNull()) throw Error(fileError(file, "missing required key '" + key + "'"));
  return node;
}

double numberOf(const std::string& file, const YAML::Node& node, const std::string& key) {
  double value = 0.0;
  bool ok = node.IsScalar();
  if (ok) {
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || !std::isfinite(value))
    failAt(file, node, "key '" + key + "' must be a finite number, got " + scalarText(node));
  return value;
}

bool negateOf(const std::string& file, const YAML::Node& node) {
  if (node.IsScalar()) {
    // map_server writes 0/1; nav2 also accepts YAML booleans.
    const std::string& s = node.Scalar();
    if (s == "0") return false;
    if (s == "1") return true;
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
    }
  }
  failAt(file, node, "key 'negate' must be 0, 1, true or false, got " + scalarText(node));
}

MapYaml readMapYaml(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(fileError(file, "cannot open the map YAML (missing or unreadable)"));
  YAML::Node loaded;
  try {
    loaded = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    if (e.mark.is_null()) throw Error(fileError(file, "malformed YAML: " + e.msg));
    throw Error(fileError(file, e.mark.line + 1, "malformed YAML: " + e.msg));
  }
  const YAML::Node& doc = loaded;  // const: lookups must never insert keys
  if (!doc.IsMap())
    throw Error(fileError(file,
                          "expected a mapping of map_server keys (image, resolution, origin, negate, "
                          "occupied_thresh, free_thresh, mode), got " +
                              scalarText(doc)));

  MapYaml y;
  static const char* const kKnown[] = {"image",           "resolution",  "origin", "negate",
                                       "occupied_thresh", "free_thresh", "mode"};
  for (const auto& item : doc) {
    const std::string key = item.first.IsScalar() ? item.first.Scalar() : "?";
    if (std::find(std::begin(kKnown), std::end(kKnown), key) == std::end(kKnown))
      y.warnings.push_back(
          fileError(file, lineOf(item.first), "unknown key '" + key + "' ignored (as map_server does)"));
  }

  const YAML::Node image = requiredKey(file, doc, "image");
  if (!image.IsScalar() || image.Scalar().empty())
    failAt(file, image, "key 'image' must be a file name, got " + scalarText(image));
  y.image_line = lineOf(image);
  const std::filesystem::path image_rel(image.Scalar());
  y.image_path =
      image_rel.is_absolute() ? image_rel.string() : (std::filesystem::path(file).parent_path() / image_rel).string();

  const YAML::Node resolution = requiredKey(file, doc, "resolution");
  y.resolution_m = numberOf(file, resolution, "resolution");
  if (!(y.resolution_m > 0.0))
    failAt(file, resolution, "key 'resolution' must be positive (metres per pixel), got " + resolution.Scalar());

  const YAML::Node origin = requiredKey(file, doc, "origin");
  if (!origin.IsSequence() || origin.size() != 3)
    failAt(file, origin,
           "key 'origin' must be a list of 3 numbers [x, y, yaw], got " +
               (origin.IsSequence() ? std::to_string(origin.size()) + " values" : scalarText(origin)));
  y.origin_x = numberOf(file, origin[0], "origin");
  y.origin_y = numberOf(file, origin[1], "origin");
  y.origin_yaw = numberOf(file, origin[2], "origin");
  if (y.origin_yaw != 0.0) {
    std::ostringstream what;
    what << "origin yaw " << y.origin_yaw << " rad is ignored: the world grid is axis-aligned "
         << "(map_server's consumers ignore it too)";
    y.warnings.push_back(fileError(file, lineOf(origin), what.str()));
  }

  y.negate = negateOf(file, requiredKey(file, doc, "negate"));

  const YAML::Node occupied = requiredKey(file, doc, "occupied_thresh");
  const YAML::Node free = requiredKey(file, doc, "free_thresh");
  y.occupied_thresh = numberOf(file, occupied, "occupied_thresh");
  y.free_thresh = numberOf(file, free, "free_thresh");
  if (y.occupied_thresh < 0.0 || y.occupied_thresh > 1.0)
    failAt(file, occupied, "key 'occupied_thresh' must lie in [0, 1], got " + occupied.Scalar());
  if (y.free_thresh < 0.0 || y.free_thresh > 1.0)
    failAt(file, free, "key 'free_thresh' must lie in [0, 1], got " + free.Scalar());
  if (y.free_thresh >= y.occupied_thresh)
    failAt(file, free,
           "key 'free_thresh' (" + free.Scalar() + ") must be below 'occupied_thresh' (" + occupied.Scalar() + ")");

  if (const YAML::Node mode = doc["mode"]) {
    const std::string m = mode.IsScalar() ? mode.Scalar() : "";
    if (m == "trinary") {
      y.mode = MapMode::kTrinary;
    } else if (m == "scale") {
      y.mode = MapMode::kScale;
    } else if (m == "raw") {
      y.mode = MapMode::kRaw;
    } else {
      failAt(file, mode, "key 'mode' must be trinary, scale or raw, got " + scalarText(mode));
    }
    if (y.mode == MapMode::kRaw && y.negate)
      y.warnings.push_back(fileError(file, lineOf(mode), "negate is ignored in raw mode (as in nav2 map_server)"));
  }
  return y;
}

// --- Images ----------------------------------------------------------------------------------------------

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Netpbm P2/P3/P5/P6, parsed here rather than by OpenCV, which decodes a truncated P5 without complaint.
GrayImage decodePnm(const std::string& bytes, const std::string& image, const std::string& yaml) {
  const std::string where = " (image of " + yaml + ")";
  const char kind = bytes[1];
  const bool ascii = kind == '2' || kind == '3';
  const int channels = (kind == '3' || kind == '6') ? 3 : 1;
  const std::string name = channels == 1 ? "PGM" : "PPM";
  std::size_t pos = 2;
  auto skipSpaceAndComments = [&] {
    while (pos < bytes.size()) {
      if (std::isspace(static_cast<unsigned char>(bytes[pos]))) {
        ++pos;
      } else if (bytes[pos] == '#') {
        while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
      } else {
        break;
      }
    }
  };
  // Reads a decimal integer token; false at the end of the data or on a non-digit.
  auto readNumber = [&](long& value) {
    skipSpaceAndComments();
    if (pos >= bytes.size() || !std::isdigit(static_cast<unsigned char>(bytes[pos]))) return false;
    value = 0;
    while (pos < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[pos]))) {
      value = value * 10 + (bytes[pos] - '0');
      if (value > 1000000000L) return false;
      ++pos;
    }
    return true;
  };
  long width = 0, height = 0, maxval = 0;
  if (!readNumber(width) || !readNumber(height) || !readNumber(maxval))
    throw Error(fileError(image, "malformed " + name + " header (expected width, height and maxval)" + where));
  if (width <= 0 || height <= 0 || maxval <= 0 || maxval > 65535)
    throw Error(fileError(image, "invalid " + name + " header: " + std::to_string(width) + " x " +
                                     std::to_string(height) + ", maxval " + std::to_string(maxval) + where));
  if (static_cast<double>(width) * height > kMaxPixels)
    throw Error(fileError(image, name + " of " + std::to_string(width) + " x " + std::to_string(height) +
                                     " pixels is too large" + where));

  GrayImage img;
  img.width = static_cast<int>(width);
  img.height = static_cast<int>(height);
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::size_t samples = pixels * channels;
  const double scale = 255.0 / static_cast<double>(maxval);
  std::vector<long> sample_values;
  if (ascii) {
    // Each ascii sample takes a digit and a separator: a header of more samples than the file has room for would
    // otherwise reserve what it claims (fuzzing: 1.1 GB for a 14-byte file); the loop below then says "truncated".
    sample_values.reserve(std::min(samples, (bytes.size() - pos + 1) / 2));  // pos <= size: readNumber stops there
    long v = 0;
    while (sample_values.size() < samples && readNumber(v)) {
      if (v > maxval)
        throw Error(fileError(
            image, name + " sample " + std::to_string(v) + " exceeds maxval " + std::to_string(maxval) + where));
      sample_values.push_back(v);
    }
    if (sample_values.size() < samples)
      throw Error(fileError(image, "truncated " + name + ": header says " + std::to_string(width) + " x " +
                                       std::to_string(height) + " (" + std::to_string(samples) +
                                       " samples), the file holds " + std::to_string(sample_values.size()) + where));
  } else {
    // Exactly one whitespace byte separates maxval from the binary samples.
    if (pos >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[pos])))
      throw Error(fileError(image, "truncated " + name + ": no pixel data after the header" + where));
    ++pos;
    const std::size_t bytes_per_sample = maxval > 255 ? 2 : 1;
    const std::size_t needed = samples * bytes_per_sample;
    const std::size_t available = bytes.size() - pos;
    if (available < needed)
      throw Error(fileError(image, "truncated " + name + ": header says " + std::to_string(width) + " x " +
                                       std::to_string(height) + " (" + std::to_string(needed) +
                                       " bytes of pixels), the file holds " + std::to_string(available) + where));
    sample_values.resize(samples);
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
    for (std::size_t i = 0; i < samples; ++i)
      sample_values[i] = bytes_per_sample == 1 ? data[i] : (data[2 * i] << 8 | data[2 * i + 1]);  // big-endian
  }
  img.value.resize(pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    long sum = 0;
    for (int c = 0; c < channels; ++c) sum += sample_values[i * channels + c];
    img.value[i] = static_cast<float>(scale * static_cast<double>(sum) / channels);
  }
  return img;
}

// PNG and whatever else OpenCV reads (8 or 16 bit; gray, gray+alpha, BGR, BGRA).
GrayImage decodeWithOpenCv(const std::string& bytes, const std::string& image, const std::string& yaml) {
  const std::string where = " (image of " + yaml + ")";
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw Error(fileError(image, "image file is too large to decode" + where));
  // OpenCV allocates the whole image from the header before decoding (up to 2^30 pixels): a 77-byte PNG saying
  // 30000 x 30000 RGBA 16-bit made it allocate 7.2 GB (fuzzing found it). PNG sizes are checked against the same
  // pixel limit as PNM first (the width and height are big-endian at bytes 16..23, in the IHDR chunk).
  if (bytes.size() >= 24 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) == 0 && bytes.compare(12, 4, "IHDR") == 0) {
    auto be32 = [&](std::size_t at) {
      double v = 0.0;
      for (std::size_t i = 0; i < 4; ++i) v = v * 256.0 + static_cast<unsigned char>(bytes[at + i]);
      return v;
    };
    const double width = be32(16), height = be32(20);
    if (width * height > kMaxPixels)
      throw Error(fileError(image, "PNG of " + formatNumber(width) + " x " + formatNumber(height) +
                                       " pixels is too large" + where));
  }
  cv::Mat mat;
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    mat = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(fileError(image, std::string("cannot decode the image: ") + e.what() + where));
  }
  if (mat.empty()) throw Error(fileError(image, "cannot decode the image (corrupt or unsupported format)" + where));
  if (mat.dims != 2 || (mat.depth() != CV_8U && mat.depth() != CV_16U))
    throw Error(fileError(image, "unsupported image depth (expected 8 or 16 bit per channel)" + where));
  const int channels = mat.channels();
  if (channels < 1 || channels > 4)
    throw Error(fileError(image, "unsupported image with " + std::to_string(channels) + " channels" + where));
  const bool has_alpha = channels == 2 || channels == 4;
  const int colour = has_alpha ? channels - 1 : channels;
  const double full = mat.depth() == CV_8U ? 255.0 : 65535.0;
  const double scale = 255.0 / full;

  GrayImage img;
  img.width = mat.cols;
  img.height = mat.rows;
  img.value.resize(static_cast<std::size_t>(mat.cols) * mat.rows);
  if (has_alpha) img.opaque.resize(img.value.size());
  for (int r = 0; r < mat.rows; ++r) {
    for (int c = 0; c < mat.cols; ++c) {
      double sample[4] = {0, 0, 0, 0};
      for (int k = 0; k < channels; ++k)
        sample[k] = mat.depth() == CV_8U ? mat.ptr<std::uint8_t>(r)[c * channels + k]
                                         : mat.ptr<std::uint16_t>(r)[c * channels + k];
      double sum = 0.0;
      for (int k = 0; k < colour; ++k) sum += sample[k];
      const std::size_t i = static_cast<std::size_t>(r) * mat.cols + c;
      img.value[i] = static_cast<float>(scale * sum / colour);
      if (has_alpha) img.opaque[i] = sample[channels - 1] >= full ? 1 : 0;
    }
  }
  return img;
}

GrayImage readImage(const std::string& image, const std::string& yaml, int image_line) {
  auto fail = [&](const std::string& what) {
    throw Error(image_line > 0 ? fileError(yaml, image_line, what) : fileError(yaml, what));
  };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(image, ec)) fail("image '" + image + "' not found");
  const std::string bytes = readBytes(image);
  if (bytes.empty()) fail("image '" + image + "' is empty or unreadable");
  if (bytes.size() >= 2 && bytes[0] == 'P' &&
      (bytes[1] == '2' || bytes[1] == '3' || bytes[1] == '5' || bytes[1] == '6'))
    return decodePnm(bytes, image, yaml);
  return decodeWithOpenCv(bytes, image, yaml);
}

// The OccupancyGrid value map_server would publish for a pixel: 0..100, or -1 for unknown.
double occupancyValue(const MapYaml& y, float value, bool opaque) {
  if (y.mode == MapMode::kRaw) return value > 100.0f ? -1.0 : static_cast<double>(value);
  if (!opaque) return -1.0;
  const double v = y.negate ? 255.0 - value : value;
  const double p = (255.0 - v) / 255.0;
  if (p > y.occupied_thresh) return 100.0;
  if (p < y.free_thresh) return 0.0;
  if (y.mode == MapMode::kTrinary) return -1.0;
  return 99.0 * (p - y.free_thresh) / (y.occupied_thresh - y.free_thresh);
}

}  // namespace

World loadMapServerWorld(const std::string& yaml_path, const Options& options) {
  const double wall_height = options.getDouble("wall_height", 1.0);
  if (!(wall_height > 0.0))
    throw Error(fileError(
        yaml_path, "option 'wall_height' must be positive (metres), got " + options.getString("wall_height", "")));
  const std::string unknown = options.getString("unknown", "blocked");
  if (unknown != "blocked" && unknown != "free")
    throw Error(fileError(yaml_path, "option 'unknown' must be blocked or free, got '" + unknown + "'"));
  const bool unknown_is_wall = unknown == "blocked";

  MapYaml y = readMapYaml(yaml_path);
  const GrayImage img = readImage(y.image_path, yaml_path, y.image_line);

  // Row 0 of the image is the north edge; the origin is the lower-left pixel's corner.
  World world(std::filesystem::path(y.image_path).stem().string(), yaml_path, y.origin_x, y.origin_y, img.width,
              img.height, y.resolution_m);
  const auto top = static_cast<float>(wall_height);
  for (int row = 0; row < img.height; ++row) {
    const int iy = img.height - 1 - row;
    for (int col = 0; col < img.width; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * img.width + col;
      const double occ = occupancyValue(y, img.value[i], img.opaque.empty() || img.opaque[i]);
      if (occ >= 50.0 || (occ < 0.0 && unknown_is_wall)) world.setCell(col, iy, 0.0f, top);
    }
  }
  world.warnings() = std::move(y.warnings);
  return world;
}

}  // namespace hitmap::world
