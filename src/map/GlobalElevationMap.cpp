#include "hitmap/map/GlobalElevationMap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"

namespace hitmap::map {

namespace {

constexpr double kMaxCellIndex = 1073741824.0;  // 2^30, as LocalElevationMap
constexpr double kMaxBaseZ = 1e6;
constexpr double kMaxAnchor_m = 1e6;

void require(bool ok, const std::string& key, const std::string& what, double value) {
  if (!ok) throw Error("GlobalElevationMap: " + key + " " + what + ", got " + formatNumber(value));
}

bool finitePose(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw) && std::abs(p.x) <= kMaxAnchor_m &&
         std::abs(p.y) <= kMaxAnchor_m;
}

std::string poseText(const Pose2& p) { return "(" + formatNumber(p.x) + ", " + formatNumber(p.y) + ", " + formatNumber(p.yaw) + ")"; }

}  // namespace

GlobalElevationMap::Params GlobalElevationMap::Params::fromLocal(const LocalElevationMap::Params& l) {
  Params p;
  p.resolution_m = l.resolution_m;
  p.band_below_m = l.band_below_m;
  p.band_above_m = l.band_above_m;
  p.mahalanobis_threshold = l.mahalanobis_threshold;
  p.min_variance_m2 = l.min_variance_m2;
  p.max_variance_m2 = l.max_variance_m2;
  p.noise_a_m = l.noise_a_m;
  p.noise_b_per_m = l.noise_b_per_m;
  p.vertical_span_m = l.vertical_span_m;
  return p;
}

GlobalElevationMap::GlobalElevationMap() : GlobalElevationMap(Params()) {}

GlobalElevationMap::GlobalElevationMap(const Params& params) : params_(params) {
  const Params& p = params_;
  require(std::isfinite(p.resolution_m) && p.resolution_m >= 1e-3, "resolution_m", "must be finite and >= 0.001 m",
          p.resolution_m);
  require(p.chunk_cells >= 1 && p.chunk_cells <= 1024, "chunk_cells", "must be in [1, 1024]", p.chunk_cells);
  fusion_ = makeFusionParams(p, require);
}

std::int64_t GlobalElevationMap::floorDiv(std::int64_t a) const {
  const std::int64_t n = params_.chunk_cells;
  const std::int64_t q = a / n;
  return (a % n != 0 && a < 0) ? q - 1 : q;
}

GlobalElevationMap::Cell& GlobalElevationMap::touch(std::int64_t cx, std::int64_t cy) {
  const std::int64_t kx = floorDiv(cx), ky = floorDiv(cy);
  const std::uint64_t k = key(kx, ky);
  if (last_chunk_ == nullptr || k != last_key_) {
    auto it = chunks_.find(k);
    if (it == chunks_.end()) {
      auto chunk = std::make_unique<Chunk>();
      chunk->cells.assign(static_cast<std::size_t>(params_.chunk_cells) * params_.chunk_cells, Cell{});
      it = chunks_.emplace(k, std::move(chunk)).first;
    }
    last_key_ = k;
    last_chunk_ = it->second.get();
  }
  if (!any_) {
    any_ = true;
    min_cx_ = max_cx_ = cx;
    min_cy_ = max_cy_ = cy;
  } else {
    min_cx_ = std::min(min_cx_, cx);
    max_cx_ = std::max(max_cx_, cx);
    min_cy_ = std::min(min_cy_, cy);
    max_cy_ = std::max(max_cy_, cy);
  }
  const std::int64_t n = params_.chunk_cells;
  return last_chunk_->cells[static_cast<std::size_t>((cy - ky * n) * n + (cx - kx * n))];
}

const GlobalElevationMap::Cell* GlobalElevationMap::find(std::int64_t cx, std::int64_t cy) const {
  const std::int64_t kx = floorDiv(cx), ky = floorDiv(cy);
  const auto it = chunks_.find(key(kx, ky));
  if (it == chunks_.end()) return nullptr;
  const std::int64_t n = params_.chunk_cells;
  return &it->second->cells[static_cast<std::size_t>((cy - ky * n) * n + (cx - kx * n))];
}

