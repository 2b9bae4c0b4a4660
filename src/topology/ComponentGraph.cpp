#include "hitmap/topology/ComponentGraph.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include "hitmap/common/Error.h"

namespace hitmap::topology {

namespace {
// Room for `extra` more elements, growing by a quarter rather than doubling: the graph's size stays about flat once
// retired submaps leave as fast as new ones come (a patrol), and a doubled vector would hold up to half of it empty.
template <typename T>
void reserveGently(std::vector<T>& v, std::size_t extra) {
  if (v.size() + extra > v.capacity()) v.reserve(std::max(v.size() + extra, v.capacity() + v.capacity() / 4));
}
}  // namespace

void ComponentGraph::update(const Topology& topology) {
  const int frozen = topology.currentId();  // submaps 0 .. current - 1 are frozen
  for (int id = static_cast<int>(first_.size()); id < frozen; ++id) addSubmap(topology, id);
  // Links whose two ends are frozen; pairs are only ever appended, so each is taken in once. New links come at the
  // end of the topology's list, and retire() drops what the topology dropped: the two lists stay in step.
  const auto& links = topology.links();
  if (links.size() < link_progress_.size())
    throw Error("ComponentGraph: the topology has fewer links than taken in (a retired submap not retired here)");
  for (std::size_t l = link_progress_.size(); l < links.size(); ++l)
    link_progress_.push_back({links[l].a, links[l].b, 0});
  for (std::size_t l = 0; l < links.size(); ++l) {
    const SubmapLink& link = links[l];
    LinkProgress& progress = link_progress_[l];
    if (progress.a != link.a || progress.b != link.b)
      throw Error("ComponentGraph: link " + std::to_string(l) +
                  " is not the one taken in (a retired submap not retired here)");
    if (link.b >= frozen) continue;
    for (std::size_t p = progress.pairs_done; p < link.pairs.size(); ++p)
      addEdge(static_cast<std::uint32_t>(componentOf(link.a, link.pairs[p].first)),
              static_cast<std::uint32_t>(componentOf(link.b, link.pairs[p].second)));
    progress.pairs_done = link.pairs.size();
  }
}

void ComponentGraph::retire(int submap) {
  link_progress_.erase(std::remove_if(link_progress_.begin(), link_progress_.end(),
                                      [&](const LinkProgress& l) { return l.a == submap || l.b == submap; }),
                       link_progress_.end());
  if (!hasSubmap(submap)) return;
  const std::uint32_t begin = first_[submap], count = componentsOf(submap), end = begin + count;
  const std::size_t v_begin = vertex_offset_[submap];
  const std::size_t v_end = static_cast<std::size_t>(submap) + 1 < vertex_offset_.size() ? vertex_offset_[submap + 1]
                                                                                         : vertex_component_.size();
  if (count == 0 && v_begin == v_end) return;
  components_.erase(components_.begin() + begin, components_.begin() + end);
  adjacency_.erase(adjacency_.begin() + begin, adjacency_.begin() + end);
  for (auto& list : adjacency_) {
    list.erase(std::remove_if(list.begin(), list.end(), [&](std::uint32_t c) { return c >= begin && c < end; }),
               list.end());
    for (std::uint32_t& c : list)
      if (c >= end) c -= count;  // stays sorted
  }
  for (std::size_t s = static_cast<std::size_t>(submap) + 1; s < first_.size(); ++s) first_[s] -= count;
  vertex_component_.erase(vertex_component_.begin() + static_cast<std::ptrdiff_t>(v_begin),
                          vertex_component_.begin() + static_cast<std::ptrdiff_t>(v_end));
  for (std::size_t s = static_cast<std::size_t>(submap) + 1; s < vertex_offset_.size(); ++s)
    vertex_offset_[s] -= v_end - v_begin;
}

void ComponentGraph::pruneFrontiers(const Topology& topology, const std::vector<int>& submaps) {
  for (int s : submaps) {
    if (!hasSubmap(s)) continue;
    for (std::uint32_t k = 0; k < componentsOf(s); ++k) {
      Component& c = components_[first_[s] + k];
      c.frontiers.erase(std::remove_if(c.frontiers.begin(), c.frontiers.end(),
                                       [&](std::uint32_t i) { return !topology.isFrontier(s, i); }),
                        c.frontiers.end());
    }
  }
}

void ComponentGraph::addSubmap(const Topology& topology, int id) {
  const auto s = topology.submap(id);
  const auto n = static_cast<std::uint32_t>(s->vertexCount());
  // Union-find over the submap's own edges.
  std::vector<std::uint32_t> root(n);
  std::iota(root.begin(), root.end(), 0u);
  auto find = [&](std::uint32_t v) {
    while (root[v] != v) v = root[v] = root[root[v]];
    return v;
  };
  for (const auto& [a, b] : s->edges()) root[find(a)] = find(b);

  reserveGently(vertex_component_, n);
  const auto first = static_cast<std::uint32_t>(components_.size());
  first_.push_back(first);
  vertex_offset_.push_back(vertex_component_.size());
  std::vector<std::uint32_t> local(n, kNone);  // root -> component index in this submap
  std::vector<std::uint32_t> component(n);     // vertex -> its component
  std::uint32_t count = 0;
  for (std::uint32_t v = 0; v < n; ++v) {
    const std::uint32_t r = find(v);
    if (local[r] == kNone) local[r] = count++;
    component[v] = first + local[r];
    vertex_component_.push_back(static_cast<std::uint16_t>(local[r]));  // n <= Submap::kMaxVertices
  }
  reserveGently(components_, count);
  reserveGently(adjacency_, count);
  components_.resize(first + count);
  adjacency_.resize(first + count);
  std::vector<Vec2> positions(n);
  for (std::uint32_t v = 0; v < n; ++v) {
    positions[v] = s->positionInAnchor(v);
    Component& c = components_[component[v]];
    c.submap = id;
    ++c.vertex_count;
    c.centroid_M += positions[v];
    if (topology.isFrontier(id, v)) c.frontiers.push_back(v);
  }
  for (std::uint32_t k = first; k < first + count; ++k) components_[k].centroid_M /= components_[k].vertex_count;
  for (std::uint32_t k = first; k < first + count; ++k) {
    components_[k].lo_M = Vec2::Constant(std::numeric_limits<double>::infinity());
    components_[k].hi_M = -components_[k].lo_M;
  }
  for (std::uint32_t v = 0; v < n; ++v) {
    Component& c = components_[component[v]];
    c.radius_m = std::max(c.radius_m, (positions[v] - c.centroid_M).norm());
    c.lo_M = c.lo_M.cwiseMin(positions[v]);
    c.hi_M = c.hi_M.cwiseMax(positions[v]);
  }
}

void ComponentGraph::addEdge(std::uint32_t a, std::uint32_t b) {
  if (a == b) return;
  for (auto [from, to] : {std::make_pair(a, b), std::make_pair(b, a)}) {
    auto& list = adjacency_[from];
    const auto it = std::lower_bound(list.begin(), list.end(), to);
    if (it == list.end() || *it != to) list.insert(it, to);
  }
}

std::uint32_t ComponentGraph::componentsOf(int submap) const {
  if (!hasSubmap(submap)) return 0;
  const std::size_t next = static_cast<std::size_t>(submap) + 1 < first_.size() ? first_[submap + 1] : components_.size();
  return static_cast<std::uint32_t>(next - first_[submap]);
}

std::int64_t ComponentGraph::componentOf(int submap, std::uint32_t index) const {
  if (!hasSubmap(submap)) return -1;
  const std::size_t end =
      static_cast<std::size_t>(submap) + 1 < vertex_offset_.size() ? vertex_offset_[submap + 1] : vertex_component_.size();
  const std::size_t at = vertex_offset_[submap] + index;
  if (at >= end) return -1;
  return static_cast<std::int64_t>(first_[submap]) + vertex_component_[at];
}

void ComponentGraph::centroidsInOdometry(const Topology& topology, std::vector<Vec2>& out) const {
  out.resize(components_.size());
  if (first_.empty()) return;
  const Pose2 T_O_G = topology.odometryFromGraph();
  for (std::size_t s = 0; s < first_.size(); ++s) {
    const PointTransform2 T_O_M(T_O_G * topology.anchorEstimate(static_cast<int>(s)));
    const std::uint32_t end = s + 1 < first_.size() ? first_[s + 1] : static_cast<std::uint32_t>(components_.size());
    for (std::uint32_t c = first_[s]; c < end; ++c) out[c] = T_O_M(components_[c].centroid_M);
  }
}

void ComponentGraph::search(const std::vector<Start>& starts, const std::vector<Vec2>& positions_O,
                            std::vector<double>& cost, std::vector<std::uint32_t>& parent,
                            const std::vector<std::uint8_t>* local) const {
  std::vector<std::pair<std::uint32_t, double>> from;
  std::vector<std::uint8_t> is_start(local != nullptr ? components_.size() : 0, 0);
  for (const Start& s : starts) {
    from.emplace_back(s.component, s.cost_m);
    if (local != nullptr) is_start[s.component] = 1;
  }
  dijkstra(
      components_.size(), from,
      [&](std::uint32_t v, const auto& relax) {
        const bool from_start = local != nullptr && is_start[v];
        for (std::uint32_t w : adjacency_[v])
          if (!from_start || !(*local)[w]) relax(w, (positions_O[v] - positions_O[w]).norm());
      },
      cost, &parent);
}

std::size_t ComponentGraph::memoryBytes() const {
  std::size_t bytes =
      sizeof(*this) + components_.capacity() * sizeof(Component) + adjacency_.capacity() * sizeof(adjacency_[0]) +
      first_.capacity() * sizeof(std::uint32_t) + vertex_component_.capacity() * sizeof(std::uint16_t) +
      vertex_offset_.capacity() * sizeof(std::size_t) + link_progress_.capacity() * sizeof(LinkProgress);
  for (const Component& c : components_) bytes += c.frontiers.capacity() * sizeof(std::uint32_t);
  for (const auto& a : adjacency_) bytes += a.capacity() * sizeof(std::uint32_t);
  return bytes;
}

}  // namespace hitmap::topology
