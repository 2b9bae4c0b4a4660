#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_set>
#include <utility>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/roadmap/Roadmap.h"

namespace hitmap::topology {

// One submap of HiTMap (DESIGN 5.5): an id, its anchor (the robot's odometry pose T_O_M when the submap was
// started) and the roadmap vertices and edges frozen into it, stored compactly in its own lattice frame.
//
// Storage: a vertex is its lattice bin relative to the submap's origin bin, the offset of its cell from the
// bin's lattice point (vertices snapped off the lattice point by an obstacle, or a bin's second vertex),
// flags, one bit per lattice direction for its edges to lattice-point vertices of the 8 neighbouring bins, and
// how many frames after the submap's first frame it was last seen: 10 bytes. Edges the bits cannot say
// (from or to an off-lattice-point vertex) are kept as index pairs. Positions follow from the lattice:
// p_O (at freezing) = ((k (bin + origin_bin) + offset + 0.5) res), and p_M = T_O_M^-1 p_O; the anchor pose
// T_O_M is the one at creation and never changes, so a correction (which moves the anchor's estimate in the
// pose graph, see Topology) moves every vertex rigidly with it.
//
// Life cycle: created by Topology when the robot has travelled a submap interval; filled (addVertex,
// addEdge) only while it is the current submap; then frozen: the Topology hands it out as
// std::shared_ptr<const Submap> and nothing changes it again.
class Submap {
 public:
#pragma pack(push, 1)
  struct Vertex {
    std::int16_t bin_i = 0, bin_j = 0;  // relative to origin_bin
    std::int8_t dx = 0, dy = 0;         // cell offset from the bin's lattice point
    std::uint8_t flags = 0;             // kFrontier | kPrimary
    std::uint8_t lattice_edges = 0;     // bit d: an edge to the lattice-point vertex of the bin at kDirections[d]
    std::uint16_t seen_after = 0;       // last_seen_frame - first_frame (saturated)
  };
#pragma pack(pop)
  static_assert(sizeof(Vertex) == 10, "Submap::Vertex is meant to stay 10 bytes");

  static constexpr std::uint8_t kFrontier = 1;
  // The first vertex frozen on its bin's lattice point (a revisit inside one submap may freeze a second one
  // there): only edges between primary vertices are stored as bits.
  static constexpr std::uint8_t kPrimary = 2;
  // Bin offsets of the 8 lattice directions, counter-clockwise from east.
  static constexpr int kDirections[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};

  // cells_per_interval k and resolution_m: the roadmap lattice; origin_bin: the bin of the anchor's position.
  Submap(int id, const Pose2& T_O_M, int cells_per_interval, double resolution_m, roadmap::BinKey origin_bin,
         std::uint32_t first_frame);

  int id() const { return id_; }
  const Pose2& anchorOdometry() const { return T_O_M_; }  // T_O_M at creation
  std::uint32_t firstFrame() const { return first_frame_; }
  int cellsPerInterval() const { return k_; }
  double resolution() const { return resolution_m_; }
  roadmap::BinKey originBin() const { return origin_bin_; }

  std::size_t vertexCount() const { return vertices_.size(); }
  const std::vector<Vertex>& vertices() const { return vertices_; }
  bool isFrontier(std::uint32_t index) const { return (vertices_[index].flags & kFrontier) != 0; }
  std::uint32_t lastSeenFrame(std::uint32_t index) const { return first_frame_ + vertices_[index].seen_after; }
  // Global cell of the vertex in O at freezing time, its position there and in the anchor frame M.
  Vec2i cellAtFreezing(std::uint32_t index) const;
  Vec2 positionAtFreezing(std::uint32_t index) const;
  Vec2 positionInAnchor(std::uint32_t index) const { return T_M_O_ * positionAtFreezing(index); }

  // All edges as pairs of vertex indices (each once): the lattice bits decoded, then the explicit pairs.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges() const;
  std::size_t edgeCount() const { return edge_count_; }

  // --- while current (called by Topology) ---
  // Throws hitmap::Error when the vertex lies too far from the origin for the compact form (32767 bins).
  std::uint32_t addVertex(const roadmap::RoadmapVertex& v);
  void addEdge(std::uint32_t a, std::uint32_t b);
  // Ends the building phase: drops the index addVertex needs (called when the next submap starts).
  void finish();

  std::size_t memoryBytes() const;

 private:
  int id_;
  Pose2 T_O_M_, T_M_O_;
  int k_;
  double resolution_m_;
  roadmap::BinKey origin_bin_;
  std::uint32_t first_frame_;
  std::vector<Vertex> vertices_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> extra_edges_;
  std::size_t edge_count_ = 0;
  std::unordered_set<std::uint64_t> primary_bins_;  // while current: bins that have a primary vertex
};

}  // namespace hitmap::topology