const GlobalElevationMap::Cell* GlobalElevationMap::findAt(double x, double y) const {
  const double fx = std::floor(x / params_.resolution_m), fy = std::floor(y / params_.resolution_m);
  if (!(std::abs(fx) < kMaxCellIndex && std::abs(fy) < kMaxCellIndex)) return nullptr;  // NaN too
  return find(static_cast<std::int64_t>(fx), static_cast<std::int64_t>(fy));
}

FusionOutcome GlobalElevationMap::fuseObservation(Cell& cell, const HeightCell& obs) {
  const std::uint32_t before = cell.h.count;
  const FusionOutcome o = fuseHeight(cell.h, obs.height, obs.variance, fusion_);
  // fuseHeight counts one point per call; an observation stands for obs.count points.
  if (o == FusionOutcome::Initialized || o == FusionOutcome::Replaced) {
    cell.h.count = obs.count;
  } else if (o == FusionOutcome::Fused) {
    const std::uint64_t c = static_cast<std::uint64_t>(before) + obs.count;
    cell.h.count = static_cast<std::uint32_t>(std::min<std::uint64_t>(c, std::numeric_limits<std::uint32_t>::max()));
  }
  return o;
}

GlobalElevationMap::Submap* GlobalElevationMap::submapById(int id) {
  for (Submap& s : submaps_)
    if (s.id == id) return &s;
  return nullptr;
}

void GlobalElevationMap::beginSubmap(int id, const Pose2& T_O_M) {
  if (submapById(id) != nullptr)
    throw Error("GlobalElevationMap::beginSubmap: submap id " + std::to_string(id) + " is already used");
  if (!finitePose(T_O_M))
    throw Error("GlobalElevationMap::beginSubmap: anchor " + poseText(T_O_M) + " of submap " + std::to_string(id) +
                " is not finite or beyond +-1e6 m");
  Submap s;
  s.id = id;
  s.T_O_M = T_O_M;
  submaps_.push_back(std::move(s));
  current_ = static_cast<int>(submaps_.size()) - 1;
}

Pose2 GlobalElevationMap::anchor(int id) const {
  for (const Submap& s : submaps_)
    if (s.id == id) return s.T_O_M;
  throw Error("GlobalElevationMap::anchor: unknown submap id " + std::to_string(id));
}

std::size_t GlobalElevationMap::observationCount() const {
  std::size_t n = 0;
  for (const Submap& s : submaps_) n += s.observations.size();
  return n;
}

std::size_t GlobalElevationMap::storedPointCount() const {
  std::size_t n = 0;
  for (const Submap& s : submaps_)
    for (const Observation& o : s.observations) n += o.points;
  return n;
}

