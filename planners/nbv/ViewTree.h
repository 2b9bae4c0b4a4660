#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "hitmap/common/Rng.h"
#include "hitmap/common/Types.h"
#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/planners/ExplorationPlanner.h"
#include "hitmap/planners/common/GridSearch.h"
#include "hitmap/planners/common/MotionWatch.h"

namespace hitmap::planners {

// The planar tree the nbv and aep planners grow in known free space: nodes at positions with a view yaw, the
// path length from the root (cost), their view gain and their branch score. Edges are valid when the segment,
// extended by an overshoot past the new node, is free in the given mask (map::segmentIsFree). The root may stand
// where the robot is but the mask is not free (inside an inflated margin, or in the camera's blind zone at the
// start): its edges are then checked from `root_check`, the nearest free cell.
//
// Life cycle: reset() per planning step, then grow with add(); a value, not thread-safe.
class ViewTree {
 public:
  struct Node {
    Vec2 p_O = Vec2::Zero();
    double yaw_rad = 0.0;
    int parent = -1;
    double cost_m = 0.0;   // path length from the root
    double gain = 0.0;     // view gain (cells)
    double score = 0.0;    // accumulated along the branch
  };

  void reset(const Vec2& root_O, const Vec2& root_check_O);
  const std::vector<Node>& nodes() const { return nodes_; }
  std::size_t size() const { return nodes_.size(); }
  const Node& operator[](std::size_t i) const { return nodes_[i]; }
  int add(const Node& n);

  int nearest(const Vec2& q) const;
  // Nodes within radius of q.
  void near(const Vec2& q, double radius_m, std::vector<int>& out) const;
  // q moved towards from `from` to at most max_m away.
  static Vec2 steer(const Vec2& from, const Vec2& q, double max_m);
  // The edge from node `from` to q is free in mask, including overshoot_m past q along the edge.
  bool edgeFree(const map::OccupancyGrid& map, map::FreeMask mask, int from, const Vec2& q, double overshoot_m) const;
  // Uniform in the disc of radius_m around c.
  static Vec2 sampleDisc(Rng& rng, const Vec2& c, double radius_m);
  // Node indices from the root to i.
  std::vector<int> branch(int i) const;

  std::size_t memoryBytes() const { return nodes_.capacity() * sizeof(Node); }

 private:
  std::vector<Node> nodes_;
  Vec2 root_check_O_ = Vec2::Zero();
};

// How one planning step grows a tree (NBVP's and AEP's loop): first towards the points of the last best branch's
// remainder (`kept`, emptied; the receding horizon), then towards uniform samples in the disc of sample_radius_m
// around `centre` that fall inside the map's window, each steered to extension_m from its nearest node. It stops
// after max_samples samples, at more than max_nodes nodes, or past min_nodes once the best score exceeds zero_gain.
struct TreeGrowth {
  int min_nodes = 15;
  int max_nodes = 200;
  int max_samples = 4000;
  double zero_gain = 0.0;
  double sample_radius_m = 6.0;
  double extension_m = 1.0;
};
// `add(nearest, q)` tries to add a node at q (near node `nearest`) and returns its index, or -1 when it does not.
// Returns the node with the best score, or -1 when none was added.
int growTree(ViewTree& tree, Rng& rng, const map::OccupancyGrid& map, const Vec2& centre, std::vector<Vec2>& kept,
             const TreeGrowth& growth, const std::function<int(int nearest, const Vec2& q)>& add);
// The path the robot executes for the branch to `best`: its first edge, from the robot. The rest of the branch
// (beyond the first edge's end) is appended to `kept` for the next tree.
std::vector<Vec2> takeFirstEdge(const ViewTree& tree, int best, const Vec2& robot_O, std::vector<Vec2>& kept);

// The view planners head for the goal once known free space (FreeMask::Strict) joins the robot to it. A failing
// A* searches everything known, so while a path is being followed it is tried only every `period` frames.
class GoalCheck {
 public:
  // The path to the goal, or empty when it is not due, the goal is not known free, or there is no path.
  std::vector<Vec2> pathToGoal(GridSearch& search, const map::OccupancyGrid& map, const Vec2& robot_O,
                               const Vec2& goal_O, double start_radius_m, bool executing, int period);
  void reset() { age_ = 0; }

 private:
  int age_ = 0;
};

// Where a tree rooted at the robot checks its edges from: the robot when its cell is free in mask, else the centre
// of the nearest free cell within radius_m. False when there is none.
bool rootCheckPoint(const map::OccupancyGrid& map, map::FreeMask mask, const Vec2& robot_O, double radius_m,
                    Vec2& out_O);

// A path being executed (an edge of a tree, a way back, a path to a cached node) is done when the robot is within
// tolerance_m of its end, the controller reported Reached or Blocked for it, it has been followed for more than
// max_frames, or its end is no longer free in mask.
bool executionDone(const map::OccupancyGrid& map, map::FreeMask mask, const Vec2& robot_O, const std::vector<Vec2>& path_O,
                   const ControlFeedback& last, int frames, int max_frames, double tolerance_m);

}  // namespace hitmap::planners
