#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/roadmap/Roadmap.h"
#include "hitmap/topology/PoseGraph.h"
#include "hitmap/topology/Submap.h"

namespace hitmap::topology {

// A roadmap vertex wherever it lives: vertex `index` of submap `submap`, or the live vertex with uid `index`
// (submap == kLive).
struct VertexRef {
  static constexpr std::int32_t kLive = -1;
  std::int32_t submap = kLive;
  std::uint32_t index = 0;
  bool isLive() const { return submap == kLive; }
  bool operator==(const VertexRef& o) const { return submap == o.submap && index == o.index; }
};

// Sequential: consecutive submaps; Loop: a validated loop; Adjacent: other submaps that roadmap edges join
// (a vertex frozen into one while its neighbour, still live, later froze into another); Bridged: two submaps
// whose only connection was a submap since retired (Topology::retire).
enum class SubmapEdgeKind : std::uint8_t { Sequential = 0, Loop = 1, Adjacent = 2, Bridged = 3 };

// A global edge of the topology: submaps a < b are joined.
struct SubmapEdge {
  int a = 0, b = 0;
  SubmapEdgeKind kind = SubmapEdgeKind::Sequential;
};

// An edge from a frozen vertex to a live one, kept until the live one freezes too (or vanishes).
struct PendingEdge {
  std::uint32_t live_uid = 0;
  VertexRef frozen;
};

// A roadmap edge between two vertices, for loop connections (one end frozen, one live).
struct CrossEdge {
  VertexRef a, b;
};

// The roadmap edges between two frozen submaps a < b (the paper's incremental edges, Fig. 3): pairs of
// (vertex index in a, vertex index in b), 4 bytes an edge.
struct SubmapLink {
  int a = 0, b = 0;
  std::vector<std::pair<std::uint16_t, std::uint16_t>> pairs;
};

// What became of one loop candidate.
struct LoopRecord {
  int from = -1, to = -1;        // the candidate's submap and the current one
  std::uint32_t frame = 0;
  bool accepted = false;
  int connections = 0;           // vertex pairs the validator connected
  std::string reason;            // why it was rejected (empty when accepted)
};

// The global layer of HiTMap (DESIGN 5.5): submaps as vertices, sequential and loop edges, the roadmap
// edges that cross submaps, and the SE2 pose graph over the anchors.
//
// Frames: O is the odometry frame (the local map's), G the pose graph's (G = O until the first correction).
// Submap i keeps its anchor T_O_Mi from creation; the graph holds the estimate T_G_Mi. The live window is
// tied to the current submap c, whose vertices and the live ones must stay consistent, so a submap's vertices
// are placed in O by T_O_Mi(now) = T_O_Mc * T_G_Mc^-1 * T_G_Mi. A correction changes T_G_* only: every vertex
// moves rigidly with its anchor, and the current submap (and with it the live window) does not move in O.
//
// Life cycle (one frame, called by the HiTMap facade): advance() with the odometry pose (starts submap 0 on
// the first call, a new one after every submap_interval_m of travel; the previous one is then frozen), then
// freeze() with the roadmap's update of the same frame. Loops: addLoop() for every candidate, correct() to
// solve the pose graph. Frozen submaps are handed out as shared_ptr<const Submap> and never change.
class Topology {
 public:
  struct Params {
    double submap_interval_m = 5.0;  // travel between submaps (paper: sim 5, real 10)
    // A rejected loop candidate still constrains the poses (its relative pose is measured), trusted this
    // many times less than an accepted one (its sigmas are multiplied by it).
    double rejected_loop_sigma_scale = 3.0;
    PoseGraph::Params pose_graph;
  };

  explicit Topology(const Params& params);  // throws hitmap::Error for a non-positive interval

  const Params& params() const { return params_; }

  // Adds the travel from the last pose; starts a submap when due. Returns true when one was started.
  // k and resolution_m are the roadmap's lattice (for the submap's compact storage).
  bool advance(const Pose2& T_O_B, std::uint32_t frame, int cells_per_interval, double resolution_m);
  // Freezes the roadmap's leaving vertices into the current submap, their edges into it or into cross edges,
  // and keeps edges to still-live vertices as pending until those freeze (or vanish: removed_uids).
  void freeze(const roadmap::RoadmapUpdate& update);

  int currentId() const { return static_cast<int>(slot_.size()) - 1; }
  std::size_t submapCount() const { return slot_.size(); }                // every id ever started, the retired ones too
  std::size_t frozenVertexCount() const { return frozen_vertex_count_; }  // over all submaps
  std::shared_ptr<const Submap> submap(int id) const;
  const std::vector<SubmapEdge>& edges() const { return edges_; }
  // Submaps joined to id by a topology edge.
  std::vector<int> neighbours(int id) const;
  // Submaps within hops topology edges of id, id first, then by hop count and id; hop_counts (when given): the hop
  // count of each, in the same order.
  std::vector<int> within(int id, int hops, std::vector<int>* hop_counts = nullptr) const;
  const std::vector<SubmapLink>& links() const { return links_; }
  // Indices into links() of the links of submap id (valid until the next retire(), which removes links).
  const std::vector<std::uint32_t>& linksOf(int id) const;
  std::size_t crossEdgeCount() const;  // roadmap edges between frozen submaps, over all links
  // Edges from frozen vertices to live ones, sorted by live uid.
  const std::vector<PendingEdge>& pendingEdges() const { return pending_; }
  bool hasPending(std::uint32_t live_uid) const;

