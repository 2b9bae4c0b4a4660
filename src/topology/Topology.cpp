#include "hitmap/topology/Topology.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hitmap/common/Error.h"

namespace hitmap::topology {

namespace {

const Topology::Params& validated(const Topology::Params& p) {
  if (!std::isfinite(p.submap_interval_m) || p.submap_interval_m <= 0.0)
    throw Error("Topology: submap_interval_m must be finite and > 0, got " + formatNumber(p.submap_interval_m));
  if (!std::isfinite(p.rejected_loop_sigma_scale) || p.rejected_loop_sigma_scale <= 0.0)
    throw Error("Topology: rejected_loop_sigma_scale must be finite and > 0, got " + formatNumber(p.rejected_loop_sigma_scale));
  return p;
}

}  // namespace

Topology::Topology(const Params& params) : params_(validated(params)), graph_(params.pose_graph) {}

bool Topology::advance(const Pose2& T_O_B, std::uint32_t frame, int cells_per_interval, double resolution_m) {
  if (!std::isfinite(T_O_B.x) || !std::isfinite(T_O_B.y) || !std::isfinite(T_O_B.yaw))
    throw Error("Topology: the odometry pose is not finite");
  if (has_pose_) travelled_m_ += (T_O_B.translation() - last_pose_.translation()).norm();
  last_pose_ = T_O_B;
  has_pose_ = true;
  if (!slot_.empty() && travelled_m_ < params_.submap_interval_m) return false;

  const int id = static_cast<int>(slot_.size());
  const std::int64_t cx = static_cast<std::int64_t>(std::floor(T_O_B.x / resolution_m));
  const std::int64_t cy = static_cast<std::int64_t>(std::floor(T_O_B.y / resolution_m));
  if (id > 0) {
    Submap& prev = *entry(id - 1).submap;  // the current one, never retired
    prev.finish();
    graph_.addAnchorAfter(id - 1, prev.anchorOdometry().inverse() * T_O_B);
  } else {
    graph_.addAnchor(T_O_B);
  }
  std::uint32_t slot = 0;
  if (free_entries_.empty()) {
    slot = static_cast<std::uint32_t>(entries_.size());
    entries_.emplace_back();
  } else {
    slot = free_entries_.back();
    free_entries_.pop_back();
  }
  slot_.push_back(slot);
  entries_[slot].submap = std::make_shared<Submap>(
      id, T_O_B, cells_per_interval, resolution_m,
      roadmap::BinKey{roadmap::binOfCell(cx, cells_per_interval), roadmap::binOfCell(cy, cells_per_interval)}, frame);
  if (id > 0) addSubmapEdge(id - 1, id, SubmapEdgeKind::Sequential);
  travelled_m_ = 0.0;
  return true;
}

void Topology::addPending(std::uint32_t live_uid, const VertexRef& frozen) {
  const PendingEdge e{live_uid, frozen};
  pending_.insert(std::upper_bound(pending_.begin(), pending_.end(), e,
                                   [](const PendingEdge& x, const PendingEdge& y) { return x.live_uid < y.live_uid; }),
                  e);
}

std::pair<std::vector<PendingEdge>::iterator, std::vector<PendingEdge>::iterator> Topology::pendingOf(std::uint32_t uid) {
  return std::equal_range(pending_.begin(), pending_.end(), PendingEdge{uid, {}},
                          [](const PendingEdge& x, const PendingEdge& y) { return x.live_uid < y.live_uid; });
}

bool Topology::hasPending(std::uint32_t live_uid) const {
  return std::binary_search(pending_.begin(), pending_.end(), PendingEdge{live_uid, {}},
                            [](const PendingEdge& x, const PendingEdge& y) { return x.live_uid < y.live_uid; });
}

void Topology::freeze(const roadmap::RoadmapUpdate& update) {
  for (std::uint32_t uid : update.removed_uids) {
    const auto range = pendingOf(uid);
    pending_.erase(range.first, range.second);
  }
  if (update.leaving_vertices.empty()) return;
  if (slot_.empty()) throw Error("Topology: freeze() before the first advance()");
  const int cid = currentId();
  Submap& current = *entry(cid).submap;

  // Leaving uid -> its frozen index, sorted by uid (the roadmap hands them out in any order).
  frozen_now_.clear();
  const std::size_t before = current.vertexCount();
  for (const roadmap::RoadmapVertex& v : update.leaving_vertices) frozen_now_.emplace_back(v.uid, current.addVertex(v));
  frozen_vertex_count_ += current.vertexCount() - before;
  std::sort(frozen_now_.begin(), frozen_now_.end());
  auto frozenIndex = [&](std::uint32_t uid, std::uint32_t& index) {
    auto it = std::lower_bound(frozen_now_.begin(), frozen_now_.end(), std::make_pair(uid, 0u));
    if (it == frozen_now_.end() || it->first != uid) return false;
    index = it->second;
    return true;
  };
  entry(cid).cleared.resize(current.vertexCount(), false);

  for (const roadmap::RoadmapEdge& e : update.leaving_edges) {
    std::uint32_t ia = 0, ib = 0;
    const bool fa = frozenIndex(e.a, ia), fb = frozenIndex(e.b, ib);
    if (fa && fb) {
      current.addEdge(ia, ib);
    } else if (fa) {
      addPending(e.b, VertexRef{cid, ia});
    } else if (fb) {
      addPending(e.a, VertexRef{cid, ib});
    }
  }
  // Edges that waited for these vertices to freeze.
  for (const roadmap::RoadmapVertex& v : update.leaving_vertices) {
    std::uint32_t index = 0;
    frozenIndex(v.uid, index);
    const VertexRef ref{cid, index};
    const auto range = pendingOf(v.uid);
    for (auto it = range.first; it != range.second; ++it) {
      if (it->frozen.submap == cid) {
        current.addEdge(it->frozen.index, ref.index);
      } else {
        addCrossEdge(it->frozen, ref);
      }
    }
    pending_.erase(range.first, range.second);
  }
}

void Topology::addSubmapEdge(int a, int b, SubmapEdgeKind kind) {
  if (a == b) return;
  if (a > b) std::swap(a, b);
  // One edge per pair: a loop between neighbours adds nothing.
  std::vector<int>& from_a = entry(a).adjacency;
  if (std::find(from_a.begin(), from_a.end(), b) != from_a.end()) return;
  edges_.push_back({a, b, kind});
  from_a.push_back(b);
  entry(b).adjacency.push_back(a);
}

void Topology::addCrossEdge(const VertexRef& a_in, const VertexRef& b_in) {
  const bool swap = a_in.submap > b_in.submap;
  const VertexRef& a = swap ? b_in : a_in;
  const VertexRef& b = swap ? a_in : b_in;
  SubmapLink* link = nullptr;
  std::vector<std::uint32_t>& links_of_a = entry(a.submap).links_of;
  for (std::uint32_t l : links_of_a)
    if (links_[l].b == b.submap) link = &links_[l];
  if (link == nullptr) {
    const auto index = static_cast<std::uint32_t>(links_.size());
    links_.push_back({a.submap, b.submap, {}});
    links_of_a.push_back(index);
    entry(b.submap).links_of.push_back(index);
    link = &links_.back();
  }
  // Submaps hold at most Submap::kMaxVertices vertices, so 16-bit indices suffice.
  link->pairs.emplace_back(static_cast<std::uint16_t>(a.index), static_cast<std::uint16_t>(b.index));
  // The two submaps are joined in the roadmap, so they are neighbours in the topology too.
  addSubmapEdge(a.submap, b.submap, std::abs(a.submap - b.submap) == 1 ? SubmapEdgeKind::Sequential : SubmapEdgeKind::Adjacent);
}

std::shared_ptr<const Submap> Topology::submap(int id) const { return submapRef(id); }

const std::shared_ptr<Submap>& Topology::submapRef(int id) const {
  if (id < 0 || id >= static_cast<int>(slot_.size()))
    throw Error("Topology: no submap " + std::to_string(id) + " (" + std::to_string(slot_.size()) + " submaps)");
  return slot_[id] == kRetiredSlot ? retired_submap_ : entries_[slot_[id]].submap;
}

Topology::Entry& Topology::entry(int id) {
  submapRef(id);
  if (slot_[id] == kRetiredSlot) throw Error("Topology: submap " + std::to_string(id) + " is retired");
  return entries_[slot_[id]];
}

const std::vector<std::uint32_t>& Topology::linksOf(int id) const {
  static const std::vector<std::uint32_t> kNone;
  submap(id);
  return isRetired(id) ? kNone : entries_[slot_[id]].links_of;
}

std::size_t Topology::crossEdgeCount() const {
  std::size_t n = 0;
  for (const SubmapLink& l : links_) n += l.pairs.size();
  return n;
}

std::vector<int> Topology::neighbours(int id) const {
  submap(id);
  if (isRetired(id)) return {};
  std::vector<int> out = entries_[slot_[id]].adjacency;
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> Topology::within(int id, int hops, std::vector<int>* hop_counts) const {
  submap(id);
  std::vector<int> out{id};
  if (hop_counts != nullptr) hop_counts->assign(1, 0);
  std::vector<int> frontier{id};
  if (isRetired(id)) return out;  // it has no edges; none of the others is joined to a retired one
  std::vector<bool> seen(slot_.size(), false);
  seen[id] = true;
  for (int h = 0; h < hops && !frontier.empty(); ++h) {
    std::vector<int> next;
    for (int s : frontier)
      for (int n : entries_[slot_[s]].adjacency)
        if (!seen[n]) {
          seen[n] = true;
          next.push_back(n);
        }
    std::sort(next.begin(), next.end());
    out.insert(out.end(), next.begin(), next.end());
    if (hop_counts != nullptr) hop_counts->insert(hop_counts->end(), next.size(), h + 1);
    frontier.swap(next);
  }
  return out;
}

Pose2 Topology::anchorInOdometry(int id) const {
  submap(id);
  return odometryFromGraph() * graph_.anchor(id);
}

Pose2 Topology::odometryFromGraph() const {
  const int c = currentId();
  if (c < 0) throw Error("Topology: no submap yet");
  return entries_[slot_[c]].submap->anchorOdometry() * graph_.anchor(c).inverse();
}

Vec2 Topology::positionInOdometry(int id, std::uint32_t index) const {
  const auto s = submap(id);
  if (index >= s->vertexCount())
    throw Error("Topology: submap " + std::to_string(id) + " has no vertex " + std::to_string(index));
  return anchorInOdometry(id) * s->positionInAnchor(index);
}

void Topology::addLoop(const LoopRecord& record, const Pose2& T_from_current, const std::vector<CrossEdge>& connections) {
  submap(record.from);
  if (record.to != currentId())
    throw Error("Topology: a loop must end in the current submap " + std::to_string(currentId()) + ", got " +
                std::to_string(record.to));
  if (isRetired(record.from)) throw Error("Topology: a loop from retired submap " + std::to_string(record.from));
  if (record.accepted)  // checked before anything changes
    for (const CrossEdge& e : connections) {
      if (e.a.isLive() == e.b.isLive())
        throw Error("Topology: a loop connection must join a frozen vertex and a live one");
      const VertexRef& frozen = e.a.isLive() ? e.b : e.a;
      if (isRetired(frozen.submap))
        throw Error("Topology: a loop connection into retired submap " + std::to_string(frozen.submap));
    }
  graph_.addLoop(record.from, record.to, T_from_current, record.accepted ? 1.0 : params_.rejected_loop_sigma_scale);
  loops_.push_back(record);
  ++(record.accepted ? loops_accepted_ : loops_rejected_);
  if (!record.accepted) return;
  addSubmapEdge(record.from, record.to, SubmapEdgeKind::Loop);
  for (const CrossEdge& e : connections) {
    const bool a_live = e.a.isLive();
    addPending((a_live ? e.a : e.b).index, a_live ? e.b : e.a);
  }
}

void Topology::retire(int id) {
  const std::size_t vertex_count = submapRef(id)->vertexCount();
  if (id == currentId()) throw Error("Topology: the current submap " + std::to_string(id) + " cannot be retired");
  if (isRetired(id)) return;
  Entry& old = entry(id);
  frozen_vertex_count_ -= vertex_count;
  if (!retired_submap_) {
    const Submap& s = *old.submap;
    retired_submap_ = std::make_shared<Submap>(-1, Pose2(), s.cellsPerInterval(), s.resolution(), s.originBin(), 0);
    retired_submap_->finish();
  }
  // Its links go; the others keep their order, and every index into links() after one removed moves down
  // (ComponentGraph::retire drops the same entries from its per-link progress).
  if (!old.links_of.empty()) {
    std::vector<std::uint32_t> new_index(links_.size());
    std::uint32_t kept = 0;
    for (std::uint32_t l = 0; l < links_.size(); ++l) {
      const bool gone = links_[l].a == id || links_[l].b == id;
      new_index[l] = gone ? kNoLink : kept;
      if (gone) continue;
      if (kept != l) links_[kept] = std::move(links_[l]);  // never onto itself: a self-moved vector is emptied
      ++kept;
    }
    links_.resize(kept);
    for (Entry& e : entries_) {
      std::size_t n = 0;
      for (std::uint32_t l : e.links_of)
        if (new_index[l] != kNoLink) e.links_of[n++] = new_index[l];
      e.links_of.resize(n);
    }
  }
  // Its topology edges go, and its neighbours are joined where they fell apart (below): connectivity among the
  // others is what it was.
  const std::vector<int> around = std::move(old.adjacency);
  edges_.erase(
      std::remove_if(edges_.begin(), edges_.end(), [&](const SubmapEdge& e) { return e.a == id || e.b == id; }),
      edges_.end());
  for (int n : around) {
    std::vector<int>& adjacency = entry(n).adjacency;
    adjacency.erase(std::find(adjacency.begin(), adjacency.end(), id));
  }
  pending_.erase(
      std::remove_if(pending_.begin(), pending_.end(), [&](const PendingEdge& e) { return e.frozen.submap == id; }),
      pending_.end());
  loops_.erase(
      std::remove_if(loops_.begin(), loops_.end(), [&](const LoopRecord& l) { return l.from == id || l.to == id; }),
      loops_.end());
  graph_.removeAnchor(id);
  // Its entry is freed for the next submap; holders of its submap keep theirs until they let it go.
  free_entries_.push_back(slot_[id]);
  entries_[slot_[id]] = Entry();
  slot_[id] = kRetiredSlot;
  ++retired_count_;
  // Each that no longer reaches the newest of them (the likeliest to stay: a later pass over the place) is joined
  // to it. Only where needed: joining all of them (to each other, or to the newest) fills the graph in over the
  // laps (in the soak: half of all pairs, or hubs of 50 neighbours), and hops = 1 then merges what the hubs took in.
  if (around.empty()) return;
  const int hub = *std::max_element(around.begin(), around.end());
  for (int n : around)
    if (n != hub && !reaches(n, hub)) addSubmapEdge(n, hub, SubmapEdgeKind::Bridged);
}

bool Topology::reaches(int from, int to) const {
  std::vector<bool> seen(slot_.size(), false);
  std::vector<int> open{from};
  seen[from] = true;
  while (!open.empty()) {
    const int s = open.back();
    open.pop_back();
    if (s == to) return true;
    for (int n : entries_[slot_[s]].adjacency)
      if (!seen[n]) {
        seen[n] = true;
        open.push_back(n);
      }
  }
  return false;
}

PoseGraph::Summary Topology::correct() { return graph_.optimize(); }

bool Topology::isFrontier(int id, std::uint32_t index) const {
  const Submap& s = *submapRef(id);  // called per vertex: no shared_ptr copy
  if (index >= s.vertexCount() || !s.isFrontier(index)) return false;  // (a retired id's submap has no vertex)
  const std::vector<bool>& cleared = entries_[slot_[id]].cleared;
  return !(index < cleared.size() && cleared[index]);
}

void Topology::clearFrontier(int id, std::uint32_t index) {
  const auto s = submap(id);
  if (index >= s->vertexCount()) return;  // (every index of a retired id)
  std::vector<bool>& cleared = entry(id).cleared;
  cleared.resize(s->vertexCount(), false);
  cleared[index] = true;
}

std::size_t Topology::frontierCount() const {
  std::size_t n = 0;
  for (int id = 0; id < static_cast<int>(slot_.size()); ++id) {
    if (isRetired(id)) continue;
    const Submap& s = *entries_[slot_[id]].submap;
    for (std::uint32_t i = 0; i < s.vertexCount(); ++i) n += isFrontier(id, i);
  }
  return n;
}

std::size_t Topology::submapBytes() const {
  std::size_t bytes = links_.capacity() * sizeof(SubmapLink);
  for (const Entry& e : entries_)
    if (e.submap) bytes += e.submap->memoryBytes();
  if (retired_submap_) bytes += retired_submap_->memoryBytes();
  for (const SubmapLink& l : links_) bytes += l.pairs.capacity() * sizeof(l.pairs[0]);
  return bytes;
}

std::size_t Topology::memoryBytes() const {
  // The stored roadmap (submaps and links), then the rest.
  std::size_t bytes = submapBytes() + sizeof(*this) - sizeof(graph_) + graph_.memoryBytes() +
                      slot_.capacity() * sizeof(std::uint32_t) + entries_.capacity() * sizeof(Entry) +
                      free_entries_.capacity() * sizeof(std::uint32_t) + edges_.capacity() * sizeof(SubmapEdge) +
                      loops_.capacity() * sizeof(LoopRecord);
  for (const Entry& e : entries_)
    bytes +=
        e.adjacency.capacity() * sizeof(int) + e.links_of.capacity() * sizeof(std::uint32_t) + e.cleared.capacity() / 8;
  bytes += pending_.capacity() * sizeof(PendingEdge) + frozen_now_.capacity() * sizeof(frozen_now_[0]);
  for (const LoopRecord& l : loops_) bytes += l.reason.capacity();
  return bytes;
}

}  // namespace hitmap::topology
