#include "hitmap/roadmap/Roadmap.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "hitmap/common/Error.h"

namespace hitmap::roadmap {

namespace {

std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}
int floorModInt(std::int64_t a, int n) {
  const std::int64_t r = a % n;
  return static_cast<int>(r < 0 ? r + n : r);
}
}  // namespace

bool GridEdgeValidator::isValid(const map::OccupancyGrid& map, const Vec2& a_O, const Vec2& b_O) const {
  return map::segmentIsFree(map, a_O, b_O, false);
}

namespace {
const Roadmap::Params& validated(const Roadmap::Params& params) {
  if (!std::isfinite(params.sample_interval_m) || params.sample_interval_m <= 0.0)
    throw Error("Roadmap: sample_interval_m must be finite and > 0, got " + formatNumber(params.sample_interval_m));
  return params;
}
}  // namespace

Roadmap::Roadmap(const Params& params) : params_(validated(params)), validator_(&grid_validator_) {}

Roadmap::Roadmap(const Params& params, const EdgeValidator& validator)
    : params_(validated(params)), validator_(&validator) {}

void Roadmap::reset() {
  bins_.clear();
  live_keys_.clear();
  next_live_.clear();
  dirty_.clear();
  vertices_.clear();
  free_vertices_.clear();
  edges_.clear();
  free_edges_.clear();
  uid_index_.clear();
  prev_free_.clear();
  prev_size_ = 0;
  bin_side_ = 0;
  k_ = 0;
  resolution_m_ = 0.0;
  vertex_count_ = edge_count_ = 0;
  update_ = RoadmapUpdate();
}

void Roadmap::resizeBins(int bins_per_side) {
  bin_side_ = bins_per_side;
  bins_.assign(static_cast<std::size_t>(bin_side_) * bin_side_, Bin());
  dirty_.assign(bins_.size(), 0);
}

Roadmap::Bin& Roadmap::binAt(const BinKey& key) {
  return bins_[static_cast<std::size_t>(floorModInt(key.j, bin_side_)) * bin_side_ + floorModInt(key.i, bin_side_)];
}

const Roadmap::Bin* Roadmap::findBin(const BinKey& key) const {
  if (bin_side_ == 0) return nullptr;
  const Bin& b =
      bins_[static_cast<std::size_t>(floorModInt(key.j, bin_side_)) * bin_side_ + floorModInt(key.i, bin_side_)];
  return b.live && b.key == key ? &b : nullptr;
}

std::uint32_t Roadmap::addVertex(const RoadmapVertex& v) {
  std::uint32_t index;
  if (!free_vertices_.empty()) {
    index = free_vertices_.back();
    free_vertices_.pop_back();
  } else {
    index = static_cast<std::uint32_t>(vertices_.size());
    vertices_.emplace_back();
  }
  vertices_[index].v = v;
  vertices_[index].edges.clear();
  uid_index_[v.uid] = index;
  ++vertex_count_;
  return index;
}

void Roadmap::removeVertex(std::uint32_t index) {
  Vertex& vx = vertices_[index];
  while (!vx.edges.empty()) removeEdge(vx.edges.back());
  uid_index_.erase(vx.v.uid);
  vx.v.uid = 0;
  free_vertices_.push_back(index);
  --vertex_count_;
}

void Roadmap::addEdge(std::uint32_t ia, std::uint32_t ib) {
  std::uint32_t index;
  if (!free_edges_.empty()) {
    index = free_edges_.back();
    free_edges_.pop_back();
  } else {
    index = static_cast<std::uint32_t>(edges_.size());
    edges_.emplace_back();
  }
  const RoadmapVertex& a = vertices_[ia].v;
  const RoadmapVertex& b = vertices_[ib].v;
  Edge& e = edges_[index];
  if (a.uid > b.uid) std::swap(ia, ib);
  e.ia = ia;
  e.ib = ib;
  e.e.a = vertices_[ia].v.uid;
  e.e.b = vertices_[ib].v.uid;
  e.e.length_m = static_cast<float>((a.position_O - b.position_O).norm());
  e.alive = true;
  vertices_[ia].edges.push_back(index);
  vertices_[ib].edges.push_back(index);
  ++edge_count_;
}

