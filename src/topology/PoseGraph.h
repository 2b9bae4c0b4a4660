#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "hitmap/common/Pose2.h"

namespace hitmap::topology {

// SE2 pose graph over submap anchors T_O_M (DESIGN 5.5, pose correction). Vertices are anchors, edges are
// relative-pose constraints T_from_to: odometry between consecutive anchors, and one loop edge per place
// recognition candidate, accepted or not (a candidate through a wall is a false traversability link but
// a true relative pose). optimize() solves the graph with Ceres and moves the anchors only; submap
// contents live in their anchor frames and move with them, so a correction costs O(submaps + edges),
// never O(explored area) or O(observations).
//
// Residual of an edge (Ceres' slam/pose_graph_2d formulation): the measured T_from_to against
// T_O_from^-1 * T_O_to, in the `from` frame, x and y divided by sigma_xy, yaw (wrapped) by sigma_yaw. Loop
// edges go through a robust loss (Params::loop_loss): place recognition can be wrong, and one wrong loop
// under a quadratic cost bends the whole graph. A redescending loss (Cauchy) is non-convex and the warm
// start is the drifted odometry, where a true loop may be hundreds of sigmas off: solved once at a
// 1-sigma scale, Cauchy leaves the true loops open (PoseGraphTest). The loss is therefore annealed: stage
// k of n uses loop_loss_scale * factor^(n-1-k), the last stage loop_loss_scale. The defaults (8, 4, 2, 1
// sigmas) closed the true loops and rejected a 10 m wrong loop in all of 360 drifted campus runs (12 seeds,
// 30 wrong loops each); starting quadratic-like (512 sigmas) let the wrong loop pull first and win in 80 of
// them. Huber is convex: it bounds a wrong loop's pull but never rejects it.
// Warm-started after an earlier optimize(), the loops added since then decide where annealing starts: the
// first stage whose scale, times 3, covers their largest residual, so a new loop that already fits costs the
// final stage alone (4 iterations, 13.6 ms with 1000 anchors in bench_pose_graph). Jacobians are analytic.
//
// Life cycle: created empty with Params; addAnchor*() when a submap is started (anchor 0, the first, is
// held fixed and defines the frame), addOdometry() / addLoop() as constraints arrive, optimize() when
// the caller wants a correction (warm-started from the current estimates; the edges stay), removeAnchor() for
// a submap retired. Anchors added after a correction should come from addAnchorAfter(), so that they start in
// the corrected frame.
class PoseGraph {
 public:
  enum class RobustLoss { kNone, kHuber, kCauchy };

  struct Params {
    // Odometry edge standard deviations (per edge, before the edge's own sigma_scale).
    double odometry_sigma_xy_m = 0.1;
    double odometry_sigma_yaw_rad = 0.02;
    // Loop edge standard deviations (the place recognizer's relative pose accuracy).
    double loop_sigma_xy_m = 0.2;
    double loop_sigma_yaw_rad = 0.05;
    // Robust loss on loop edges; its scale is in sigmas of the whitened residual (a loop residual of
    // loop_loss_scale sigmas is where the loss starts to bend away from quadratic).
    RobustLoss loop_loss = RobustLoss::kCauchy;
    double loop_loss_scale = 1.0;
    // Annealing of the loop loss scale: stages >= 1 (1 = solve once at loop_loss_scale), factor > 1.
    int loss_annealing_stages = 4;
    double loss_annealing_factor = 2.0;
    // Solver limits, per stage.
    int max_iterations = 100;
    double function_tolerance = 1e-6;
    double gradient_tolerance = 1e-10;
    double parameter_tolerance = 1e-8;
  };

  enum class EdgeKind { kOdometry, kLoop };

  struct Edge {
    EdgeKind kind = EdgeKind::kOdometry;
    int from = -1;
    int to = -1;
    Pose2 T_from_to;
    double sigma_scale = 1.0;  // multiplies both sigmas of the edge's kind
  };

  struct Summary {
    bool converged = false;     // every stage ended by a tolerance (not by max_iterations or a failure)
    int iterations = 0;         // over all stages
    int stages = 0;             // solver runs (0: nothing to optimise)
    double initial_cost = 0.0;  // Ceres cost (0.5 * sum of rho(squared whitened residuals)) before ...
    double final_cost = 0.0;    // ... and after, both with the final loss scale
    double solve_time_ms = 0.0;
    std::string message;  // Ceres' report of the last stage
  };

  PoseGraph();
  // Throws hitmap::Error naming a bad parameter.
  explicit PoseGraph(const Params& params);

  const Params& params() const { return params_; }

  // Adds an anchor with its initial estimate; returns its id (0, 1, 2, ...). Anchor 0 is held fixed.
  int addAnchor(const Pose2& T_O_M_initial);
  // Adds an anchor at anchor(from) * T_from_new and the odometry edge from -> new; returns the new id.
  int addAnchorAfter(int from, const Pose2& T_from_new, double sigma_scale = 1.0);
  void addOdometry(int from, int to, const Pose2& T_from_to, double sigma_scale = 1.0);
  // sigma_scale > 1 trusts the loop less (for example a candidate that loop validation rejected).
  void addLoop(int from, int to, const Pose2& T_from_to, double sigma_scale = 1.0);

  // Solves the graph from the current estimates and writes the result back into the anchors.
  Summary optimize();

  std::size_t anchorCount() const { return anchors_.size(); }
  const Pose2& anchor(int id) const;
  const std::vector<Pose2>& anchors() const { return anchors_; }
  // Overrides an estimate (anchor 0 too: it is held fixed at whatever it holds when optimize() runs).
  void setAnchor(int id, const Pose2& T_O_M);

  // Takes an anchor out of the graph for good (Topology::retire: its submap's place is mapped again by a later
  // pass): from now on it is held fixed at its estimate, an edge between it and another removed anchor goes, and
  // an edge to an anchor left stays, conditioning that one on this one's estimate. So the edges stay bounded by the
  // anchors left (each keeps its own, its odometry neighbours' and the loops met since), and solving again right
  // after a correction leaves every anchor where it is: with the removed ones fixed where the graph put them, the
  // others were already at their best. What goes is the removed anchors' freedom to move again, so that later
  // loops correct the anchors left against the earlier passes as they were solved. No new edge may name a removed
  // anchor. Removing one twice does nothing.
  void removeAnchor(int id);
  bool isRemoved(int id) const;
  const std::vector<Edge>& edges() const { return edges_; }
  std::size_t loopCount() const { return loop_count_; }

  // Bytes held (container capacities).
  std::size_t memoryBytes() const;

  static RobustLoss parseRobustLoss(const std::string& name);  // none | huber | cauchy
  static std::string robustLossName(RobustLoss loss);

 private:
  void checkId(int id, const char* what, const char* function) const;
  void addEdge(EdgeKind kind, int from, int to, const Pose2& T_from_to, double sigma_scale, const char* function);

  Params params_;
  std::vector<Pose2> anchors_;
  std::vector<bool> removed_;  // per anchor
  std::vector<Edge> edges_;
  std::size_t loop_count_ = 0;
  std::size_t annealed_edges_ = 0;  // edges_ that the last optimize() saw
};

}  // namespace hitmap::topology