IntegrationStats GlobalElevationMap::integrate(const pcl::PointCloud<pcl::PointXYZ>& cloud_S, const Iso3& T_O_S,
                                               double base_z_O) {
  if (current_ < 0)
    throw Error("GlobalElevationMap::integrate: no submap yet; call beginSubmap() before the first frame");
  if (!T_O_S.matrix().allFinite()) throw Error("GlobalElevationMap::integrate: T_O_S is not finite");
  if (!std::isfinite(base_z_O) || std::abs(base_z_O) > kMaxBaseZ)
    throw Error("GlobalElevationMap::integrate: base_z_O must be finite and within +-1e6 m, got " + formatNumber(base_z_O));

  // A new frame number marks the cells of this frame; on wrap-around every stale stamp is cleared.
  if (++frame_ == 0) {
    for (auto& kv : chunks_)
      for (Cell& c : kv.second->cells) c.stamp = 0;
    frame_ = 1;
  }
  scratch_.clear();

  IntegrationStats stats;
  stats.points_in = cloud_S.size();
  const double res = params_.resolution_m;
  std::size_t initialized = 0, fused = 0, replaced = 0, rejected = 0;

  // Stage 1: the frame's points fused per cell among themselves (the frame's observations).
  struct CellKey {
    std::int64_t cx = 0, cy = 0;
  };
  const DroppedPoints dropped = forEachPointInBand<CellKey>(
      cloud_S, T_O_S, base_z_O - params_.band_below_m, base_z_O + params_.band_above_m,
      [&](const Vec3& p_O, CellKey& key) {
        // Same cell arithmetic as WindowGrid::cellOf with a whole-cell origin: floor(x / res).
        const double fx = std::floor(p_O.x() / res), fy = std::floor(p_O.y() / res);
        if (!(std::abs(fx) < kMaxCellIndex && std::abs(fy) < kMaxCellIndex)) return false;
        key = {static_cast<std::int64_t>(fx), static_cast<std::int64_t>(fy)};
        return true;
      },
      [&](const CellKey& key, const Vec3& p_O, const Vec3& p_S) {
        Cell& cell = touch(key.cx, key.cy);  // only in-band points allocate chunks
        if (cell.stamp != frame_) {
          cell.stamp = frame_;
          cell.scratch = static_cast<std::uint32_t>(scratch_.size());
          Scratch s;
          s.cell = &cell;
          s.cx = key.cx;
          s.cy = key.cy;
          s.lo = s.hi = static_cast<float>(p_O.z());
          scratch_.push_back(s);
        }
        Scratch& s = scratch_[cell.scratch];
        s.lo = std::min(s.lo, static_cast<float>(p_O.z()));
        s.hi = std::max(s.hi, static_cast<float>(p_O.z()));
        const float v = pointVariance(static_cast<float>(p_S.squaredNorm()), fusion_);
        switch (fuseHeight(s.h, static_cast<float>(p_O.z()), v, fusion_)) {
          case FusionOutcome::Initialized: break;  // decided in stage 2
          case FusionOutcome::Fused: ++s.first_fused; break;
          case FusionOutcome::Replaced: ++s.first_replaced; break;
          case FusionOutcome::Rejected: ++rejected; break;
        }
      });

  // Stage 2: each observation into its global cell, and into the current submap in the anchor frame.
  Submap& sub = submaps_[static_cast<std::size_t>(current_)];
  const Pose2 T_M_O = sub.T_O_M.inverse();
  // No exact reserve here: that would defeat the vector's geometric growth (a copy of the submap per frame).
  const float span = verticalSpanThreshold(params_.vertical_span_m, params_.resolution_m);
  for (Scratch& s : scratch_) {
    // A vertical surface in the frame cell: the observation is its top (as LocalElevationMap::Params).
    if (s.hi - s.lo > span && s.h.count > 0 && s.hi > s.h.height) {
      s.h.height = s.hi;
      s.h.count = 1;
    }
    switch (fuseObservation(*s.cell, s.h)) {
      case FusionOutcome::Initialized: ++initialized; fused += s.first_fused; replaced += s.first_replaced; break;
      case FusionOutcome::Fused: fused += 1 + s.first_fused; replaced += s.first_replaced; break;
      case FusionOutcome::Replaced: replaced += 1 + s.first_replaced; fused += s.first_fused; break;
      case FusionOutcome::Rejected: rejected += 1 + s.first_fused + s.first_replaced; break;
    }
    const Vec2 centre_O((static_cast<double>(s.cx) + 0.5) * res, (static_cast<double>(s.cy) + 0.5) * res);
    const Vec2 p_M = T_M_O * centre_O;
    Observation o;
    o.x_M = static_cast<float>(p_M.x());
    o.y_M = static_cast<float>(p_M.y());
    o.height = s.h.height;
    o.variance = s.h.variance;
    o.points = s.h.count;
    sub.observations.push_back(o);
  }
  stats.non_finite = dropped.non_finite;
  stats.outside_window = dropped.outside_map;
  stats.outside_band = dropped.outside_band;
  stats.initialized = initialized;
  stats.fused = fused;
  stats.replaced = replaced;
  stats.rejected = rejected;
  return stats;
}