void Roadmap::removeEdge(std::uint32_t index) {
  Edge& e = edges_[index];
  for (std::uint32_t end : {e.ia, e.ib}) {
    auto& list = vertices_[end].edges;
    list.erase(std::find(list.begin(), list.end(), index));
  }
  e.alive = false;
  free_edges_.push_back(index);
  --edge_count_;
}

void Roadmap::connect(const Bin& a, const Bin& b, const map::OccupancyGrid& map) {
  for (std::uint32_t ia : a.vertices)
    for (std::uint32_t ib : b.vertices) {
      ++update_.checked_edges;
      if (validator_->isValid(map, vertices_[ia].v.position_O, vertices_[ib].v.position_O)) addEdge(ia, ib);
    }
}

void Roadmap::disconnect(const Bin& a, const Bin& b) {
  for (std::uint32_t ia : a.vertices) {
    auto& list = vertices_[ia].edges;
    for (std::size_t n = list.size(); n-- > 0;) {
      const Edge& e = edges_[list[n]];
      const std::uint32_t other = e.ia == ia ? e.ib : e.ia;
      if (vertices_[other].v.bin == b.key) removeEdge(list[n]);
    }
  }
}

void Roadmap::placeBin(Bin& bin, const map::OccupancyGrid& map, std::uint32_t frame, std::int32_t submap_id) {
  const int k = k_, h = k_ / 2;
  const double res = resolution_m_;
  // Global cell of the bin's (0, 0) cell, and its window cell.
  const std::int64_t gx0 = static_cast<std::int64_t>(k) * bin.key.i - h;
  const std::int64_t gy0 = static_cast<std::int64_t>(k) * bin.key.j - h;
  const int wx0 = static_cast<int>(gx0 - origin_.x()), wy0 = static_cast<int>(gy0 - origin_.y());
  auto isFree = [&](int a, int b) { return standing_[map.grid.index(wx0 + a, wy0 + b)] != 0; };

  // The bin's own 4-connected components of free cells, labelled in (y, x) order.
  bin_label_.assign(static_cast<std::size_t>(k) * k, -1);
  int labels = 0;
  for (int b = 0; b < k; ++b)
    for (int a = 0; a < k; ++a) {
      if (bin_label_[b * k + a] >= 0 || !isFree(a, b)) continue;
      bin_queue_.clear();
      bin_queue_.push_back(b * k + a);
      bin_label_[b * k + a] = labels;
      for (std::size_t q = 0; q < bin_queue_.size(); ++q) {
        const int c = bin_queue_[q], ca = c % k, cb = c / k;
        const int na[4] = {ca - 1, ca + 1, ca, ca}, nb[4] = {cb, cb, cb - 1, cb + 1};
        for (int d = 0; d < 4; ++d) {
          if (na[d] < 0 || nb[d] < 0 || na[d] >= k || nb[d] >= k) continue;
          const int nc = nb[d] * k + na[d];
          if (bin_label_[nc] >= 0 || !isFree(na[d], nb[d])) continue;
          bin_label_[nc] = labels;
          bin_queue_.push_back(nc);
        }
      }
      ++labels;
    }

  // The wanted vertex cells (as bin offsets b * k + a): per component, the lattice point or the cell nearest
  // to it, then the nearest uncovered cell until every cell is within half a lattice diagonal of one.
  const double cover_d2 = 0.5 * k * k + 1e-9;  // (k sqrt(2) / 2)^2 in cells^2
  auto d2 = [&](int c1, int c2) {
    const int dx = c1 % k - c2 % k, dy = c1 / k - c2 / k;
    return dx * dx + dy * dy;
  };
  const int lattice = h * k + h;
  std::vector<int>& wanted = bin_queue_;  // reused: the BFS is done
  wanted.clear();
  for (int label = 0; label < labels; ++label) {
    const std::size_t first = wanted.size();
    for (;;) {
      int best = -1, best_d2 = 0;
      for (int c = 0; c < k * k; ++c) {
        if (bin_label_[c] != label) continue;
        bool covered = false;
        for (std::size_t w = first; w < wanted.size() && !covered; ++w) covered = d2(c, wanted[w]) <= cover_d2;
        if (covered) continue;
        const int dc = d2(c, lattice);
        if (best < 0 || dc < best_d2) {  // scanning in (y, x) order keeps the smallest on ties
          best = c;
          best_d2 = dc;
        }
      }
      if (best < 0) break;
      wanted.push_back(best);
    }
  }

  // Keep the vertices that keep their cell (uid and edges stay), drop the others, add the new ones.
  auto cellOf = [&](int c) { return Vec2i(static_cast<int>(gx0 + c % k), static_cast<int>(gy0 + c / k)); };
  for (std::size_t n = bin.vertices.size(); n-- > 0;) {
    const std::uint32_t index = bin.vertices[n];
    const Vec2i cell = vertices_[index].v.cell;
    const int c = (cell.y() - static_cast<int>(gy0)) * k + (cell.x() - static_cast<int>(gx0));
    auto it = std::find(wanted.begin(), wanted.end(), c);
    if (it != wanted.end()) {
      wanted.erase(it);
      continue;
    }
    update_.removed_uids.push_back(vertices_[index].v.uid);
    removeVertex(index);
    bin.vertices.erase(bin.vertices.begin() + static_cast<std::ptrdiff_t>(n));
  }
  for (int c : wanted) {
    RoadmapVertex v;
    v.uid = next_uid_++;
    v.bin = bin.key;
    v.cell = cellOf(c);
    v.position_O = Vec2((v.cell.x() + 0.5) * res, (v.cell.y() + 0.5) * res);
    v.created_frame = v.last_seen_frame = frame;
    v.submap_id = submap_id;
    bin.vertices.push_back(addVertex(v));
  }
}

