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
  if (!submaps_.empty() && travelled_m_ < params_.submap_interval_m) return false;

  const int id = static_cast<int>(submaps_.size());
  const std::int64_t cx = static_cast<std::int64_t>(std::floor(T_O_B.x / resolution_m));
  const std::int64_t cy = static_cast<std::int64_t>(std::floor(T_O_B.y / resolution_m));
  adjacency_.resize(id + 1);
  links_of_.resize(id + 1);
  cleared_.resize(id + 1);
  retired_.resize(id + 1, false);
  if (!submaps_.empty()) {
    submaps_.back()->finish();
    const int prev = id - 1;
    graph_.addAnchorAfter(prev, submaps_.back()->anchorOdometry().inverse() * T_O_B);
    addSubmapEdge(prev, id, SubmapEdgeKind::Sequential);
  } else {
    graph_.addAnchor(T_O_B);
  }
  submaps_.push_back(std::make_shared<Submap>(id, T_O_B, cells_per_interval, resolution_m,
                                              roadmap::BinKey{roadmap::binOfCell(cx, cells_per_interval), roadmap::binOfCell(cy, cells_per_interval)}, frame));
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
  if (submaps_.empty()) throw Error("Topology: freeze() before the first advance()");
  Submap& current = *submaps_.back();
  const int cid = current.id();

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
  cleared_[cid].resize(current.vertexCount(), false);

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
  const auto& from_a = adjacency_[a];
  if (std::find(from_a.begin(), from_a.end(), b) != from_a.end()) return;
  edges_.push_back({a, b, kind});
  adjacency_[a].push_back(b);
  adjacency_[b].push_back(a);
}

void Topology::addCrossEdge(const VertexRef& a_in, const VertexRef& b_in) {
  const bool swap = a_in.submap > b_in.submap;
  const VertexRef& a = swap ? b_in : a_in;
  const VertexRef& b = swap ? a_in : b_in;
  SubmapLink* link = nullptr;
  for (std::uint32_t l : links_of_[a.submap])
    if (links_[l].b == b.submap) link = &links_[l];
  if (link == nullptr) {
    const auto index = static_cast<std::uint32_t>(links_.size());
    links_.push_back({a.submap, b.submap, {}});
    links_of_[a.submap].push_back(index);
    links_of_[b.submap].push_back(index);
    link = &links_.back();
  }
  // Submaps hold at most Submap::kMaxVertices vertices, so 16-bit indices suffice.
  link->pairs.emplace_back(static_cast<std::uint16_t>(a.index), static_cast<std::uint16_t>(b.index));
  // The two submaps are joined in the roadmap, so they are neighbours in the topology too.
  addSubmapEdge(a.submap, b.submap, std::abs(a.submap - b.submap) == 1 ? SubmapEdgeKind::Sequential : SubmapEdgeKind::Adjacent);
}

std::shared_ptr<const Submap> Topology::submap(int id) const { return submapRef(id); }

const std::shared_ptr<Submap>& Topology::submapRef(int id) const {
  if (id < 0 || id >= static_cast<int>(submaps_.size()))
    throw Error("Topology: no submap " + std::to_string(id) + " (" + std::to_string(submaps_.size()) + " submaps)");
  return submaps_[id];
}

const std::vector<std::uint32_t>& Topology::linksOf(int id) const {
  submap(id);
  return links_of_[id];
}

std::size_t Topology::crossEdgeCount() const {
  std::size_t n = 0;
  for (const SubmapLink& l : links_) n += l.pairs.size();
  return n;
}

