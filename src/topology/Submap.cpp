#include "hitmap/topology/Submap.h"

#include <limits>
#include <unordered_map>

#include "hitmap/common/Error.h"

namespace hitmap::topology {

namespace {

std::uint64_t binCode(int i, int j) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) | static_cast<std::uint32_t>(j);
}

}  // namespace

Submap::Submap(int id, const Pose2& T_O_M, int cells_per_interval, double resolution_m, roadmap::BinKey origin_bin,
               std::uint32_t first_frame)
    : id_(id),
      T_O_M_(T_O_M),
      T_M_O_(T_O_M.inverse()),
      k_(cells_per_interval),
      resolution_m_(resolution_m),
      origin_bin_(origin_bin),
      first_frame_(first_frame) {
  if (k_ < 1 || !(resolution_m_ > 0.0))
    throw Error("Submap " + std::to_string(id) + ": the lattice needs cells_per_interval >= 1 and resolution > 0");
}

Vec2i Submap::cellAtFreezing(std::uint32_t index) const {
  const Vertex& v = vertices_[index];
  return Vec2i(k_ * (v.bin_i + origin_bin_.i) + v.dx, k_ * (v.bin_j + origin_bin_.j) + v.dy);
}

Vec2 Submap::positionAtFreezing(std::uint32_t index) const {
  const Vec2i c = cellAtFreezing(index);
  return Vec2((c.x() + 0.5) * resolution_m_, (c.y() + 0.5) * resolution_m_);
}

std::uint32_t Submap::addVertex(const roadmap::RoadmapVertex& rv) {
  const std::int64_t bi = static_cast<std::int64_t>(rv.bin.i) - origin_bin_.i;
  const std::int64_t bj = static_cast<std::int64_t>(rv.bin.j) - origin_bin_.j;
  const std::int64_t dx = static_cast<std::int64_t>(rv.cell.x()) - static_cast<std::int64_t>(k_) * rv.bin.i;
  const std::int64_t dy = static_cast<std::int64_t>(rv.cell.y()) - static_cast<std::int64_t>(k_) * rv.bin.j;
  constexpr std::int64_t kMax = std::numeric_limits<std::int16_t>::max();
  if (bi < -kMax || bi > kMax || bj < -kMax || bj > kMax || dx < -127 || dx > 127 || dy < -127 || dy > 127)
    throw Error("Submap " + std::to_string(id_) + ": vertex at bin (" + std::to_string(rv.bin.i) + ", " +
                std::to_string(rv.bin.j) + ") is too far from the submap's origin bin for its compact form");
  Vertex v;
  v.bin_i = static_cast<std::int16_t>(bi);
  v.bin_j = static_cast<std::int16_t>(bj);
  v.dx = static_cast<std::int8_t>(dx);
  v.dy = static_cast<std::int8_t>(dy);
  v.flags = rv.frontier ? kFrontier : 0;
  if (dx == 0 && dy == 0 && primary_bins_.insert(binCode(v.bin_i, v.bin_j)).second) v.flags |= kPrimary;
  const std::uint32_t after = rv.last_seen_frame >= first_frame_ ? rv.last_seen_frame - first_frame_ : 0;
  v.seen_after = static_cast<std::uint16_t>(std::min<std::uint32_t>(after, 65535));
  vertices_.push_back(v);
  return static_cast<std::uint32_t>(vertices_.size() - 1);
}

void Submap::addEdge(std::uint32_t a, std::uint32_t b) {
  if (a >= vertices_.size() || b >= vertices_.size() || a == b)
    throw Error("Submap " + std::to_string(id_) + ": edge (" + std::to_string(a) + ", " + std::to_string(b) +
                ") names no pair of its vertices");
  Vertex& va = vertices_[a];
  const Vertex& vb = vertices_[b];
  if ((va.flags & kPrimary) && (vb.flags & kPrimary)) {
    for (int d = 0; d < 8; ++d)
      if (vb.bin_i - va.bin_i == kDirections[d][0] && vb.bin_j - va.bin_j == kDirections[d][1]) {
        if ((va.lattice_edges & (1u << d)) == 0) {
          va.lattice_edges = static_cast<std::uint8_t>(va.lattice_edges | (1u << d));
          ++edge_count_;
        }
        return;
      }
  }
  extra_edges_.emplace_back(a, b);
  ++edge_count_;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> Submap::edges() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  out.reserve(edge_count_);
  // Primary vertices by bin: one per bin at most.
  std::unordered_map<std::uint64_t, std::uint32_t> at;
  at.reserve(vertices_.size());
  for (std::uint32_t n = 0; n < vertices_.size(); ++n)
    if (vertices_[n].flags & kPrimary) at.emplace(binCode(vertices_[n].bin_i, vertices_[n].bin_j), n);
  for (std::uint32_t n = 0; n < vertices_.size(); ++n) {
    const Vertex& v = vertices_[n];
    for (int d = 0; d < 8; ++d) {
      if ((v.lattice_edges & (1u << d)) == 0) continue;
      auto it = at.find(binCode(v.bin_i + kDirections[d][0], v.bin_j + kDirections[d][1]));
      if (it != at.end()) out.emplace_back(n, it->second);
    }
  }
  out.insert(out.end(), extra_edges_.begin(), extra_edges_.end());
  return out;
}

void Submap::finish() {
  primary_bins_ = std::unordered_set<std::uint64_t>();
  vertices_.shrink_to_fit();
  extra_edges_.shrink_to_fit();
}

std::size_t Submap::memoryBytes() const {
  return sizeof(*this) + primary_bins_.size() * (sizeof(std::uint64_t) + 2 * sizeof(void*)) +
         primary_bins_.bucket_count() * sizeof(void*) + vertices_.capacity() * sizeof(Vertex) +
         extra_edges_.capacity() * sizeof(std::pair<std::uint32_t, std::uint32_t>);
}

}  // namespace hitmap::topology