void Roadmap::refreshFlags(const map::OccupancyGrid& map, const frontier::FrontierResult* frontiers,
                           std::uint32_t frame) {
  for (const BinKey& key : live_keys_)
    for (std::uint32_t index : binAt(key).vertices) {
      vertices_[index].v.frontier = false;
      vertices_[index].v.last_seen_frame = frame;
    }
  if (frontiers == nullptr || frontiers->flags.size() != map.grid.cellCount()) return;
  const int k = k_, n = map.grid.size;
  for (std::uint32_t cell : frontiers->cluster_cells) {
    const std::int64_t gx = origin_.x() + static_cast<std::int64_t>(cell % n);
    const std::int64_t gy = origin_.y() + static_cast<std::int64_t>(cell / n);
    const Bin* bin = findBin({binOfCell(gx, k), binOfCell(gy, k)});
    if (bin == nullptr || bin->vertices.empty()) continue;
    std::uint32_t best = bin->vertices.front();
    std::int64_t best_d2 = -1;
    for (std::uint32_t index : bin->vertices) {
      const Vec2i& c = vertices_[index].v.cell;
      const std::int64_t dx = c.x() - gx, dy = c.y() - gy, d2 = dx * dx + dy * dy;
      if (best_d2 < 0 || d2 < best_d2) {
        best = index;
        best_d2 = d2;
      }
    }
    vertices_[best].v.frontier = true;
  }
}

