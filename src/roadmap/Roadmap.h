#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/frontier/FrontierDetector.h"
#include "hitmap/map/OccupancyGrid.h"

namespace hitmap::roadmap {

// A bin of the lattice: global lattice indices in the odometry frame O (DESIGN 5.5).
struct BinKey {
  std::int32_t i = 0, j = 0;
  bool operator==(const BinKey& o) const { return i == o.i && j == o.j; }
  bool operator!=(const BinKey& o) const { return !(*this == o); }
};

// The lattice bin, on one axis, that holds global cell index `cell` for k cells per interval: floor((cell + k / 2)
// / k) (see Roadmap's class comment).
inline std::int32_t binOfCell(std::int64_t cell, int k) {
  const std::int64_t a = cell + k / 2;
  return static_cast<std::int32_t>(a >= 0 ? a / k : -((-a + k - 1) / k));
}

// One live roadmap vertex. uid is unique over the run (never reused), so the layers above can refer to a
// live vertex across frames; it stays the same for as long as the vertex keeps its cell.
struct RoadmapVertex {
  std::uint32_t uid = 0;
  BinKey bin;
  Vec2i cell = Vec2i::Zero();  // global cell index in O: floor(p / resolution)
  Vec2 position_O = Vec2::Zero();  // the cell's centre
  bool frontier = false;           // a kept frontier cell of its bin is closer to it than to the bin's other vertices
  std::uint32_t created_frame = 0;
  std::uint32_t last_seen_frame = 0;
  std::int32_t submap_id = -1;     // the submap current when it was created (set by the owner, see update())
};

struct RoadmapEdge {
  std::uint32_t a = 0, b = 0;  // vertex uids, a < b
  float length_m = 0.0f;
};

// Why a segment is accepted: the roadmap's edges go through this, so that another collision model (FCL, a
// footprint) takes one class. The default walks the grid (map::segmentIsFree on the strict free mask).
class EdgeValidator {
 public:
  virtual ~EdgeValidator() = default;
  virtual bool isValid(const map::OccupancyGrid& map, const Vec2& a_O, const Vec2& b_O) const = 0;
};

class GridEdgeValidator : public EdgeValidator {
 public:
  bool isValid(const map::OccupancyGrid& map, const Vec2& a_O, const Vec2& b_O) const override;
};

// What one update() did. leaving_* describe the bins that left the window this frame, with their vertices
// and edges as they were at the end of the previous frame: what the owner freezes into the current submap.
struct RoadmapUpdate {
  std::vector<RoadmapVertex> leaving_vertices;
  std::vector<RoadmapEdge> leaving_edges;  // edges with at least one leaving endpoint (the other may stay live)
  std::vector<std::uint32_t> removed_uids; // vertices gone while in the window (their cell changed)
  std::size_t dirty_bins = 0;              // bins whose vertices were placed again
  std::size_t checked_edges = 0;           // segments validated this frame
  std::size_t live_vertices = 0, live_edges = 0;
};

// The sparse local roadmap of HiTMap (DESIGN 5.5): a uniform lattice over the local window.
//
// Lattice: sample_interval_m must be a whole number k of cells. Bin (i, j) holds the cells whose global
// indices run from (k i - h, k j - h) to (k i - h + k - 1, k j - h + k - 1), h = k / 2, so its lattice
// point, global cell (k i, k j), is the bin's centre cell (k odd) or the cell just above and right of its
// centre (k even). A bin is live while all its cells are in the window.
//
// Standing room: the free cells (map::OccupancyGrid::free); when update() gets the frame's FrontierResult and
// reachable_only is set, only those its wave reached from the robot. A free island the robot cannot reach in
// the window is left out: the floor seen over a low wall, or a wall's top - a wall higher than the height
// band reads as a flat plateau, and with unknown cells around it (the floor beside it out of view) nothing
// marks its edge - so no vertex stands where the robot could never stand.
//
// Vertices: in each live bin, the standing cells are split into the bin's own
// 4-connected components (cells joined through the bin); each component gets the vertex of the lattice point
// when the lattice point belongs to it, else the component cell nearest to the lattice point; then, while
// some cell of the component lies farther than half a lattice diagonal (k res sqrt(2) / 2) from every vertex
// of the component, the one of those nearest to the lattice point becomes a vertex too. So every standing cell
// lies within half a lattice diagonal of a vertex it is connected to inside its bin - the coverage guarantee - and
// a bin on open floor has exactly one vertex, on its lattice point. Ties: smallest (y, x) cell offset.
//
// Edges: between vertices of 8-adjacent live bins, when the EdgeValidator accepts the segment.
//
// Incremental: a bin is placed again only when one of its cells changed its standing value since the previous
// frame, or it just became live; a vertex that keeps its cell keeps its uid and its edges. An edge is
// checked again only when a bin its segment may touch (the two bins and, for a diagonal, the two others of
// the 2 x 2 block) was placed again. Frontier flags and last_seen_frame are refreshed for every live vertex
// each frame (cheap: one pass over the kept frontier cells).
//
// Life cycle: built once with Params; update() once per frame after the local map's layers; reset() forgets
// everything (a new run). Memory grows to the window's bin count on the first frames, then stays put.
class Roadmap {
 public:
  struct Params {
    double sample_interval_m = 0.3;  // lattice spacing (paper: sim 0.3, real 0.8); a whole number of cells
    // With a frontier result, vertices stand only on free cells its wave reached from the robot (see above).
    bool reachable_only = true;
  };