std::vector<int> Topology::neighbours(int id) const {
  submap(id);
  std::vector<int> out = adjacency_[id];
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> Topology::within(int id, int hops, std::vector<int>* hop_counts) const {
  submap(id);
  std::vector<int> out{id};
  if (hop_counts != nullptr) hop_counts->assign(1, 0);
  std::vector<int> frontier{id};
  std::vector<bool> seen(submaps_.size(), false);
  seen[id] = true;
  for (int h = 0; h < hops && !frontier.empty(); ++h) {
    std::vector<int> next;
    for (int s : frontier)
      for (int n : adjacency_[s])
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
  return submaps_[c]->anchorOdometry() * graph_.anchor(c).inverse();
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
  const Submap& old = *submapRef(id);
  if (id == currentId()) throw Error("Topology: the current submap " + std::to_string(id) + " cannot be retired");
  if (retired_[id]) return;
  frozen_vertex_count_ -= old.vertexCount();
  if (!retired_submap_) {
    retired_submap_ =
        std::make_shared<Submap>(-1, Pose2(), old.cellsPerInterval(), old.resolution(), old.originBin(), 0);
    retired_submap_->finish();
  }
  submaps_[id] = retired_submap_;  // holders of the old one keep theirs until they let it go
  std::vector<bool>().swap(cleared_[id]);
  retired_[id] = true;
  ++retired_count_;
  // Its links go; the others keep their order, and every index into links() after one removed moves down
  // (ComponentGraph::retire drops the same entries from its per-link progress).
  if (!links_of_[id].empty()) {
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
    for (auto& list : links_of_) {
      std::size_t n = 0;
      for (std::uint32_t l : list)
        if (new_index[l] != kNoLink) list[n++] = new_index[l];
      list.resize(n);
    }
  }
  std::vector<std::uint32_t>().swap(links_of_[id]);
  pending_.erase(
      std::remove_if(pending_.begin(), pending_.end(), [&](const PendingEdge& e) { return e.frozen.submap == id; }),
      pending_.end());
  loops_.erase(
      std::remove_if(loops_.begin(), loops_.end(), [&](const LoopRecord& l) { return l.from == id || l.to == id; }),
      loops_.end());
  graph_.removeAnchor(id);
}

PoseGraph::Summary Topology::correct() { return graph_.optimize(); }

bool Topology::isFrontier(int id, std::uint32_t index) const {
  const Submap& s = *submapRef(id);  // called per vertex: no shared_ptr copy
  return s.isFrontier(index) && !(index < cleared_[id].size() && cleared_[id][index]);
}

void Topology::clearFrontier(int id, std::uint32_t index) {
  const auto s = submap(id);
  if (index >= s->vertexCount()) return;
  cleared_[id].resize(s->vertexCount(), false);
  cleared_[id][index] = true;
}

std::size_t Topology::frontierCount() const {
  std::size_t n = 0;
  for (const auto& s : submaps_)
    for (std::uint32_t i = 0; i < s->vertexCount(); ++i) n += isFrontier(s->id(), i);
  return n;
}

std::size_t Topology::submapBytes() const {
  std::size_t bytes = submaps_.capacity() * sizeof(std::shared_ptr<Submap>) + links_.capacity() * sizeof(SubmapLink);
  for (const auto& s : submaps_)
    if (s != retired_submap_) bytes += s->memoryBytes();
  if (retired_submap_) bytes += retired_submap_->memoryBytes();
  for (const SubmapLink& l : links_) bytes += l.pairs.capacity() * sizeof(l.pairs[0]);
  return bytes;
}

std::size_t Topology::memoryBytes() const {
  // The stored roadmap (submaps and links), then the rest.
  std::size_t bytes = submapBytes() + sizeof(*this) - sizeof(graph_) + graph_.memoryBytes() +
                      edges_.capacity() * sizeof(SubmapEdge) + loops_.capacity() * sizeof(LoopRecord);
  for (const auto& a : adjacency_) bytes += sizeof(a) + a.capacity() * sizeof(int);
  for (const auto& l : links_of_) bytes += sizeof(l) + l.capacity() * sizeof(std::uint32_t);
  for (const auto& c : cleared_) bytes += sizeof(c) + c.capacity() / 8;
  bytes += retired_.capacity() / 8;
  bytes += pending_.capacity() * sizeof(PendingEdge) + frozen_now_.capacity() * sizeof(frozen_now_[0]);
  for (const LoopRecord& l : loops_) bytes += l.reason.capacity();
  return bytes;
}

}  // namespace hitmap::topology
