#include "hitmap/topology/LocalArea.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

#include "hitmap/common/Dijkstra.h"
#include "hitmap/common/Error.h"

namespace hitmap::topology {

namespace {
// The searches' node mask (nullptr: none; nodes past its end are not avoided).
bool isAvoided(const std::vector<std::uint8_t>* avoid, std::uint32_t v) {
  return avoid != nullptr && v < avoid->size() && (*avoid)[v] != 0;
}
}  // namespace

LocalArea::LocalArea(const Params& params) : params_(params) {
  if (params.hops < 0) throw Error("LocalArea: hops must be >= 0, got " + std::to_string(params.hops));
  if (params.max_submaps < 0) throw Error("LocalArea: max_submaps must be >= 0, got " + std::to_string(params.max_submaps));
  if (!(params.skip_covered >= 0.0 && params.skip_covered <= 1.0))
    throw Error("LocalArea: skip_covered must be in [0, 1], got " + std::to_string(params.skip_covered));
  if (!(params.skip_covered_after_m >= 0.0 && std::isfinite(params.skip_covered_after_m)))
    throw Error("LocalArea: skip_covered_after_m must be finite and >= 0, got " +
                std::to_string(params.skip_covered_after_m));
}

void LocalArea::build(Topology& topology, const roadmap::Roadmap& live, const map::OccupancyGrid* map,
                      const ComponentGraph* components, const std::vector<int>& pinned) {
  nodes_.clear();
  edges_.clear();
  submaps_.clear();
  cleared_ = 0;
  left_out_.clear();
  for_good_.clear();
  const std::size_t cap = params_.max_submaps > 0 ? static_cast<std::size_t>(params_.max_submaps) : topology.submapCount();
  merged_.assign(topology.submapCount(), kNotMerged);

  // skip_covered's lattice cells, each with the newest submap holding a vertex in it (the live roadmap counts as
  // the submap after the current one) and the newest frozen one before the current. A cell covers a submap only for a
  // later pass: a submap at least `gap` ids newer, skip_covered_after_m of travel and more than the window spans
  // (consecutive submaps overlap: the roadmap freezes a vertex whose bin changed while the robot is still beside it).
  const bool skipping = params_.skip_covered > 0.0 && map != nullptr && topology.submapCount() > 0;
  covered_.clear();
  double cover_interval = 0.0;
  int gap = 0;
  auto cellCode = [&](const Vec2& p) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::floor(p.x() / cover_interval))) << 32) |
           static_cast<std::uint32_t>(std::floor(p.y() / cover_interval));
  };
  auto cover = [&](const Vec2& p, int id) {
    Cover& c = covered_.try_emplace(cellCode(p), Cover{id, -1}).first->second;
    c.newest = std::max(c.newest, id);
    if (id < topology.currentId()) c.newest_frozen = std::max(c.newest_frozen, id);
  };
  if (skipping) {
    const auto first = topology.submap(0);
    cover_interval = first->cellsPerInterval() * first->resolution();
    const double interval_m = topology.params().submap_interval_m;
    gap = std::max(static_cast<int>(std::ceil(map->grid.size * map->grid.resolution_m / interval_m)) + 1,
                   static_cast<int>(std::ceil(params_.skip_covered_after_m / interval_m)));
    for (const roadmap::RoadmapVertex& v : live.vertices()) cover(v.position_O, topology.currentId() + 1);
  }
  auto isPinned = [&](int id) { return std::find(pinned.begin(), pinned.end(), id) != pinned.end(); };
  // Each submap's anchor in O (T_O_G * T_G_M) once per build: the window's test meets every component.
  const Pose2 T_O_G = topology.submapCount() > 0 ? topology.odometryFromGraph() : Pose2();
  auto anchorInO = [&](int id) { return T_O_G * topology.anchorEstimate(id); };
  // Merges id unless skip_covered leaves it out.
  auto choose = [&](int id) {
    if (topology.isRetired(id)) {  // nothing left to merge; not counted against the cap
      merged_[id] = kLeftOut;
      return;
    }
    const auto sm = topology.submap(id);
    const PointTransform2 T_O_M(anchorInO(id));
    if (skipping && id != topology.currentId() && !isPinned(id) && sm->vertexCount() > 0) {
      std::size_t inside = 0, inside_frozen = 0;
      bool frontier_uncovered = false, frontier_uncovered_frozen = false;
      // Past this many uncovered vertices (or one uncovered frontier) the submap is merged: stop looking.
      const double n = static_cast<double>(sm->vertexCount());
      const double may_miss = n - params_.skip_covered * n;
      for (std::uint32_t i = 0; i < sm->vertexCount() && !frontier_uncovered && i - inside <= may_miss; ++i) {
        const Vec2 p = T_O_M(sm->positionInAnchor(i));
        // Covered: a later pass's vertex in its cell or one beside it (the passes' lattices are offset by the
        // corrections between them).
        // Covered for good: by a frozen submap's vertex (see submapsCoveredForGood()); it is covered then too.
        bool near = false, near_frozen = false;
        for (int dj = -1; dj <= 1 && !near_frozen; ++dj)
          for (int di = -1; di <= 1 && !near_frozen; ++di) {
            const auto it = covered_.find(cellCode(p + cover_interval * Vec2(di, dj)));
            if (it == covered_.end()) continue;
            near = near || it->second.newest >= id + gap;
            near_frozen = it->second.newest_frozen >= id + gap;
          }
        inside += near;
        inside_frozen += near_frozen;
        if (!near_frozen && topology.isFrontier(id, i)) {
          frontier_uncovered_frozen = true;
          frontier_uncovered = frontier_uncovered || !near;
        }
      }
      const double enough = params_.skip_covered * static_cast<double>(sm->vertexCount());
      if (!frontier_uncovered && static_cast<double>(inside) >= enough) {
        // (The loop saw every vertex: it stops early only where the submap is merged.)
        merged_[id] = kLeftOut;
        left_out_.push_back(id);
        if (!frontier_uncovered_frozen && static_cast<double>(inside_frozen) >= enough) for_good_.push_back(id);
        return;
      }
    }
    if (skipping)
      for (std::uint32_t i = 0; i < sm->vertexCount(); ++i) cover(T_O_M(sm->positionInAnchor(i)), id);
    merged_[id] = kMerged;
    submaps_.push_back(id);
  };

  if (topology.submapCount() > 0) {
    // The current submap, then its neighbours hop by hop, newest first within a hop (within() lists each hop by
    // id), up to the cap.
    std::vector<int> hop;
    std::vector<int> order = topology.within(topology.currentId(), params_.hops, &hop);
    for (std::size_t begin = 1, end = 1; begin < order.size(); begin = end) {
      while (end < order.size() && hop[end] == hop[begin]) ++end;
      std::reverse(order.begin() + static_cast<std::ptrdiff_t>(begin),
                   order.begin() + static_cast<std::ptrdiff_t>(end));
    }
    for (int id : order) {
      if (submaps_.size() >= cap) break;
      choose(id);
    }
  }
  if (params_.window_submaps && map != nullptr && components != nullptr && submaps_.size() < cap) {
    // The window's square in O; a submap joins when the box of one of its components, turned into O, meets it.
    const double size_m = map->grid.size * map->grid.resolution_m;
    const Vec2 lo = map->grid.origin_O, hi = lo + Vec2(size_m, size_m);
    // Newest first (components are numbered submap after submap, so one anchor serves a run of them).
    int anchor_of = -1;
    PointTransform2 T_O_M{Pose2()};
    for (std::uint32_t c = static_cast<std::uint32_t>(components->componentCount()); c-- > 0 && submaps_.size() < cap;) {
      const ComponentGraph::Component& comp = components->component(c);
      if (merged_[comp.submap] != kNotMerged) continue;
      if (comp.submap != anchor_of) {
        T_O_M = PointTransform2(anchorInO(comp.submap));
        anchor_of = comp.submap;
      }
      Vec2 box_lo = Vec2::Constant(std::numeric_limits<double>::infinity()), box_hi = -box_lo;
      for (const Vec2& corner : {comp.lo_M, comp.hi_M, Vec2(comp.lo_M.x(), comp.hi_M.y()), Vec2(comp.hi_M.x(), comp.lo_M.y())}) {
        const Vec2 p = T_O_M(corner);
        box_lo = box_lo.cwiseMin(p);
        box_hi = box_hi.cwiseMax(p);
      }
      if ((box_lo.array() <= hi.array()).all() && (box_hi.array() >= lo.array()).all()) choose(comp.submap);
    }
  }

  // Pinned submaps the cap left out, over the last ones chosen (where the cap left room, nothing was left out:
  // the rules above did not choose them, and the window takes them in when the robot gets there).
  std::size_t replace = submaps_.size();
  for (int id : pinned) {
    if (submaps_.size() < cap) break;
    if (id < 0 || id >= static_cast<int>(merged_.size()) || merged_[id] == kMerged || topology.isRetired(id)) continue;
    if (replace <= 1) break;  // only the current one left
    merged_[submaps_[--replace]] = kNotMerged;
    submaps_[replace] = id;
    merged_[id] = kMerged;
  }

  // Live vertices first, then each merged submap's vertices in one block.
  std::unordered_map<std::uint32_t, std::uint32_t> live_node;
  for (const roadmap::RoadmapVertex& v : live.vertices()) {
    live_node[v.uid] = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({VertexRef{VertexRef::kLive, v.uid}, v.position_O, v.frontier});
  }
  auto addEdge = [&](std::uint32_t a, std::uint32_t b, LocalAreaEdgeKind kind) {
    edges_.push_back({a, b, static_cast<float>((nodes_[a].position_O - nodes_[b].position_O).norm()), kind});
  };
  for (const roadmap::RoadmapEdge& e : live.edges()) addEdge(live_node.at(e.a), live_node.at(e.b), LocalAreaEdgeKind::Live);

  base_.assign(topology.submapCount(), 0);
  for (int id : submaps_) {
    const auto s = topology.submap(id);
    const PointTransform2 T_O_M(anchorInO(id));
    base_[id] = static_cast<std::uint32_t>(nodes_.size());
    for (std::uint32_t i = 0; i < s->vertexCount(); ++i)
      nodes_.push_back({VertexRef{id, i}, T_O_M(s->positionInAnchor(i)), topology.isFrontier(id, i)});
    for (const auto& [a, b] : s->edges()) addEdge(base_[id] + a, base_[id] + b, LocalAreaEdgeKind::Submap);
  }
  auto nodeOfRef = [&](const VertexRef& r, std::uint32_t& out) {
    if (r.isLive()) {
      auto it = live_node.find(r.index);
      if (it == live_node.end()) return false;
      out = it->second;
      return true;
    }
    if (!hasSubmap(r.submap)) return false;
    out = base_[r.submap] + r.index;
    return true;
  };
  for (int id : submaps_)
    for (std::uint32_t l : topology.linksOf(id)) {
      const SubmapLink& link = topology.links()[l];
      if (link.a != id) continue;  // listed under both ends: take it once
      if (!hasSubmap(link.b)) continue;
      for (const auto& [ia, ib] : link.pairs) addEdge(base_[id] + ia, base_[link.b] + ib, LocalAreaEdgeKind::Cross);
    }
  for (const PendingEdge& p : topology.pendingEdges()) {
    std::uint32_t a, b;
    if (nodeOfRef(VertexRef{VertexRef::kLive, p.live_uid}, a) && nodeOfRef(p.frozen, b)) addEdge(a, b, LocalAreaEdgeKind::Pending);
  }
  if (params_.stitch_live && map != nullptr && !submaps_.empty() && !live_node.empty()) stitch(topology, *map);

  // Frontier vertices of the submaps that the merge shows to be known.
  if (params_.clear_known_frontiers && !submaps_.empty()) {
    // The lattice of the merged submaps (the live roadmap may not have seen a frame yet).
    const auto first = topology.submap(submaps_.front());
    const int k = first->cellsPerInterval();
    const double interval = k * first->resolution();
    const double near_m = interval * std::sqrt(2.0) / 2.0 + 1e-6;
    // Non-frontier nodes hashed by interval-sized cells, for the neighbour rule.
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> known;
    auto code = [&](std::int64_t i, std::int64_t j) {
      return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) | static_cast<std::uint32_t>(j);
    };
    for (std::uint32_t n = 0; n < nodes_.size(); ++n)
      if (!nodes_[n].frontier)
        known[code(static_cast<std::int64_t>(std::floor(nodes_[n].position_O.x() / interval)),
                   static_cast<std::int64_t>(std::floor(nodes_[n].position_O.y() / interval)))]
            .push_back(n);
    for (LocalAreaNode& node : nodes_) {
      if (!node.frontier || node.ref.isLive()) continue;
      bool is_known = false;
      int ix = 0, iy = 0;
      if (map != nullptr && map->grid.cellOf(node.position_O, ix, iy)) {
        // The vertex's bin-sized neighbourhood in the local map: all known means nothing left to see there.
        const int h = k / 2;
        is_known = true;
        for (int dy = -h; dy < k - h && is_known; ++dy)
          for (int dx = -h; dx < k - h && is_known; ++dx) {
            const int cx = ix + dx, cy = iy + dy;
            is_known = map->grid.isInside(cx, cy) && map->classes[map->grid.index(cx, cy)] != map::CellClass::Unknown;
          }
      }
      if (!is_known) {
        const auto ci = static_cast<std::int64_t>(std::floor(node.position_O.x() / interval));
        const auto cj = static_cast<std::int64_t>(std::floor(node.position_O.y() / interval));
        for (std::int64_t j = cj - 1; j <= cj + 1 && !is_known; ++j)
          for (std::int64_t i = ci - 1; i <= ci + 1 && !is_known; ++i) {
            auto it = known.find(code(i, j));
            if (it == known.end()) continue;
            for (std::uint32_t other : it->second)
              if (nodes_[other].ref.submap != node.ref.submap &&
                  (nodes_[other].position_O - node.position_O).norm() <= near_m) {
                is_known = true;
                break;
              }
          }
      }
      if (is_known) {
        node.frontier = false;
        topology.clearFrontier(node.ref.submap, node.ref.index);
        ++cleared_;
      }
    }
  }

  // Incidence lists (CSR).
  offsets_.assign(nodes_.size() + 1, 0);
  for (const LocalAreaEdge& e : edges_) {
    ++offsets_[e.a + 1];
    ++offsets_[e.b + 1];
  }
  for (std::size_t n = 0; n < nodes_.size(); ++n) offsets_[n + 1] += offsets_[n];
  incident_.assign(offsets_.back(), 0);
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::uint32_t e = 0; e < edges_.size(); ++e) {
    incident_[fill[edges_[e].a]++] = e;
    incident_[fill[edges_[e].b]++] = e;
  }
}

