#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <unordered_map>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Types.h"
#include "hitmap/map/HeightFusion.h"
#include "hitmap/map/LocalElevationMap.h"
#include "hitmap/map/WindowGrid.h"

namespace hitmap::map {

// What applyCorrection() did.
struct CorrectionStats {
  std::size_t submaps_moved = 0;       // submaps whose anchor changed
  std::size_t observations = 0;        // stored observations re-fused (all of them)
  std::size_t points = 0;              // sum of their point counts (== storedPointCount())
  std::size_t chunks_after = 0;        // chunks of the rebuilt grid
  double elapsed_ms = 0.0;             // wall clock of the re-fusion (reported, never asserted)
};

// GEM-like global elevation map (DESIGN 5.7, the gem_costmap baseline): every observation kept, in storage
// that grows with the explored area, and re-fusable after a pose correction.
//
// Grid: global cell (cx, cy) = (floor(x / res), floor(y / res)) in the odometry frame O, the same cells as
// LocalElevationMap's. Cells live in square chunks of chunk_cells x chunk_cells, kept in a hash map keyed by
// chunk coordinates and allocated when a point first lands in them; memoryBytes() (real capacities) thus
// grows about linearly with the explored area.
//
// Observations (GEM's submaps): every integrate() belongs to the current submap (beginSubmap(id, T_O_M)).
// A frame's points are first fused per cell among themselves (fuseHeight(), the frame's order), giving one
// observation per touched cell per frame: height, variance, point count, and the cell centre in the
// submap's anchor frame M. That observation is then fused into the global cell (fuseHeight() again) and
// appended to the submap. applyCorrection() moves anchors, clears the grid and re-fuses every observation of
// every submap in the original order at T_O_M' * p_M: cost proportional to the number of stored
// observations (frames x cells seen per frame), which is the point the paper makes about this baseline.
// Because integrate() fuses exactly the observations it stores, re-fusing with unchanged anchors rebuilds
// the same map bit for bit. Heights are in O and corrections are planar (Pose2), so z is never changed.
// An observation sits at its old cell's centre, so after a correction with rotation or a sub-cell shift it
// lands in the cell holding T_O_M' * p_M: a resampling error of up to half a cell diagonal, as GEM's own
// submap re-fusion has; two observations of one frame may then share a cell and are fused in order.
// Sizes: a cell is 20 bytes (HeightCell + 8 bytes of per-frame bookkeeping), an observation 20 bytes.
//
// Versus LocalElevationMap (same Params names and semantics where they apply: band, gate, variance clamps,
// noise model): one frame into unknown cells gives bit-identical cells; over several frames the frame-level
// summaries are fused instead of single points, so a cell whose points all share one height gets exactly
// that height, while noisy cells differ by the usual Kalman weighting within the variance floor
// (a fraction of the point sigma).
//
// Bad input: non-finite points are dropped and counted (non_finite); points so far from the O origin that
// cell indices would overflow (|x / res| >= 2^30) count as outside_window; points outside the height band
// as outside_band. integrate() before any beginSubmap() is refused (hitmap::Error): an observation without
// a submap could never be corrected. Stats per point, so the local map's identity holds: points_in ==
// non_finite + outside_window + outside_band + initialized + fused + replaced + rejected; a point's outcome
// is its outcome within its frame cell, except that the frame cell's first point takes the observation's
// outcome in the global cell, and if the global cell rejects the observation all its points count as
// rejected (they changed nothing).
//
// Life cycle: created from Params (validated, hitmap::Error names the field) empty, with no submap. The
// owner calls beginSubmap() at each keyframe, integrate() every frame, applyCorrection() after a loop
// closure; clear() forgets cells and submaps. Queries take O coordinates; extract() copies any window in
// window order for Traversability / Inflation. Memory grows with the explored area (chunks) and with the
// number of frames (observations); the per-frame scratch grows to the largest frame and is then reused.
class GlobalElevationMap {
 public:
  struct Params {
    double resolution_m = 0.1;  // cell side (paper: sim 0.1, real 0.2)
    int chunk_cells = 64;       // chunk side in cells (1 .. 1024)
    // As LocalElevationMap::Params (see there for the sources of the defaults).
    double band_below_m = 5.0;
    double band_above_m = 0.8;
    double mahalanobis_threshold = 3.0;
    double min_variance_m2 = 1e-4;
    double max_variance_m2 = 1e4;
    double noise_a_m = 0.018;
    double noise_b_per_m = 0.0006;
    double vertical_span_m = 0.0;  // a frame cell whose points span more takes their top (0: automatic, inf: off)

    // The fusion-related fields of a local map's Params, and this map's resolution.
    static Params fromLocal(const LocalElevationMap::Params& local);
  };

  // One frame's summary of one cell, as stored per submap.
  struct Observation {
    float x_M = 0.0f, y_M = 0.0f;  // the cell centre at integration time, in the submap's anchor frame
    float height = 0.0f;           // m, in O
    float variance = 0.0f;         // m^2
    std::uint32_t points = 0;      // points in its estimate (HeightCell::count: a replacement restarts it)
  };

