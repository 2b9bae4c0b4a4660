#include "hitmap/map/LocalElevationMap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "hitmap/common/Error.h"

namespace hitmap::map {

namespace {

constexpr int kAzimuthBins = 360;

int azimuthBin(double dx, double dy) {
  const double a = std::atan2(dy, dx);  // [-pi, pi]
  const int bin = static_cast<int>((a + M_PI) * (kAzimuthBins / (2.0 * M_PI)));
  return bin < 0 ? 0 : bin >= kAzimuthBins ? kAzimuthBins - 1 : bin;
}

constexpr int kMaxCells = 4096;        // per side (4096^2 cells of 12 bytes: 200 MB)
constexpr double kMaxCellIndex = 1073741824.0;  // 2^30: global cell indices stay far from int overflow
constexpr double kMaxBaseZ = 1e6;

void require(bool ok, const std::string& key, const std::string& what, double value) {
  if (!ok) throw Error("LocalElevationMap: " + key + " " + what + ", got " + formatNumber(value));
}

// Origin cell on one axis for a robot at p: the window cell holding p, by the grid's own arithmetic
// (floor((p - o * res) / res)), is n / 2. Starting from floor(p / res) - n / 2, rounding may leave it one
// off near a cell border; one step fixes that. Within rounding of a border no origin may give exactly
// n / 2 (one gives n / 2 - 1, the next n / 2 + 1); then the robot lies on the border of the robot cell
// and the first origin is kept.
int originFor(double p, double res, int n) {
  const int half = robotCellIndex(n);
  int o = static_cast<int>(std::floor(p / res)) - half;
  const double k = std::floor((p - static_cast<double>(o) * res) / res);
  if (k != half) {
    const int o2 = o + static_cast<int>(k) - half;
    if (std::floor((p - static_cast<double>(o2) * res) / res) == half) o = o2;
  }
  return o;
}

}  // namespace

LocalElevationMap::LocalElevationMap() : LocalElevationMap(Params()) {}

LocalElevationMap::LocalElevationMap(const Params& params) : params_(params) {
  const Params& p = params_;
  require(std::isfinite(p.resolution_m) && p.resolution_m > 0.0, "resolution_m", "must be finite and > 0",
          p.resolution_m);
  require(std::isfinite(p.size_m) && p.size_m >= 1.0, "size_m",
          "must be finite and >= 1.0 m (a few robot widths)", p.size_m);
  const double cells = p.size_m / p.resolution_m;
  require(cells <= kMaxCells, "size_m", "/ resolution_m must be at most " + std::to_string(kMaxCells) + " cells",
          cells);
  const double whole = std::round(cells);
  require(std::abs(cells - whole) <= 1e-6 * whole, "size_m", "must be a whole number of cells of resolution_m",
          p.size_m);
  require(whole >= 3.0, "size_m", "must span at least 3 cells of resolution_m", p.size_m);
  fusion_ = makeFusionParams(p, require);

  n_ = static_cast<int>(whole);
  grid_.size = n_;
  grid_.resolution_m = p.resolution_m;
  cells_.assign(static_cast<std::size_t>(n_) * n_, HeightCell{});
  frame_span_.assign(cells_.size(), FrameSpan{});
  flags_.assign(cells_.size(), 0);
  require(p.surface_side_m >= 0.0 && p.surface_side_m <= 0.5 * p.resolution_m, "surface_side_m",
          "must be in [0, resolution_m / 2]", p.surface_side_m);
  require(p.look_over_min_range_m >= 0.0, "look_over_min_range_m", "must be >= 0 (infinity: off)", p.look_over_min_range_m);
  require(std::isfinite(p.look_over_min_height_m) && p.look_over_min_height_m >= 0.0, "look_over_min_height_m",
          "must be finite and >= 0", p.look_over_min_height_m);
  azimuth_bins_.assign(kAzimuthBins, AzimuthBin{});
  span_threshold_ = verticalSpanThreshold(p.vertical_span_m, p.resolution_m);
  touched_.reserve(cells_.size());
  cells_.shrink_to_fit();

  // Centred on the O origin; nothing to clear yet.
  origin_cell_ = Vec2i(originFor(0.0, p.resolution_m, n_), originFor(0.0, p.resolution_m, n_));
  start_x_ = floorMod(origin_cell_.x(), n_);
  start_y_ = floorMod(origin_cell_.y(), n_);
  grid_.origin_O = origin_cell_.cast<double>() * p.resolution_m;
}

void LocalElevationMap::moveTo(const Vec2& p_O) {
  const double res = params_.resolution_m;
  if (!p_O.allFinite() || std::abs(p_O.x() / res) >= kMaxCellIndex || std::abs(p_O.y() / res) >= kMaxCellIndex)
    throw Error("LocalElevationMap::moveTo: position (" + formatNumber(p_O.x()) + ", " + formatNumber(p_O.y()) +
                ") is not finite or too far from the odometry origin");
  const Vec2i next(originFor(p_O.x(), res, n_), originFor(p_O.y(), res, n_));
  const std::int64_t dx = static_cast<std::int64_t>(next.x()) - origin_cell_.x();
  const std::int64_t dy = static_cast<std::int64_t>(next.y()) - origin_cell_.y();
  if (dx == 0 && dy == 0) return;

  if (std::abs(dx) >= n_ || std::abs(dy) >= n_) {
    clear();
  } else {
    // A cell that leaves shares its slot with the one that enters (global g and g +- n): clearing the slots
    // of the leaving columns and rows is all a scroll needs.
    const std::int64_t ox = origin_cell_.x(), oy = origin_cell_.y();
    for (std::int64_t k = 0; k < std::abs(dx); ++k)
      clearColumn(floorMod(dx > 0 ? ox + k : ox + n_ - 1 - k, n_));
    for (std::int64_t k = 0; k < std::abs(dy); ++k)
      clearRow(floorMod(dy > 0 ? oy + k : oy + n_ - 1 - k, n_));
  }
  origin_cell_ = next;
  start_x_ = floorMod(origin_cell_.x(), n_);
  start_y_ = floorMod(origin_cell_.y(), n_);
  grid_.origin_O = origin_cell_.cast<double>() * res;
}

IntegrationStats LocalElevationMap::integrate(const pcl::PointCloud<pcl::PointXYZ>& cloud_S, const Iso3& T_O_S,
                                              double base_z_O) {
  if (!T_O_S.matrix().allFinite()) throw Error("LocalElevationMap::integrate: T_O_S is not finite");
  if (!std::isfinite(base_z_O) || std::abs(base_z_O) > kMaxBaseZ)
    throw Error("LocalElevationMap::integrate: base_z_O must be finite and within +-1e6 m, got " + formatNumber(base_z_O));

  IntegrationStats stats;
  stats.points_in = cloud_S.size();
  const WindowGrid grid = grid_;
  const Vec3 sensor = T_O_S.translation();
  const bool look_over = std::isfinite(params_.look_over_min_range_m);
  const double side_m = params_.surface_side_m;
  std::size_t initialized = 0, fused = 0, replaced = 0, rejected = 0;
  const DroppedPoints dropped = forEachPointInBand<std::size_t>(
      cloud_S, T_O_S, base_z_O - params_.band_below_m, base_z_O + params_.band_above_m,
      [&](const Vec3& p_O, std::size_t& key) {
        int ix, iy;
        Vec2 at = p_O.head<2>();
        if (side_m > 0.0) {
          const Vec2 ray = at - sensor.head<2>();
          const double len = ray.norm();
          if (len > 0.0) at += (side_m / len) * ray;
        }
        if (!grid.cellOf(at, ix, iy)) return false;
        key = slot(ix, iy);
        return true;
      },
      [&](std::size_t key, const Vec3& p_O, const Vec3& p_S) {
        const float v = pointVariance(static_cast<float>(p_S.squaredNorm()), fusion_);
        const float z = static_cast<float>(p_O.z());
        if (look_over) {
          const double dx = p_O.x() - sensor.x(), dy = p_O.y() - sensor.y();
          const int bin = azimuthBin(dx, dy);
          const float r2 = static_cast<float>(dx * dx + dy * dy);
          AzimuthBin& b = azimuth_bins_[bin];
          if (r2 > b.range2) b = AzimuthBin{r2, static_cast<float>(p_O.x()), static_cast<float>(p_O.y()), z};
        }
        FrameSpan& f = frame_span_[key];
        float& lo = f.lo;
        float& hi = f.hi;
        if (!(lo == lo)) {  // NaN: first point of the frame in this cell
          lo = hi = z;
          touched_.push_back(static_cast<std::uint32_t>(key));
        } else {
          lo = z < lo ? z : lo;
          hi = z > hi ? z : hi;
        }
        switch (fuseHeight(cells_[key], z, v, fusion_)) {
          case FusionOutcome::Initialized: ++initialized; break;
          case FusionOutcome::Fused: ++fused; break;
          case FusionOutcome::Replaced: ++replaced; break;
          case FusionOutcome::Rejected: ++rejected; break;
        }
      });
  // Vertical surfaces: the cell keeps the top of the frame's points (see Params::vertical_span_m).
  const float span = span_threshold_;
  for (std::uint32_t key : touched_) {
    HeightCell& c = cells_[key];
    FrameSpan& f = frame_span_[key];
    if (f.hi - f.lo > span && c.count > 0) {
      flags_[key] |= kVerticalBit;
      if (f.hi > c.height) {
        c.height = f.hi;
        c.count = 1;
        ++stats.raised_cells;
      }
    }
    f = FrameSpan{};
  }
  touched_.clear();
  if (look_over) markLookedOver(sensor);
  stats.non_finite = dropped.non_finite;
  stats.outside_window = dropped.outside_map;
  stats.outside_band = dropped.outside_band;
  stats.initialized = initialized;
  stats.fused = fused;
  stats.replaced = replaced;
  stats.rejected = rejected;
  return stats;
}

std::size_t LocalElevationMap::assumeGround(const Vec2& centre_O, double radius_m, double z_O, double variance_m2) {
  if (!centre_O.allFinite() || !std::isfinite(radius_m) || radius_m < 0.0 || !std::isfinite(z_O) ||
      !std::isfinite(variance_m2) || !(variance_m2 > 0.0))
    throw Error("LocalElevationMap::assumeGround: the centre, radius (>= 0), height and variance (> 0) must be finite");
  const double res = grid_.resolution_m;
  // The centre may lie outside the window: the disc is clipped to it below.
  const int cx = static_cast<int>(std::floor((centre_O.x() - grid_.origin_O.x()) / res));
  const int cy = static_cast<int>(std::floor((centre_O.y() - grid_.origin_O.y()) / res));
  const int reach = static_cast<int>(std::ceil(radius_m / res)) + 1;
  std::size_t set = 0;
  for (int iy = std::max(0, cy - reach); iy <= std::min(n_ - 1, cy + reach); ++iy)
    for (int ix = std::max(0, cx - reach); ix <= std::min(n_ - 1, cx + reach); ++ix) {
      if ((grid_.cellCenter(ix, iy) - centre_O).norm() > radius_m) continue;
      HeightCell& c = cells_[slot(ix, iy)];
      if (c.count > 0) continue;
      c.height = static_cast<float>(z_O);
      c.variance = static_cast<float>(variance_m2);
      c.count = 1;
      ++set;
    }
  return set;
}

void LocalElevationMap::clear() {
  std::fill(cells_.begin(), cells_.end(), HeightCell{});
  std::fill(flags_.begin(), flags_.end(), 0);
}

bool LocalElevationMap::isVertical(int ix, int iy) const {
  cellAt(ix, iy);  // range check
  return (flags_[slot(ix, iy)] & kVerticalBit) != 0;
}

bool LocalElevationMap::isLookedOver(int ix, int iy) const {
  cellAt(ix, iy);  // range check
  return (flags_[slot(ix, iy)] & kLookedOverBit) != 0;
}

void LocalElevationMap::markLookedOver(const Vec3& sensor_O) {
  // Each bin's ray, in plan view, from look_over_min_range_m to where it comes down to look_over_min_height_m
  // above its hit, sampled every half cell. The ray's height over plan distance t is linear: z_s + (z_hit - z_s) t / range.
  const double res = grid_.resolution_m, step = 0.5 * res, r0 = params_.look_over_min_range_m;
  const double h = params_.look_over_min_height_m;
  const Vec2 sensor = sensor_O.head<2>();
  for (AzimuthBin& b : azimuth_bins_) {
    if (b.range2 < 0.0f) continue;
    const double range = std::sqrt(static_cast<double>(b.range2));
    const double drop = sensor_O.z() - b.z;  // the ray's height above its hit at the sensor
    const double t_end = drop > h ? range * (1.0 - h / drop) : 0.0;
    if (t_end > r0) {
      const Vec2 dir = (Vec2(b.x, b.y) - sensor) / range;
      for (double t = r0; t < t_end; t += step) {
        int ix = 0, iy = 0;
        if (grid_.cellOf(sensor + t * dir, ix, iy)) flags_[slot(ix, iy)] |= kLookedOverBit;
      }
    }
    b = AzimuthBin{};
  }
}

void LocalElevationMap::unrollFlag(std::uint8_t bit, std::vector<std::uint8_t>& out) const {
  if (out.size() != flags_.size()) out.resize(flags_.size());
  for (int iy = 0; iy < n_; ++iy) {
    const std::uint8_t* row = flags_.data() + static_cast<std::size_t>(circularIndex(iy, start_y_, n_)) * n_;
    std::uint8_t* dst = out.data() + static_cast<std::size_t>(iy) * n_;
    for (int ix = 0, sx = start_x_; ix < n_; ++ix, sx = (sx + 1 == n_ ? 0 : sx + 1)) dst[ix] = (row[sx] & bit) ? 1 : 0;
  }
}

void LocalElevationMap::unrollVertical(std::vector<std::uint8_t>& vertical) const { unrollFlag(kVerticalBit, vertical); }

void LocalElevationMap::unrollLookedOver(std::vector<std::uint8_t>& looked_over) const {
  unrollFlag(kLookedOverBit, looked_over);
}

void LocalElevationMap::clearColumn(int sx) {
  for (int sy = 0; sy < n_; ++sy) {
    cells_[static_cast<std::size_t>(sy) * n_ + sx] = HeightCell{};
    flags_[static_cast<std::size_t>(sy) * n_ + sx] = 0;
  }
}

void LocalElevationMap::clearRow(int sy) {
  const auto begin = cells_.begin() + static_cast<std::ptrdiff_t>(sy) * n_;
  std::fill(begin, begin + n_, HeightCell{});
  std::fill(flags_.begin() + static_cast<std::ptrdiff_t>(sy) * n_, flags_.begin() + static_cast<std::ptrdiff_t>(sy + 1) * n_, 0);
}

const HeightCell& LocalElevationMap::cellAt(int ix, int iy) const {
  if (!grid_.isInside(ix, iy))
    throw Error("LocalElevationMap: cell (" + std::to_string(ix) + ", " + std::to_string(iy) +
                ") is outside the " + std::to_string(n_) + " x " + std::to_string(n_) + " window");
  return cells_[slot(ix, iy)];
}

float LocalElevationMap::height(int ix, int iy) const {
  const HeightCell& c = cellAt(ix, iy);
  return c.count > 0 ? c.height : std::numeric_limits<float>::quiet_NaN();
}

float LocalElevationMap::variance(int ix, int iy) const {
  const HeightCell& c = cellAt(ix, iy);
  return c.count > 0 ? c.variance : std::numeric_limits<float>::quiet_NaN();
}

void LocalElevationMap::unroll(std::vector<float>& height, std::vector<float>& variance) const {
  const std::size_t cells = cells_.size();
  if (height.size() != cells) height.resize(cells);
  if (variance.size() != cells) variance.resize(cells);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int iy = 0; iy < n_; ++iy) {
    const HeightCell* row = cells_.data() + static_cast<std::size_t>(circularIndex(iy, start_y_, n_)) * n_;
    float* h = height.data() + static_cast<std::size_t>(iy) * n_;
    float* v = variance.data() + static_cast<std::size_t>(iy) * n_;
    // Window columns 0.. start in slot start_x_ and wrap at the end of the storage row.
    for (int ix = 0, sx = start_x_; ix < n_; ++ix, sx = (sx + 1 == n_ ? 0 : sx + 1)) {
      const HeightCell& c = row[sx];
      const bool known = c.count > 0;
      h[ix] = known ? c.height : nan;
      v[ix] = known ? c.variance : nan;
    }
  }
}

std::size_t LocalElevationMap::memoryBytes() const {
  return sizeof(*this) + cells_.capacity() * sizeof(HeightCell) +
         frame_span_.capacity() * sizeof(FrameSpan) + touched_.capacity() * sizeof(std::uint32_t) + flags_.capacity() +
         azimuth_bins_.capacity() * sizeof(AzimuthBin);
}

}  // namespace hitmap::map