void LocalArea::stitch(const Topology& topology, const map::OccupancyGrid& map) {
  const auto first = topology.submap(submaps_.front());
  const double interval = first->cellsPerInterval() * first->resolution();
  const double reach_m = interval * std::sqrt(2.0) + 1e-6;
  // Live nodes (a block at the front of nodes_) by interval-sized cells: a dense grid over their cells' box (CSR,
  // each cell's nodes in node order; the live roadmap spans the few metres since the last submap, so the box is
  // small). The same edges in the same order as the hash map of cells it replaces (the soak's frame p50 -18%).
  auto cellOf = [&](const Vec2& p) {
    return std::make_pair(static_cast<std::int64_t>(std::floor(p.x() / interval)),
                          static_cast<std::int64_t>(std::floor(p.y() / interval)));
  };
  std::uint32_t live_count = 0;
  while (live_count < nodes_.size() && nodes_[live_count].ref.isLive()) ++live_count;
  if (live_count == 0) return;
  std::vector<std::pair<std::int64_t, std::int64_t>> live_cells(live_count);
  std::int64_t i0 = std::numeric_limits<std::int64_t>::max(), j0 = i0, i1 = std::numeric_limits<std::int64_t>::min(),
               j1 = i1;
  for (std::uint32_t l = 0; l < live_count; ++l) {
    const auto c = live_cells[l] = cellOf(nodes_[l].position_O);
    i0 = std::min(i0, c.first), j0 = std::min(j0, c.second), i1 = std::max(i1, c.first), j1 = std::max(j1, c.second);
  }
  const std::int64_t nx = i1 - i0 + 1, ny = j1 - j0 + 1;
  auto cellIndex = [&](std::int64_t i, std::int64_t j) { return static_cast<std::size_t>((j - j0) * nx + (i - i0)); };
  std::vector<std::uint32_t> offsets(static_cast<std::size_t>(nx * ny) + 1, 0), live(live_count);
  for (const auto& c : live_cells) ++offsets[cellIndex(c.first, c.second) + 1];
  for (std::size_t k = 1; k < offsets.size(); ++k) offsets[k] += offsets[k - 1];
  {
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::uint32_t l = 0; l < live_count; ++l)
      live[fill[cellIndex(live_cells[l].first, live_cells[l].second)]++] = l;
  }
  int ix = 0, iy = 0;
  for (std::uint32_t n = live_count; n < nodes_.size(); ++n) {
    const Vec2 p = nodes_[n].position_O;
    if (!map.grid.cellOf(p, ix, iy)) continue;
    const auto c = cellOf(p);
    for (std::int64_t j = std::max(c.second - 2, j0); j <= std::min(c.second + 2, j1); ++j)
      for (std::int64_t i = std::max(c.first - 2, i0); i <= std::min(c.first + 2, i1); ++i) {
        const std::size_t cell = cellIndex(i, j);
        for (std::uint32_t k = offsets[cell]; k < offsets[cell + 1]; ++k) {
          const std::uint32_t l = live[k];
          if ((nodes_[l].position_O - p).norm() <= reach_m && map::segmentIsFree(map, p, nodes_[l].position_O))
            edges_.push_back({n, l, static_cast<float>((nodes_[l].position_O - p).norm()), LocalAreaEdgeKind::Stitch});
        }
      }
  }
}