  explicit Roadmap(const Params& params);  // throws hitmap::Error for a non-positive interval
  Roadmap(const Params& params, const EdgeValidator& validator);  // the validator must outlive the roadmap

  const Params& params() const { return params_; }

  // map: this frame's occupancy (window geometry included); frontiers: this frame's FrontierResult on the same
  // window (kept clusters flag vertices), or nullptr; submap_id: stamped on vertices created this frame.
  // Throws hitmap::Error when the interval is not a whole number of the map's cells, or the resolution
  // changed since the last frame.
  const RoadmapUpdate& update(const map::OccupancyGrid& map, const frontier::FrontierResult* frontiers,
                              std::uint32_t frame, std::int32_t submap_id);

  void reset();

  // Live vertices and edges, in no particular order (use uids).
  std::vector<RoadmapVertex> vertices() const;
  std::vector<RoadmapEdge> edges() const;
  const RoadmapVertex* findVertex(std::uint32_t uid) const;
  // Live vertex uids adjacent to uid (empty when unknown).
  std::vector<std::uint32_t> neighbours(std::uint32_t uid) const;
  // Live vertices within radius_m of p_O (appended to uids, nearest first; ties by uid).
  void verticesNear(const Vec2& p_O, double radius_m, std::vector<std::uint32_t>& uids) const;
  // Live vertices connected to uid through live edges (uid included; empty when unknown).
  std::vector<std::uint32_t> component(std::uint32_t uid) const;
  std::size_t vertexCount() const { return vertex_count_; }
  std::size_t edgeCount() const { return edge_count_; }
  int cellsPerInterval() const { return k_; }
  const RoadmapUpdate& lastUpdate() const { return update_; }

  std::size_t memoryBytes() const;

 private:
  struct Vertex {
    RoadmapVertex v;                   // v.uid == 0: a free pool slot
    std::vector<std::uint32_t> edges;  // indices into edges_
  };
  struct Edge {
    RoadmapEdge e;
    std::uint32_t ia = 0, ib = 0;  // pool indices of e.a and e.b
    bool alive = false;
  };
  struct Bin {
    BinKey key;
    bool live = false;
    std::vector<std::uint32_t> vertices;  // indices into vertices_
  };

  Bin& binAt(const BinKey& key);
  const Bin* findBin(const BinKey& key) const;
  void placeBin(Bin& bin, const map::OccupancyGrid& map, std::uint32_t frame, std::int32_t submap_id);
  void connect(const Bin& a, const Bin& b, const map::OccupancyGrid& map);
  void disconnect(const Bin& a, const Bin& b);
  std::uint32_t addVertex(const RoadmapVertex& v);
  void removeVertex(std::uint32_t index);
  void removeEdge(std::uint32_t index);
  void addEdge(std::uint32_t ia, std::uint32_t ib);
  void refreshFlags(const map::OccupancyGrid& map, const frontier::FrontierResult* frontiers, std::uint32_t frame);
  void resizeBins(int bins_per_side);

  Params params_;
  GridEdgeValidator grid_validator_;
  const EdgeValidator* validator_;
  int k_ = 0;
  double resolution_m_ = 0.0;
  std::uint32_t next_uid_ = 1;
  std::size_t vertex_count_ = 0, edge_count_ = 0;

  // Bins in a ring indexed by floorMod(key, side): a bin's slot never changes while it is live.
  int bin_side_ = 0;
  std::vector<Bin> bins_;
  std::vector<BinKey> live_keys_;  // the live bins of the last frame
  std::vector<BinKey> next_live_;  // scratch: this frame's
  std::vector<std::uint8_t> dirty_;  // per ring slot

  std::vector<Vertex> vertices_;  // pool; alive when v.uid != 0
  std::vector<std::uint32_t> free_vertices_;
  std::vector<Edge> edges_;  // pool
  std::vector<std::uint32_t> free_edges_;
  std::unordered_map<std::uint32_t, std::uint32_t> uid_index_;  // live uid -> vertex pool index

  std::vector<std::uint8_t> standing_;  // this frame's standing room, window order
  // The last frame's window origin (global cell) and standing mask, to find the cells that changed.
  Vec2i origin_ = Vec2i::Zero();
  int prev_size_ = 0;
  std::vector<std::uint8_t> prev_free_;

  RoadmapUpdate update_;
  // Scratch of placeBin.
  std::vector<std::int32_t> bin_label_;
  std::vector<std::int32_t> bin_queue_;
};

}  // namespace hitmap::roadmap