const RoadmapUpdate& Roadmap::update(const map::OccupancyGrid& map, const frontier::FrontierResult* frontiers,
                                     std::uint32_t frame, std::int32_t submap_id) {
  const map::WindowGrid& g = map.grid;
  if (g.size <= 0 || !(g.resolution_m > 0.0) || map.free.size() != g.cellCount())
    throw Error("Roadmap: the occupancy grid is empty or its free mask does not match its size");
  const double kd = params_.sample_interval_m / g.resolution_m;
  const int k = static_cast<int>(std::lround(kd));
  if (k < 1 || std::abs(kd - k) > 1e-6)
    throw Error("Roadmap: sample_interval_m (" + formatNumber(params_.sample_interval_m) +
                ") must be a whole number of the map's cells (resolution_m " + formatNumber(g.resolution_m) + ")");
  if (k_ != 0 && (k != k_ || g.resolution_m != resolution_m_))
    throw Error("Roadmap: the map's resolution changed from " + formatNumber(resolution_m_) + " to " + formatNumber(g.resolution_m) +
                " m; reset() the roadmap first");
  k_ = k;
  resolution_m_ = g.resolution_m;
  const int n = g.size, h = k / 2;
  if (bin_side_ == 0) resizeBins(n / k + 3);  // live bins span at most n / k + 1 keys per axis

  update_.leaving_vertices.clear();
  update_.leaving_edges.clear();
  update_.removed_uids.clear();
  update_.dirty_bins = update_.checked_edges = 0;

  // Where vertices may stand: free cells, and with a frontier result only those its wave reached from the
  // robot (see the class comment).
  const bool reached_only =
      params_.reachable_only && frontiers != nullptr && frontiers->flags.size() == map.free.size();
  standing_.resize(map.free.size());
  for (std::size_t i = 0; i < map.free.size(); ++i)
    standing_[i] = (map.free[i] != 0 && (!reached_only || frontiers->isReached(i))) ? 1 : 0;

  const Vec2i origin(static_cast<int>(std::lround(g.origin_O.x() / g.resolution_m)),
                     static_cast<int>(std::lround(g.origin_O.y() / g.resolution_m)));
  // Live bins: all k cells per axis inside [origin, origin + n - 1].
  auto firstBin = [&](int o) { return static_cast<std::int32_t>(floorDiv(o + h + k - 1, k)); };
  auto lastBin = [&](int o) { return static_cast<std::int32_t>(floorDiv(static_cast<std::int64_t>(o) + n - k + h, k)); };
  const std::int32_t bi0 = firstBin(origin.x()), bi1 = lastBin(origin.x());
  const std::int32_t bj0 = firstBin(origin.y()), bj1 = lastBin(origin.y());
  auto inRange = [&](const BinKey& b) { return b.i >= bi0 && b.i <= bi1 && b.j >= bj0 && b.j <= bj1; };

  // 1. Bins that left the window: hand out their vertices and edges, then forget them.
  for (const BinKey& key : live_keys_) {
    if (inRange(key)) continue;
    Bin& bin = binAt(key);
    for (std::uint32_t index : bin.vertices) {
      update_.leaving_vertices.push_back(vertices_[index].v);
      for (std::uint32_t e : vertices_[index].edges) {
        const Edge& edge = edges_[e];
        const std::uint32_t other = edge.ia == index ? edge.ib : edge.ia;
        // An edge between two leaving vertices is reported once, by its smaller uid's end.
        const bool other_leaving = !inRange(vertices_[other].v.bin);
        if (!other_leaving || vertices_[index].v.uid < vertices_[other].v.uid) update_.leaving_edges.push_back(edge.e);
      }
    }
  }
  for (const BinKey& key : live_keys_) {
    if (inRange(key)) continue;
    Bin& bin = binAt(key);
    for (std::uint32_t index : bin.vertices) removeVertex(index);
    bin.vertices.clear();
    bin.live = false;
  }

  // 2. Which bins to place again: new ones, and those with a cell whose free value changed.
  std::vector<BinKey>& live = next_live_;
  live.clear();
  for (std::int32_t j = bj0; j <= bj1; ++j)
    for (std::int32_t i = bi0; i <= bi1; ++i) {
      Bin& bin = binAt({i, j});
      const bool fresh = !(bin.live && bin.key == BinKey{i, j});
      if (fresh) {
        for (std::uint32_t index : bin.vertices) removeVertex(index);  // a stale bin that shared the slot
        bin.vertices.clear();
        bin.key = {i, j};
        bin.live = true;
      }
      dirty_[&bin - bins_.data()] = fresh ? 1 : 0;
      live.push_back({i, j});
    }
  const Vec2i old_origin = origin_;
  origin_ = origin;  // placeBin and refreshFlags read this frame's origin
  for (int wy = 0; wy < n; ++wy) {
    const std::int64_t gy = static_cast<std::int64_t>(origin.y()) + wy;
    const std::int64_t py = gy - old_origin.y();
    const std::int32_t bj = binOfCell(gy, k);
    if (bj < bj0 || bj > bj1) continue;
    for (int wx = 0; wx < n; ++wx) {
      const std::int64_t gx = static_cast<std::int64_t>(origin.x()) + wx;
      const std::int64_t px = gx - old_origin.x();
      const std::uint8_t now = standing_[g.index(wx, wy)];
      const bool seen = prev_size_ > 0 && px >= 0 && py >= 0 && px < prev_size_ && py < prev_size_;
      if (seen && prev_free_[static_cast<std::size_t>(py) * prev_size_ + px] == now) continue;
      const std::int32_t bi = binOfCell(gx, k);
      if (bi < bi0 || bi > bi1) continue;
      dirty_[&binAt({bi, bj}) - bins_.data()] = 1;
    }
  }
  auto isDirty = [&](const BinKey& b) { return inRange(b) && dirty_[&binAt(b) - bins_.data()] != 0; };
  for (const BinKey& key : live)
    if (isDirty(key)) {
      ++update_.dirty_bins;
      placeBin(binAt(key), map, frame, submap_id);
    }

  // 3. Edges touched by a placed bin: the pair itself and, for a diagonal, the 2 x 2 block's other two bins.
  static const int kDirs[4][2] = {{1, 0}, {0, 1}, {1, 1}, {-1, 1}};
  for (const BinKey& a : live)
    for (const auto& d : kDirs) {
      const BinKey b{a.i + d[0], a.j + d[1]};
      if (!inRange(b)) continue;
      bool touched = isDirty(a) || isDirty(b);
      if (!touched && d[0] != 0 && d[1] != 0) touched = isDirty({b.i, a.j}) || isDirty({a.i, b.j});
      if (!touched) continue;
      disconnect(binAt(a), binAt(b));
      connect(binAt(a), binAt(b), map);
    }

  live_keys_.swap(next_live_);
  refreshFlags(map, frontiers, frame);

  prev_size_ = n;
  prev_free_.assign(standing_.begin(), standing_.end());
  update_.live_vertices = vertex_count_;
  update_.live_edges = edge_count_;
  return update_;
}