int LocalArea::nearestNode(const Vec2& p_O) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    const double d = (nodes_[n].position_O - p_O).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(n);
    }
  }
  return best;
}

std::vector<std::uint32_t> LocalArea::shortestPath(std::uint32_t start, std::uint32_t goal, double* length_m) const {
  return shortestPath(std::vector<Start>{{start, 0.0}}, goal, length_m);
}

std::vector<std::uint32_t> LocalArea::shortestPath(const std::vector<Start>& starts, std::uint32_t goal,
                                                   double* length_m, const std::vector<std::uint8_t>* avoid) const {
  std::vector<std::uint32_t> path;
  if (goal >= nodes_.size()) return path;
  const std::size_t n = nodes_.size();
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<std::uint32_t> parent(n, std::numeric_limits<std::uint32_t>::max());
  std::vector<std::uint8_t> closed(n, 0);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  auto h = [&](std::uint32_t v) { return (nodes_[v].position_O - nodes_[goal].position_O).norm(); };
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  for (const Start& s : starts)
    if (s.node < n && s.cost_m < g[s.node] && !isAvoided(avoid, s.node)) {
      g[s.node] = s.cost_m;
      open.push({s.cost_m + h(s.node), s.node});
    }
  while (!open.empty()) {
    const std::uint32_t v = open.top().second;
    open.pop();
    if (closed[v]) continue;
    closed[v] = 1;
    if (v == goal) break;
    for (const std::uint32_t* e = incidentBegin(v); e != incidentEnd(v); ++e) {
      const LocalAreaEdge& edge = edges_[*e];
      const std::uint32_t w = edge.a == v ? edge.b : edge.a;
      const double cost = g[v] + edge.length_m;
      if (cost < g[w] && !isAvoided(avoid, w)) {
        g[w] = cost;
        parent[w] = v;
        open.push({cost + h(w), w});
      }
    }
  }
  if (!closed[goal]) return path;
  for (std::uint32_t v = goal; v != kNone; v = parent[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  if (length_m != nullptr) *length_m = g[goal];
  return path;
}

std::int64_t LocalArea::nodeOf(int submap, std::uint32_t index) const {
  if (!hasSubmap(submap)) return -1;
  const std::size_t n = static_cast<std::size_t>(base_[submap]) + index;
  if (n >= nodes_.size() || nodes_[n].ref.submap != submap) return -1;
  return static_cast<std::int64_t>(n);
}

bool LocalArea::hasSubmap(int id) const {
  return id >= 0 && static_cast<std::size_t>(id) < merged_.size() && merged_[id] == kMerged;
}

void LocalArea::costsFrom(const std::vector<Start>& starts, std::vector<double>& cost,
                          const std::vector<std::uint8_t>* avoid) const {
  std::vector<std::pair<std::uint32_t, double>> from;
  for (const Start& s : starts)
    if (!isAvoided(avoid, s.node)) from.emplace_back(s.node, s.cost_m);
  dijkstra(
      nodes_.size(), from,
      [&](std::uint32_t v, const auto& relax) {
        for (const std::uint32_t* e = incidentBegin(v); e != incidentEnd(v); ++e) {
          const LocalAreaEdge& edge = edges_[*e];
          const std::uint32_t w = edge.a == v ? edge.b : edge.a;
          if (!isAvoided(avoid, w)) relax(w, edge.length_m);
        }
      },
      cost);
}

std::vector<std::uint8_t> LocalArea::reachableFrom(std::uint32_t start) const {
  return reachableFrom(std::vector<Start>{{start, 0.0}});
}

std::vector<std::uint8_t> LocalArea::reachableFrom(const std::vector<Start>& starts) const {
  std::vector<std::uint8_t> seen(nodes_.size(), 0);
  std::vector<std::uint32_t> queue;
  for (const Start& s : starts)
    if (s.node < nodes_.size() && !seen[s.node]) {
      seen[s.node] = 1;
      queue.push_back(s.node);
    }
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (const std::uint32_t* e = incidentBegin(queue[q]); e != incidentEnd(queue[q]); ++e) {
      const LocalAreaEdge& edge = edges_[*e];
      const std::uint32_t w = edge.a == queue[q] ? edge.b : edge.a;
      if (!seen[w]) {
        seen[w] = 1;
        queue.push_back(w);
      }
    }
  return seen;
}

std::size_t LocalArea::memoryBytes() const {
  return sizeof(*this) + nodes_.capacity() * sizeof(LocalAreaNode) + edges_.capacity() * sizeof(LocalAreaEdge) +
         (submaps_.capacity() + left_out_.capacity() + for_good_.capacity()) * sizeof(int) + merged_.capacity() +
         covered_.bucket_count() * sizeof(void*) +
         covered_.size() * (sizeof(std::pair<std::uint64_t, Cover>) + sizeof(void*)) +
         base_.capacity() * sizeof(std::uint32_t) +
         (offsets_.capacity() + incident_.capacity()) * sizeof(std::uint32_t);
}

}  // namespace hitmap::topology