  // T_O_Mi as the local map sees it now (see the class comment), and the pose graph's estimate T_G_Mi.
  Pose2 anchorInOdometry(int id) const;
  // T_O_G: anchorInOdometry(id) == odometryFromGraph() * anchorEstimate(id), for many ids at once.
  Pose2 odometryFromGraph() const;
  const Pose2& anchorEstimate(int id) const { return graph_.anchor(id); }
  // A frozen vertex's position in O now.
  Vec2 positionInOdometry(int submap, std::uint32_t index) const;

  // Records a loop candidate between submap `from` and the current one, measured T_from_current, and adds its
  // constraint to the pose graph (a rejected one with rejected_loop_sigma_scale); an accepted one also
  // adds a topology edge and the given vertex connections as cross/pending edges (throws hitmap::Error, and
  // changes nothing, for a loop from a retired submap or a connection into one).
  void addLoop(const LoopRecord& record, const Pose2& T_from_current, const std::vector<CrossEdge>& connections);
  // The records of the loops handled, in order, but for those of retired submaps (dropped with them); the counts
  // below take in every loop ever handled.
  const std::vector<LoopRecord>& loops() const { return loops_; }
  std::size_t loopsAccepted() const { return loops_accepted_; }
  std::size_t loopsRejected() const { return loops_rejected_; }
  // Solves the pose graph (anchors only).
  PoseGraph::Summary correct();
  const PoseGraph& poseGraph() const { return graph_; }

  // Retires a frozen submap whose place a later pass has mapped again (HiTMap::Params::retire_covered): its
  // vertices, edges, links, frontier flags and loop records are dropped (submap(id) is then one empty submap, the
  // same for every retired id: id -1, the lattice of the others, no anchor - that is anchorInOdometry's), and its
  // anchor is held fixed in the pose graph where the last correction put it (PoseGraph::removeAnchor: its edges to
  // anchors still solved stay, those to other retired ones go). Its topology edges go too. A neighbour that then no
  // longer reaches the newest of its neighbours is joined to that one by a Bridged edge (a submap left out as
  // covered may be joined to the others through this one alone): every two submaps joined before, by any number of
  // hops, stay joined; the hop counts are those of the edges left, with the Bridged ones. Pending edges from its
  // vertices are dropped; none are added later. What stays of a retired id is its slot number and its anchor
  // (about 30 bytes), so a robot that drives past the same places for good keeps a bounded store. Throws
  // hitmap::Error for the current submap or an unknown id; retiring one twice does nothing.
  void retire(int id);
  bool isRetired(int id) const {
    return id >= 0 && static_cast<std::size_t>(id) < slot_.size() && slot_[id] == kRetiredSlot;
  }
  std::size_t retiredCount() const { return retired_count_; }

  // Frontier bookkeeping on frozen vertices: cleared flags live here, not in the immutable submaps.
  bool isFrontier(int submap, std::uint32_t index) const;
  void clearFrontier(int submap, std::uint32_t index);
  std::size_t frontierCount() const;  // frozen frontier vertices not cleared

  // Bytes of the stored layer (submaps, cross and pending edges, loops, pose graph, scratch).
  std::size_t memoryBytes() const;
  // Bytes of the stored roadmap alone: the submaps and the links between them.
  std::size_t submapBytes() const;

 private:
  // What a submap not retired holds. Entries live in a pool: retiring a submap frees its entry for the next one.
  struct Entry {
    std::shared_ptr<Submap> submap;
    std::vector<int> adjacency;           // its neighbours
    std::vector<std::uint32_t> links_of;  // indices into links_
    std::vector<bool> cleared;            // per vertex: frontier cleared
  };
  static constexpr std::uint32_t kRetiredSlot = 0xffffffffu;

  const std::shared_ptr<Submap>& submapRef(int id) const;  // throws for an unknown id
  Entry& entry(int id);                  // throws for a retired id (a caller's bug: nothing is added to one)
  bool reaches(int from, int to) const;  // by topology edges, any number of hops
  void addSubmapEdge(int a, int b, SubmapEdgeKind kind);
  void addCrossEdge(const VertexRef& a, const VertexRef& b);
  void addPending(std::uint32_t live_uid, const VertexRef& frozen);
  std::pair<std::vector<PendingEdge>::iterator, std::vector<PendingEdge>::iterator> pendingOf(std::uint32_t uid);

  static constexpr std::uint32_t kNoLink = 0xffffffffu;

  Params params_;
  std::vector<std::uint32_t> slot_;  // per submap id: its entry in entries_, or kRetiredSlot
  std::vector<Entry> entries_;
  std::vector<std::uint32_t> free_entries_;  // entries of retired submaps, for the next ones
  std::vector<SubmapEdge> edges_;
  std::vector<SubmapLink> links_;
  std::vector<PendingEdge> pending_;  // sorted by live_uid
  std::vector<LoopRecord> loops_;
  std::size_t loops_accepted_ = 0, loops_rejected_ = 0;
  std::shared_ptr<Submap> retired_submap_;  // the empty submap every retired id hands out
  std::size_t retired_count_ = 0;
  PoseGraph graph_;
  Pose2 last_pose_;
  bool has_pose_ = false;
  double travelled_m_ = 0.0;  // since the current submap started
  std::size_t frozen_vertex_count_ = 0;
  // Scratch of freeze(): (leaving uid, its index in the current submap), sorted by uid.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> frozen_now_;
};

}  // namespace hitmap::topology