CorrectionStats GlobalElevationMap::applyCorrection(const std::map<int, Pose2>& corrected_anchors) {
  const Timer timer;
  // Validate everything first: a refused correction changes nothing.
  for (const auto& [id, pose] : corrected_anchors) {
    if (submapById(id) == nullptr)
      throw Error("GlobalElevationMap::applyCorrection: unknown submap id " + std::to_string(id));
    if (!finitePose(pose))
      throw Error("GlobalElevationMap::applyCorrection: anchor " + poseText(pose) + " of submap " +
                  std::to_string(id) + " is not finite or beyond +-1e6 m");
  }
  CorrectionStats stats;
  for (const auto& [id, pose] : corrected_anchors) {
    Submap* s = submapById(id);
    if (s->T_O_M.x != pose.x || s->T_O_M.y != pose.y || s->T_O_M.yaw != pose.yaw) ++stats.submaps_moved;
    s->T_O_M = pose;
  }

  // Clear the grid, keeping the chunk memory for the rebuild; chunks left untouched are released after.
  std::vector<std::unique_ptr<Chunk>> spare;
  spare.reserve(chunks_.size());
  for (auto& kv : chunks_) spare.push_back(std::move(kv.second));
  chunks_.clear();
  last_chunk_ = nullptr;
  any_ = false;

  const double res = params_.resolution_m;
  for (const Submap& sub : submaps_) {
    const Pose2& T = sub.T_O_M;
    const double c = std::cos(T.yaw), s = std::sin(T.yaw);
    for (const Observation& o : sub.observations) {
      // As Pose2::operator*(Vec2), spelled out so the same rounding happens as in integrate's inverse.
      const double x = T.x + c * o.x_M - s * o.y_M;
      const double y = T.y + s * o.x_M + c * o.y_M;
      const double fx = std::floor(x / res), fy = std::floor(y / res);
      if (!(std::abs(fx) < kMaxCellIndex && std::abs(fy) < kMaxCellIndex)) continue;  // bounded anchors: never
      const std::int64_t cx = static_cast<std::int64_t>(fx), cy = static_cast<std::int64_t>(fy);
      const std::int64_t kx = floorDiv(cx), ky = floorDiv(cy);
      const std::uint64_t k = key(kx, ky);
      if ((last_chunk_ == nullptr || k != last_key_) && chunks_.find(k) == chunks_.end()) {
        std::unique_ptr<Chunk> chunk;
        if (!spare.empty()) {
          chunk = std::move(spare.back());
          spare.pop_back();
          std::fill(chunk->cells.begin(), chunk->cells.end(), Cell{});
        } else {
          chunk = std::make_unique<Chunk>();
          chunk->cells.assign(static_cast<std::size_t>(params_.chunk_cells) * params_.chunk_cells, Cell{});
        }
        chunks_.emplace(k, std::move(chunk));
        last_chunk_ = nullptr;
      }
      HeightCell h;
      h.height = o.height;
      h.variance = o.variance;
      h.count = o.points;
      fuseObservation(touch(cx, cy), h);
      ++stats.observations;
      stats.points += o.points;
    }
  }
  // Stamps were reset with the cells: restart the frame numbers too.
  frame_ = 0;
  stats.chunks_after = chunks_.size();
  stats.elapsed_ms = timer.elapsedMs();
  return stats;
}

void GlobalElevationMap::clear() {
  decltype(chunks_)().swap(chunks_);
  std::vector<Submap>().swap(submaps_);
  std::vector<Scratch>().swap(scratch_);
  current_ = -1;
  frame_ = 0;
  last_chunk_ = nullptr;
  any_ = false;
}

bool GlobalElevationMap::isKnown(double x, double y) const {
  const Cell* c = findAt(x, y);
  return c != nullptr && c->h.count > 0;
}

float GlobalElevationMap::height(double x, double y) const {
  const Cell* c = findAt(x, y);
  return c != nullptr && c->h.count > 0 ? c->h.height : std::numeric_limits<float>::quiet_NaN();
}

float GlobalElevationMap::variance(double x, double y) const {
  const Cell* c = findAt(x, y);
  return c != nullptr && c->h.count > 0 ? c->h.variance : std::numeric_limits<float>::quiet_NaN();
}