  GlobalElevationMap();  // default Params
  explicit GlobalElevationMap(const Params& params);

  const Params& params() const { return params_; }

  // Starts submap id (new ids only, any int) anchored at T_O_M; later integrate() calls belong to it.
  // Throws hitmap::Error for a used id or a non-finite anchor.
  void beginSubmap(int id, const Pose2& T_O_M);
  int currentSubmap() const { return current_; }  // -1 before the first beginSubmap()
  std::size_t submapCount() const { return submaps_.size(); }
  Pose2 anchor(int id) const;                           // throws for an unknown id
  std::size_t observationCount() const;                 // over all submaps
  std::size_t storedPointCount() const;                 // sum of the observations' point counts

  // Fuses a cloud taken at T_O_S (p_O = T_O_S * p_S) by a robot whose base is at base_z_O, and records it
  // in the current submap. Throws hitmap::Error (changing nothing) before beginSubmap(), for a non-finite
  // T_O_S or a base_z_O not finite or beyond +-1e6 m.
  IntegrationStats integrate(const pcl::PointCloud<pcl::PointXYZ>& cloud_S, const Iso3& T_O_S, double base_z_O);

  // Sets the listed submaps' anchors (others keep theirs), clears the grid and re-fuses every stored
  // observation. Throws hitmap::Error (changing nothing) for an unknown id or a non-finite pose.
  CorrectionStats applyCorrection(const std::map<int, Pose2>& corrected_anchors);

  // Forgets cells and submaps (back to the freshly constructed state; chunk memory is released).
  void clear();

  // Queries at a point of O (any point: unknown outside the touched area). NaN when unknown.
  bool isKnown(double x, double y) const;
  float height(double x, double y) const;
  float variance(double x, double y) const;
  std::uint32_t count(double x, double y) const;
  // Union of the touched cells (cells with count > 0), in O; all zero when nothing is known.
  Bounds2 bounds() const;
  std::size_t chunkCount() const { return chunks_.size(); }
  std::size_t knownCellCount() const;

  // Copies the window grid (any origin and size; its resolution must equal the map's, else hitmap::Error)
  // in window order: each window cell takes the global cell holding its centre; NaN for unknown cells.
  // Resizes only when the sizes differ.
  void extract(const WindowGrid& grid, std::vector<float>& heights, std::vector<float>& variances) const;

  // Bytes held: the object, the chunks (cells and hash-map nodes and buckets), the stored observations and
  // the per-frame scratch, by capacity.
  std::size_t memoryBytes() const;

 private:
  struct Cell {
    HeightCell h;
    std::uint32_t stamp = 0;    // frame number that last touched the cell (integrate's per-frame scratch)
    std::uint32_t scratch = 0;  // that frame's scratch index
  };
  struct Chunk {
    std::vector<Cell> cells;  // chunk_cells^2, row-major
  };
  struct Submap {
    int id = 0;
    Pose2 T_O_M;
    std::vector<Observation> observations;
  };
  struct Scratch {  // one touched cell of the frame being integrated
    HeightCell h;
    Cell* cell = nullptr;
    std::int64_t cx = 0, cy = 0;
    std::uint32_t first_fused = 0;  // points of the frame cell that fused / replaced within the frame
    std::uint32_t first_replaced = 0;
    float lo = 0.0f, hi = 0.0f;  // the frame's lowest and highest point in the cell
  };

  // Chunk indices stay within +-2^30 / chunk_cells, so 32 bits each are plenty (unsigned: no UB shifts).
  static std::uint64_t key(std::int64_t kx, std::int64_t ky) {
    return (static_cast<std::uint64_t>(kx) << 32) ^ static_cast<std::uint32_t>(ky);
  }
  std::int64_t floorDiv(std::int64_t a) const;
  Cell& touch(std::int64_t cx, std::int64_t cy);
  const Cell* find(std::int64_t cx, std::int64_t cy) const;
  const Cell* findAt(double x, double y) const;
  FusionOutcome fuseObservation(Cell& cell, const HeightCell& obs);
  Submap* submapById(int id);

  Params params_;
  HeightFusionParams fusion_;
  std::unordered_map<std::uint64_t, std::unique_ptr<Chunk>> chunks_;
  std::vector<Submap> submaps_;  // in creation order (re-fusion order)
  int current_ = -1;             // index into submaps_
  std::uint32_t frame_ = 0;
  std::vector<Scratch> scratch_;
  // Cached chunk of the last lookup in integrate (points arrive spatially coherent).
  std::uint64_t last_key_ = 0;
  Chunk* last_chunk_ = nullptr;
  // Bounds of the touched cells in cell indices (inclusive); valid when any_ is true.
  bool any_ = false;
  std::int64_t min_cx_ = 0, max_cx_ = 0, min_cy_ = 0, max_cy_ = 0;
};

}  // namespace hitmap::map
