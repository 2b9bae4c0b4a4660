#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/roadmap/Roadmap.h"

namespace hitmap::topology {

// One submap of HiTMap (DESIGN 5.5): an id, its anchor (the robot's odometry pose T_O_M when the submap was
// started) and the roadmap vertices and edges frozen into it, stored compactly in its own lattice frame.
//
// Storage, 8 bytes a vertex: its lattice bin relative to the submap's origin bin (2 x int16), the offset of its
// cell from the bin's lattice point (two 4-bit fields: vertices snapped off the lattice point by an obstacle, a
// bin's second vertex), one bit per lattice direction for its edges to the primary vertex of the 8 neighbouring
// bins, and 16 bits of frontier flag, primary flag and frames since the submap's first frame when it was last
// seen (14 bits, saturated). A bin's primary vertex is the first one frozen in it; edges the bits cannot say
// (between two non-primary vertices, or across more than one bin) are kept as pairs of 16-bit indices.
// Positions follow from the lattice: p_O (at freezing) = ((k (bin + origin_bin) + offset + 0.5) res), and
// p_M = T_O_M^-1 p_O; the anchor pose T_O_M is the one at creation and never changes, so a correction (which
// moves the anchor's estimate in the pose graph, see Topology) moves every vertex rigidly with it.
//
// Life cycle: created by Topology when the robot has travelled a submap interval; filled (addVertex, addEdge)
// only while it is the current submap; finish() when the next one starts; then frozen: the Topology hands it
// out as std::shared_ptr<const Submap> and nothing changes it again.
class Submap {
 public:
#pragma pack(push, 1)
  struct Vertex {
    std::int16_t bin_i = 0, bin_j = 0;  // relative to origin_bin
    std::uint8_t offset = 0;            // (dx + 8) | (dy + 8) << 4: cell offset from the bin's lattice point
    std::uint8_t lattice_edges = 0;     // bit d: an edge to the primary vertex of the bin at kDirections[d]
    std::uint16_t meta = 0;             // kFrontierBit | kPrimaryBit | frames since first_frame (14 bits)
    int dx() const { return (offset & 15) - 8; }
    int dy() const { return (offset >> 4) - 8; }
  };
#pragma pack(pop)
  static_assert(sizeof(Vertex) == 8, "Submap::Vertex is meant to stay 8 bytes");

  static constexpr std::uint16_t kFrontierBit = 1u << 15;
  static constexpr std::uint16_t kPrimaryBit = 1u << 14;
  static constexpr std::uint16_t kSeenMask = kPrimaryBit - 1;
  static constexpr std::size_t kMaxVertices = 65535;  // explicit edges hold 16-bit indices
  // Bin offsets of the 8 lattice directions, counter-clockwise from east.
  static constexpr int kDirections[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};

  // cells_per_interval k (1 .. 15) and resolution_m: the roadmap lattice; origin_bin: the bin of the anchor.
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
  bool isFrontier(std::uint32_t index) const { return (vertices_[index].meta & kFrontierBit) != 0; }
  std::uint32_t lastSeenFrame(std::uint32_t index) const { return first_frame_ + (vertices_[index].meta & kSeenMask); }
  // Global cell of the vertex in O at freezing time, its position there and in the anchor frame M.
  Vec2i cellAtFreezing(std::uint32_t index) const;
  Vec2 positionAtFreezing(std::uint32_t index) const;
  Vec2 positionInAnchor(std::uint32_t index) const { return T_M_O_ * positionAtFreezing(index); }

  // All edges as pairs of vertex indices (each once): the lattice bits decoded, then the explicit pairs.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges() const;
  std::size_t edgeCount() const;

  // --- while current (called by Topology) ---
  // Returns the vertex's index. A cell frozen into this submap before (the window came back over it while the
  // submap was current) keeps its one vertex: its frontier flag and last-seen frame are updated. Throws
  // hitmap::Error when the vertex lies too far from the origin for the compact form (+-2047 bins), or the
  // submap would hold more than kMaxVertices.
  std::uint32_t addVertex(const roadmap::RoadmapVertex& v);
  void addEdge(std::uint32_t a, std::uint32_t b);  // an edge given twice is stored once (by finish() at the latest)
  // Ends the building phase: drops the index addVertex needs and the explicit edges given twice.
  void finish();

  std::size_t memoryBytes() const;

 private:
  int primaryOf(int bin_i, int bin_j) const;  // -1: no vertex in that bin (building phase only)

  int id_;
  Pose2 T_O_M_, T_M_O_;
  int k_;
  double resolution_m_;
  roadmap::BinKey origin_bin_;
  std::uint32_t first_frame_;
  std::vector<Vertex> vertices_;
  std::vector<std::pair<std::uint16_t, std::uint16_t>> extra_edges_;
  // While current: (cell code, vertex index), sorted by code; a cell code is bin_i, bin_j (12 bits each) and
  // the offset byte, so one bin's cells are adjacent.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> index_;
};

}  // namespace hitmap::topology