std::uint32_t GlobalElevationMap::count(double x, double y) const {
  const Cell* c = findAt(x, y);
  return c != nullptr ? c->h.count : 0u;
}

Bounds2 GlobalElevationMap::bounds() const {
  Bounds2 b;
  if (!any_) return b;
  const double res = params_.resolution_m;
  b.min_x = static_cast<double>(min_cx_) * res;
  b.max_x = static_cast<double>(max_cx_ + 1) * res;
  b.min_y = static_cast<double>(min_cy_) * res;
  b.max_y = static_cast<double>(max_cy_ + 1) * res;
  return b;
}

std::size_t GlobalElevationMap::knownCellCount() const {
  std::size_t n = 0;
  for (const auto& kv : chunks_)
    for (const Cell& c : kv.second->cells) n += c.h.count > 0;
  return n;
}

void GlobalElevationMap::extract(const WindowGrid& grid, std::vector<float>& heights,
                                 std::vector<float>& variances) const {
  const double res = params_.resolution_m;
  if (!(grid.size >= 0 && std::abs(grid.resolution_m - res) <= 1e-9 * res))
    throw Error("GlobalElevationMap::extract: window resolution " + formatNumber(grid.resolution_m) +
                " m differs from the map's " + formatNumber(res) + " m (or the size " + std::to_string(grid.size) +
                " is negative)");
  if (!grid.origin_O.allFinite() || std::abs(grid.origin_O.x() / res) >= kMaxCellIndex ||
      std::abs(grid.origin_O.y() / res) >= kMaxCellIndex)
    throw Error("GlobalElevationMap::extract: window origin is not finite or too far from the odometry origin");
  const std::size_t cells = grid.cellCount();
  if (heights.size() != cells) heights.resize(cells);
  if (variances.size() != cells) variances.resize(cells);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::int64_t n = params_.chunk_cells;
  for (int iy = 0; iy < grid.size; ++iy) {
    std::uint64_t cached = 0;
    const Chunk* chunk = nullptr;
    bool have = false;
    for (int ix = 0; ix < grid.size; ++ix) {
      const Vec2 c = grid.cellCenter(ix, iy);
      const std::int64_t cx = static_cast<std::int64_t>(std::floor(c.x() / res));
      const std::int64_t cy = static_cast<std::int64_t>(std::floor(c.y() / res));
      const std::int64_t kx = floorDiv(cx), ky = floorDiv(cy);
      const std::uint64_t k = key(kx, ky);
      if (!have || k != cached) {
        const auto it = chunks_.find(k);
        chunk = it == chunks_.end() ? nullptr : it->second.get();
        cached = k;
        have = true;
      }
      const std::size_t out = grid.index(ix, iy);
      const Cell* cell =
          chunk == nullptr ? nullptr : &chunk->cells[static_cast<std::size_t>((cy - ky * n) * n + (cx - kx * n))];
      const bool known = cell != nullptr && cell->h.count > 0;
      heights[out] = known ? cell->h.height : nan;
      variances[out] = known ? cell->h.variance : nan;
    }
  }
}

std::size_t GlobalElevationMap::memoryBytes() const {
  // An unordered_map node holds the key/value pair, the next pointer and (libstdc++) no cached hash for
  // integer keys; a bucket is one pointer.
  constexpr std::size_t kNode = sizeof(std::pair<const std::uint64_t, std::unique_ptr<Chunk>>) + sizeof(void*);
  std::size_t bytes = sizeof(*this) + chunks_.bucket_count() * sizeof(void*);
  for (const auto& kv : chunks_) bytes += kNode + sizeof(Chunk) + kv.second->cells.capacity() * sizeof(Cell);
  bytes += submaps_.capacity() * sizeof(Submap);
  for (const Submap& s : submaps_) bytes += s.observations.capacity() * sizeof(Observation);
  bytes += scratch_.capacity() * sizeof(Scratch);
  return bytes;
}

}  // namespace hitmap::map
