#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/map/WindowGrid.h"

namespace hitmap::frontier {

// One 8-connected group of frontier cells.
struct FrontierCluster {
  int id = 0;                      // position in FrontierResult::clusters (not stable across frames)
  std::uint32_t first = 0;         // its cells: FrontierResult::cluster_cells[first, first + size)
  std::uint32_t size = 0;          // cells
  std::uint32_t target_cell = 0;   // window index of the cluster cell closest to the centroid
  Vec2 centroid_O = Vec2::Zero();  // mean of the cell centres, in O (may lie off the frontier, in unknown space)
  Vec2 target_O = Vec2::Zero();    // centre of target_cell: a reachable free cell to head for
};

// How the wave found its start.
enum class FrontierStart : std::uint8_t {
  RobotCell,    // the robot's cell is free
  NearestFree,  // it is not (inflated obstacle, unknown): the nearest free cell within start_search_radius_m
  None,         // no free cell within that radius: nothing is reachable, no frontiers
};

// The output of FrontierDetector::update(), meant to be kept by the caller and passed in again every frame:
// its buffers are sized on the first call (and when the window size changes), never in steady state.
struct FrontierResult {
  // Per cell, in window order, bits of kReached | kFrontier | kKept.
  static constexpr std::uint8_t kReached = 1;   // reached by the wave (free, connected to the start)
  static constexpr std::uint8_t kFrontier = 2;  // a reached cell 8-adjacent to an Unknown cell
  static constexpr std::uint8_t kKept = 4;      // a frontier cell whose cluster passed min_cluster_cells
  std::vector<std::uint8_t> flags;

  std::vector<FrontierCluster> clusters;     // kept clusters, sorted by their smallest cell index
  std::vector<std::uint32_t> cluster_cells;  // cells of the kept clusters, cluster by cluster, each ascending

  FrontierStart start = FrontierStart::None;
  std::uint32_t start_cell = 0;  // window index where the wave started (when start != None)
  std::size_t reached_count = 0;
  std::size_t frontier_count = 0;  // all frontier cells, in kept clusters or not
  std::size_t kept_count = 0;      // frontier cells in kept clusters (== cluster_cells.size())

  bool isFrontier(std::size_t i) const { return (flags[i] & kFrontier) != 0; }
  bool isKept(std::size_t i) const { return (flags[i] & kKept) != 0; }
  bool isReached(std::size_t i) const { return (flags[i] & kReached) != 0; }
  const std::uint32_t* cellsBegin(const FrontierCluster& c) const { return cluster_cells.data() + c.first; }
  const std::uint32_t* cellsEnd(const FrontierCluster& c) const { return cluster_cells.data() + c.first + c.size; }
  std::size_t memoryBytes() const;
};

// Wave-front frontier detection (WFD, DESIGN 5.4) on window-ordered layers.
//
// A cell is free when it is Traversable and its free-mask entry (map::Inflation) is set. The wave is a BFS
// from the robot's cell through free cells, 4-connected: a step always crosses a shared edge between two
// free cells, so it never cuts the corner between two cells that are not free. When the robot's cell is not
// free (next to an obstacle after inflation, or unseen), the wave starts from the nearest free cell whose
// centre lies within start_search_radius_m of the robot cell's centre (ties: smallest index); none: no wave.
// A reached cell is a frontier cell when one of its 8 neighbours is Unknown (cells beyond the window edge
// count as Unknown only with window_edge_is_frontier). Frontier cells are grouped into 8-connected clusters
// (the whole frontier cell set, so a cluster is an 8-connected component of it); clusters smaller than
// min_cluster_cells are dropped. Output order is deterministic: clusters by their smallest cell index.
//
// The empty map (all Unknown but a free robot cell): the robot cell is the one frontier cell, a cluster of 1,
// dropped at the default min_cluster_cells (3): no clusters. With the robot cell Unknown too: start None.
//
// Life cycle: built once with its Params; update() runs once per frame after Inflation::update() and writes
// a FrontierResult; its own scratch (the wave's queue) is sized like the result's buffers.
class FrontierDetector {
 public:
  struct Params {
    int min_cluster_cells = 3;           // smaller clusters are dropped (noise, single-cell gaps)
    double start_search_radius_m = 0.5;  // how far from the robot cell a free start may be
    // Treat the cells beyond the window edge as Unknown. The window moves with the robot and the sensor sees
    // to about its edge (sim: 5 m camera, 2.5 m half-window), so with false a corridor seen to the edge has no
    // frontier ahead; the authors' Grid2D flags free border cells as frontiers. Off by default: the local
    // layer reports only what it sees, and the layers above (roadmap, submaps) know what lies outside.
    bool window_edge_is_frontier = false;
  };

  // Throws hitmap::Error naming the first invalid parameter.
  explicit FrontierDetector(const Params& params);

  const Params& params() const { return params_; }

  // classes and free in window order (free: map::Inflation::freeMask()); (robot_ix, robot_iy) the robot's
  // cell, inside the window. seen_before (optional, window order): Unknown cells set there were known once and
  // forgotten by the rolling window (map::SeenMask); they make no frontier. Throws hitmap::Error on size
  // mismatches, a bad grid or a robot outside the window.
  void update(const map::WindowGrid& grid, const std::vector<map::CellClass>& classes,
              const std::vector<std::uint8_t>& free, int robot_ix, int robot_iy, FrontierResult& out,
              const std::vector<std::uint8_t>* seen_before = nullptr);

  std::size_t memoryBytes() const;

 private:
  // The wave's start per Params (RobotCell / NearestFree / None) and its cell.
  FrontierStart findStart(const map::WindowGrid& grid, const std::uint8_t* cls, const std::uint8_t* free, int robot_ix,
                          int robot_iy, std::uint32_t& start_cell) const;

  Params params_;
  std::vector<std::uint8_t> unknown_;  // 1: an Unknown cell that makes a frontier
  std::vector<std::uint32_t> queue_;  // BFS queue of the wave, then of the clustering
};

}  // namespace hitmap::frontier
