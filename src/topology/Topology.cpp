#include "hitmap/topology/Topology.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hitmap/common/Error.h"

namespace hitmap::topology {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

const Topology::Params& validated(const Topology::Params& p) {
  if (!std::isfinite(p.submap_interval_m) || p.submap_interval_m <= 0.0)
    throw Error("Topology: submap_interval_m must be finite and > 0, got " + num(p.submap_interval_m));
  if (!std::isfinite(p.rejected_loop_sigma_scale) || p.rejected_loop_sigma_scale <= 0.0)
    throw Error("Topology: rejected_loop_sigma_scale must be finite and > 0, got " + num(p.rejected_loop_sigma_scale));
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
  auto binOf = [&](std::int64_t c) {
    const std::int64_t k = cells_per_interval, h = k / 2, a = c + h;
    return static_cast<std::int32_t>(a >= 0 ? a / k : -((-a + k - 1) / k));
  };
  adjacency_.resize(id + 1);
  cross_by_submap_.resize(id + 1);
  cleared_.resize(id + 1);
  if (!submaps_.empty()) {
    submaps_.back()->finish();
    const int prev = id - 1;
    graph_.addAnchorAfter(prev, submaps_.back()->anchorOdometry().inverse() * T_O_B);
    addSubmapEdge(prev, id, SubmapEdgeKind::Sequential);
  } else {
    graph_.addAnchor(T_O_B);
  }
  submaps_.push_back(std::make_shared<Submap>(id, T_O_B, cells_per_interval, resolution_m,
                                              roadmap::BinKey{binOf(cx), binOf(cy)}, frame));
  travelled_m_ = 0.0;
  return true;
}

void Topology::freeze(const roadmap::RoadmapUpdate& update) {
  for (std::uint32_t uid : update.removed_uids) pending_.erase(uid);
  if (update.leaving_vertices.empty()) return;
  if (submaps_.empty()) throw Error("Topology: freeze() before the first advance()");
  Submap& current = *submaps_.back();
  const int cid = current.id();

  frozen_now_.clear();
  for (const roadmap::RoadmapVertex& v : update.leaving_vertices)
    frozen_now_[v.uid] = VertexRef{cid, current.addVertex(v)};
  cleared_[cid].resize(current.vertexCount(), false);

  for (const roadmap::RoadmapEdge& e : update.leaving_edges) {
    auto fa = frozen_now_.find(e.a), fb = frozen_now_.find(e.b);
    if (fa != frozen_now_.end() && fb != frozen_now_.end()) {
      current.addEdge(fa->second.index, fb->second.index);
    } else if (fa != frozen_now_.end()) {
      pending_[e.b].push_back(fa->second);
    } else if (fb != frozen_now_.end()) {
      pending_[e.a].push_back(fb->second);
    }
  }
  // Edges that waited for these vertices to freeze.
  for (const roadmap::RoadmapVertex& v : update.leaving_vertices) {
    const VertexRef ref = frozen_now_.at(v.uid);
    auto it = pending_.find(v.uid);
    if (it == pending_.end()) continue;
    for (const VertexRef& other : it->second) {
      if (other.submap == cid) {
        current.addEdge(other.index, ref.index);
      } else {
        addCrossEdge(other, ref);
      }
    }
    pending_.erase(it);
  }
}

void Topology::addSubmapEdge(int a, int b, SubmapEdgeKind kind) {
  if (a == b) return;
  if (a > b) std::swap(a, b);
  for (const SubmapEdge& e : edges_)
    if (e.a == a && e.b == b) return;  // one edge per pair: a loop between neighbours adds nothing
  edges_.push_back({a, b, kind});
  adjacency_[a].push_back(b);
  adjacency_[b].push_back(a);
}

void Topology::addCrossEdge(const VertexRef& a, const VertexRef& b) {
  const auto index = static_cast<std::uint32_t>(cross_edges_.size());
  cross_edges_.push_back({a, b});
  cross_by_submap_[a.submap].push_back(index);
  cross_by_submap_[b.submap].push_back(index);
  // The two submaps are joined in the roadmap, so they are neighbours in the topology too.
  addSubmapEdge(a.submap, b.submap, std::abs(a.submap - b.submap) == 1 ? SubmapEdgeKind::Sequential : SubmapEdgeKind::Adjacent);
}

std::shared_ptr<const Submap> Topology::submap(int id) const {
  if (id < 0 || id >= static_cast<int>(submaps_.size()))
    throw Error("Topology: no submap " + std::to_string(id) + " (" + std::to_string(submaps_.size()) + " submaps)");
  return submaps_[id];
}

const std::vector<std::uint32_t>& Topology::crossEdgesOf(int id) const {
  submap(id);
  return cross_by_submap_[id];
}

std::vector<int> Topology::neighbours(int id) const {
  submap(id);
  std::vector<int> out = adjacency_[id];
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> Topology::within(int id, int hops) const {
  submap(id);
  std::vector<int> out{id};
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
    frontier.swap(next);
  }
  return out;
}

Pose2 Topology::anchorInOdometry(int id) const {
  submap(id);
  const int c = currentId();
  return submaps_[c]->anchorOdometry() * graph_.anchor(c).inverse() * graph_.anchor(id);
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
  loops_.push_back(record);
  graph_.addLoop(record.from, record.to, T_from_current, record.accepted ? 1.0 : params_.rejected_loop_sigma_scale);
  if (!record.accepted) return;
  addSubmapEdge(record.from, record.to, SubmapEdgeKind::Loop);
  for (const CrossEdge& e : connections) {
    if (e.a.isLive() == e.b.isLive())
      throw Error("Topology: a loop connection joins a frozen vertex and a live one");
    const VertexRef& live = e.a.isLive() ? e.a : e.b;
    const VertexRef& frozen = e.a.isLive() ? e.b : e.a;
    pending_[live.index].push_back(frozen);
  }
}

PoseGraph::Summary Topology::correct() { return graph_.optimize(); }

bool Topology::isFrontier(int id, std::uint32_t index) const {
  const auto s = submap(id);
  return s->isFrontier(index) && !(index < cleared_[id].size() && cleared_[id][index]);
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

std::size_t Topology::memoryBytes() const {
  std::size_t bytes = sizeof(*this) + graph_.memoryBytes() + edges_.capacity() * sizeof(SubmapEdge) +
                      cross_edges_.capacity() * sizeof(CrossEdge) + loops_.capacity() * sizeof(LoopRecord) +
                      submaps_.capacity() * sizeof(std::shared_ptr<Submap>);
  for (const auto& s : submaps_) bytes += s->memoryBytes();
  for (const auto& a : adjacency_) bytes += sizeof(a) + a.capacity() * sizeof(int);
  for (const auto& c : cross_by_submap_) bytes += sizeof(c) + c.capacity() * sizeof(std::uint32_t);
  for (const auto& c : cleared_) bytes += sizeof(c) + c.capacity() / 8;
  for (const auto& [uid, refs] : pending_) bytes += 2 * sizeof(void*) + sizeof(uid) + sizeof(refs) + refs.capacity() * sizeof(VertexRef);
  bytes += pending_.bucket_count() * sizeof(void*);
  for (const LoopRecord& l : loops_) bytes += l.reason.capacity();
  return bytes;
}

}  // namespace hitmap::topology
