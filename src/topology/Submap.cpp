#include "hitmap/topology/Submap.h"

#include <algorithm>
#include <unordered_map>

#include "hitmap/common/Error.h"

namespace hitmap::topology {

namespace {

constexpr int kMaxBin = 2047;  // 12 bits in the cell code

std::uint32_t cellCode(int bin_i, int bin_j, std::uint8_t offset) {
  return (static_cast<std::uint32_t>(bin_i + kMaxBin + 1) << 20) | (static_cast<std::uint32_t>(bin_j + kMaxBin + 1) << 8) |
         offset;
}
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
  if (k_ < 1 || k_ > 15 || !(resolution_m_ > 0.0))
    throw Error("Submap " + std::to_string(id) +
                ": the lattice needs 1 <= cells_per_interval <= 15 (4-bit cell offsets) and resolution > 0, got " +
                std::to_string(k_));
}

Vec2i Submap::cellAtFreezing(std::uint32_t index) const {
  const Vertex& v = vertices_[index];
  return Vec2i(k_ * (v.bin_i + origin_bin_.i) + v.dx(), k_ * (v.bin_j + origin_bin_.j) + v.dy());
}

Vec2 Submap::positionAtFreezing(std::uint32_t index) const {
  const Vec2i c = cellAtFreezing(index);
  return Vec2((c.x() + 0.5) * resolution_m_, (c.y() + 0.5) * resolution_m_);
}

int Submap::primaryOf(int bin_i, int bin_j) const {
  // A bin's cells are adjacent in the sorted index; its primary vertex is the one with the primary flag.
  auto it = std::lower_bound(index_.begin(), index_.end(), std::make_pair(cellCode(bin_i, bin_j, 0), 0u));
  for (; it != index_.end() && (it->first >> 8) == (cellCode(bin_i, bin_j, 0) >> 8); ++it)
    if (vertices_[it->second].meta & kPrimaryBit) return static_cast<int>(it->second);
  return -1;
}

std::uint32_t Submap::addVertex(const roadmap::RoadmapVertex& rv) {
  const std::int64_t bi = static_cast<std::int64_t>(rv.bin.i) - origin_bin_.i;
  const std::int64_t bj = static_cast<std::int64_t>(rv.bin.j) - origin_bin_.j;
  const std::int64_t dx = static_cast<std::int64_t>(rv.cell.x()) - static_cast<std::int64_t>(k_) * rv.bin.i;
  const std::int64_t dy = static_cast<std::int64_t>(rv.cell.y()) - static_cast<std::int64_t>(k_) * rv.bin.j;
  if (bi < -kMaxBin || bi > kMaxBin || bj < -kMaxBin || bj > kMaxBin || dx < -8 || dx > 7 || dy < -8 || dy > 7)
    throw Error("Submap " + std::to_string(id_) + ": vertex at bin (" + std::to_string(rv.bin.i) + ", " +
                std::to_string(rv.bin.j) + ") is too far from the submap's origin bin for its compact form");
  Vertex v;
  v.bin_i = static_cast<std::int16_t>(bi);
  v.bin_j = static_cast<std::int16_t>(bj);
  v.offset = static_cast<std::uint8_t>((dx + 8) | ((dy + 8) << 4));
  const std::uint32_t after = rv.last_seen_frame >= first_frame_ ? rv.last_seen_frame - first_frame_ : 0;
  v.meta = static_cast<std::uint16_t>(std::min<std::uint32_t>(after, kSeenMask) | (rv.frontier ? kFrontierBit : 0));

  const std::uint32_t code = cellCode(v.bin_i, v.bin_j, v.offset);
  auto it = std::lower_bound(index_.begin(), index_.end(), std::make_pair(code, 0u));
  if (it != index_.end() && it->first == code) {  // frozen here before: the latest view of it wins
    Vertex& old = vertices_[it->second];
    const std::uint16_t seen = std::max<std::uint16_t>(old.meta & kSeenMask, v.meta & kSeenMask);
    old.meta = static_cast<std::uint16_t>((old.meta & kPrimaryBit) | (v.meta & kFrontierBit) | seen);
    return it->second;
  }
  if (vertices_.size() >= kMaxVertices)
    throw Error("Submap " + std::to_string(id_) + " would hold more than " + std::to_string(kMaxVertices) +
                " vertices; lower submap_interval_m or raise the roadmap's sample_interval_m");
  if (primaryOf(v.bin_i, v.bin_j) < 0) v.meta |= kPrimaryBit;
  const auto index = static_cast<std::uint32_t>(vertices_.size());
  vertices_.push_back(v);
  index_.insert(it, {code, index});
  return index;
}

void Submap::addEdge(std::uint32_t a, std::uint32_t b) {
  if (a >= vertices_.size() || b >= vertices_.size() || a == b)
    throw Error("Submap " + std::to_string(id_) + ": edge (" + std::to_string(a) + ", " + std::to_string(b) +
                ") names no pair of its vertices");
  if (a > b) std::swap(a, b);  // one canonical form per pair
  // As a bit on one end pointing at the other, when the other is its bin's primary and the bins are adjacent.
  auto bitFor = [&](std::uint32_t from, std::uint32_t to) {
    const Vertex& f = vertices_[from];
    const Vertex& t = vertices_[to];
    if ((t.meta & kPrimaryBit) == 0) return -1;
    for (int d = 0; d < 8; ++d)
      if (t.bin_i - f.bin_i == kDirections[d][0] && t.bin_j - f.bin_j == kDirections[d][1]) return d;
    return -1;
  };
  int d = bitFor(a, b);
  std::uint32_t owner = a;
  if (d < 0) {
    d = bitFor(b, a);
    owner = b;
  }
  if (d >= 0) {
    vertices_[owner].lattice_edges = static_cast<std::uint8_t>(vertices_[owner].lattice_edges | (1u << d));
    return;
  }
  extra_edges_.emplace_back(static_cast<std::uint16_t>(a), static_cast<std::uint16_t>(b));
}

void Submap::finish() {
  std::sort(extra_edges_.begin(), extra_edges_.end());
  extra_edges_.erase(std::unique(extra_edges_.begin(), extra_edges_.end()), extra_edges_.end());
  extra_edges_.shrink_to_fit();
  vertices_.shrink_to_fit();
  std::vector<std::pair<std::uint32_t, std::uint32_t>>().swap(index_);  // (= {} would keep the capacity)
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> Submap::edges() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  // Primary vertices by bin: one per bin.
  std::unordered_map<std::uint64_t, std::uint32_t> primary;
  primary.reserve(vertices_.size());
  for (std::uint32_t n = 0; n < vertices_.size(); ++n)
    if (vertices_[n].meta & kPrimaryBit) primary.emplace(binCode(vertices_[n].bin_i, vertices_[n].bin_j), n);
  for (std::uint32_t n = 0; n < vertices_.size(); ++n) {
    const Vertex& v = vertices_[n];
    for (int d = 0; d < 8; ++d) {
      if ((v.lattice_edges & (1u << d)) == 0) continue;
      auto it = primary.find(binCode(v.bin_i + kDirections[d][0], v.bin_j + kDirections[d][1]));
      if (it != primary.end()) out.emplace_back(n, it->second);
    }
  }
  // While building, an explicit pair may have been given twice: report it once.
  std::vector<std::pair<std::uint16_t, std::uint16_t>> extra = extra_edges_;
  std::sort(extra.begin(), extra.end());
  extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
  for (const auto& [a, b] : extra) out.emplace_back(a, b);
  return out;
}

std::size_t Submap::edgeCount() const {
  std::size_t n = 0;
  for (const Vertex& v : vertices_) n += static_cast<std::size_t>(__builtin_popcount(v.lattice_edges));
  std::vector<std::pair<std::uint16_t, std::uint16_t>> extra = extra_edges_;
  std::sort(extra.begin(), extra.end());
  return n + static_cast<std::size_t>(std::unique(extra.begin(), extra.end()) - extra.begin());
}

std::size_t Submap::memoryBytes() const {
  return sizeof(*this) + vertices_.capacity() * sizeof(Vertex) +
         extra_edges_.capacity() * sizeof(std::pair<std::uint16_t, std::uint16_t>) +
         index_.capacity() * sizeof(std::pair<std::uint32_t, std::uint32_t>);
}

}  // namespace hitmap::topology