std::vector<RoadmapVertex> Roadmap::vertices() const {
  std::vector<RoadmapVertex> out;
  out.reserve(vertex_count_);
  for (const Vertex& v : vertices_)
    if (v.v.uid != 0) out.push_back(v.v);
  return out;
}

std::vector<RoadmapEdge> Roadmap::edges() const {
  std::vector<RoadmapEdge> out;
  out.reserve(edge_count_);
  for (const Edge& e : edges_)
    if (e.alive) out.push_back(e.e);
  return out;
}

const RoadmapVertex* Roadmap::findVertex(std::uint32_t uid) const {
  auto it = uid_index_.find(uid);
  return it == uid_index_.end() ? nullptr : &vertices_[it->second].v;
}

std::vector<std::uint32_t> Roadmap::neighbours(std::uint32_t uid) const {
  std::vector<std::uint32_t> out;
  auto it = uid_index_.find(uid);
  if (it == uid_index_.end()) return out;
  for (std::uint32_t e : vertices_[it->second].edges) {
    const RoadmapEdge& edge = edges_[e].e;
    out.push_back(edge.a == uid ? edge.b : edge.a);
  }
  return out;
}

void Roadmap::verticesNear(const Vec2& p_O, double radius_m, std::vector<std::uint32_t>& uids) const {
  if (k_ == 0 || !(radius_m >= 0.0) || !p_O.allFinite()) return;
  const double bin_m = k_ * resolution_m_;
  const double h = k_ / 2;
  // Bins whose cells may hold a point within the radius: bin of a cell c is floor((c + h) / k).
  auto binRange = [&](double x, double& lo, double& hi) {
    lo = std::floor((std::floor((x - radius_m) / resolution_m_) + h) / k_);
    hi = std::floor((std::floor((x + radius_m) / resolution_m_) + h) / k_);
  };
  double i0, i1, j0, j1;
  binRange(p_O.x(), i0, i1);
  binRange(p_O.y(), j0, j1);
  if ((i1 - i0) * bin_m > 1e4 || (j1 - j0) * bin_m > 1e4) return;  // absurd radius: nothing sensible to list
  std::vector<std::pair<double, std::uint32_t>> found;
  for (double j = j0; j <= j1; ++j)
    for (double i = i0; i <= i1; ++i) {
      const Bin* bin = findBin({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
      if (bin == nullptr) continue;
      for (std::uint32_t index : bin->vertices) {
        const double d = (vertices_[index].v.position_O - p_O).norm();
        if (d <= radius_m) found.emplace_back(d, vertices_[index].v.uid);
      }
    }
  std::sort(found.begin(), found.end());
  for (const auto& f : found) uids.push_back(f.second);
}

std::vector<std::uint32_t> Roadmap::component(std::uint32_t uid) const {
  std::vector<std::uint32_t> out;
  auto it = uid_index_.find(uid);
  if (it == uid_index_.end()) return out;
  std::vector<std::uint8_t> seen(vertices_.size(), 0);
  std::vector<std::uint32_t> queue{it->second};
  seen[it->second] = 1;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const std::uint32_t index = queue[q];
    out.push_back(vertices_[index].v.uid);
    for (std::uint32_t e : vertices_[index].edges) {
      const std::uint32_t other = edges_[e].ia == index ? edges_[e].ib : edges_[e].ia;
      if (!seen[other]) {
        seen[other] = 1;
        queue.push_back(other);
      }
    }
  }
  return out;
}

std::size_t Roadmap::memoryBytes() const {
  std::size_t bytes = sizeof(*this) + bins_.capacity() * sizeof(Bin) + live_keys_.capacity() * sizeof(BinKey) +
                      dirty_.capacity() + standing_.capacity() + next_live_.capacity() * sizeof(BinKey) + vertices_.capacity() * sizeof(Vertex) +
                      free_vertices_.capacity() * sizeof(std::uint32_t) + edges_.capacity() * sizeof(Edge) +
                      free_edges_.capacity() * sizeof(std::uint32_t) + prev_free_.capacity() +
                      (bin_label_.capacity() + bin_queue_.capacity()) * sizeof(std::int32_t);
  for (const Bin& b : bins_) bytes += b.vertices.capacity() * sizeof(std::uint32_t);
  for (const Vertex& v : vertices_) bytes += v.edges.capacity() * sizeof(std::uint32_t);
  // unordered_map: one node (key, value, next pointer, cached hash) per entry plus the bucket array.
  bytes += uid_index_.size() * (2 * sizeof(std::uint32_t) + 2 * sizeof(void*)) + uid_index_.bucket_count() * sizeof(void*);
  bytes += (update_.leaving_vertices.capacity() * sizeof(RoadmapVertex) +
            update_.leaving_edges.capacity() * sizeof(RoadmapEdge) + update_.removed_uids.capacity() * 4);
  return bytes;
}

}  // namespace hitmap::roadmap
