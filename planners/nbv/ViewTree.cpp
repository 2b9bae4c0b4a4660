#include "hitmap/planners/nbv/ViewTree.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hitmap/planners/common/GridSearch.h"

namespace hitmap::planners {

void ViewTree::reset(const Vec2& root, const Vec2& root_check) {
  nodes_.clear();
  Node r;
  r.p_O = root;
  nodes_.push_back(r);
  root_check_O_ = root_check;
}

int ViewTree::add(const Node& n) {
  nodes_.push_back(n);
  return static_cast<int>(nodes_.size()) - 1;
}

int ViewTree::nearest(const Vec2& q) const {
  int best = -1;
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const double d = (nodes_[i].p_O - q).squaredNorm();
    if (d < bd) {
      bd = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

void ViewTree::near(const Vec2& q, double radius_m, std::vector<int>& out) const {
  out.clear();
  const double r2 = radius_m * radius_m;
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    if ((nodes_[i].p_O - q).squaredNorm() <= r2) out.push_back(static_cast<int>(i));
}

Vec2 ViewTree::steer(const Vec2& from, const Vec2& q, double max_m) {
  const Vec2 d = q - from;
  const double n = d.norm();
  return n <= max_m ? q : Vec2(from + d * (max_m / n));
}

bool ViewTree::edgeFree(const map::OccupancyGrid& m, map::FreeMask mask, int from, const Vec2& q, double overshoot_m) const {
  const Vec2 a = from == 0 ? root_check_O_ : nodes_[static_cast<std::size_t>(from)].p_O;
  const Vec2 d = q - nodes_[static_cast<std::size_t>(from)].p_O;
  const double n = d.norm();
  if (!(n > 1e-9)) return false;
  if (!map::segmentIsFree(m, a, q, mask)) return false;
  return overshoot_m <= 0.0 || map::segmentIsFree(m, q, q + d * (overshoot_m / n), mask);
}

Vec2 ViewTree::sampleDisc(Rng& rng, const Vec2& c, double radius_m) {
  const double r = radius_m * std::sqrt(rng.uniform01());
  const double t = rng.uniform(-3.14159265358979323846, 3.14159265358979323846);
  return c + Vec2(r * std::cos(t), r * std::sin(t));
}

std::vector<int> ViewTree::branch(int i) const {
  std::vector<int> b;
  for (int k = i; k >= 0; k = nodes_[static_cast<std::size_t>(k)].parent) b.push_back(k);
  std::reverse(b.begin(), b.end());
  return b;
}

bool rootCheckPoint(const map::OccupancyGrid& m, map::FreeMask mask, const Vec2& robot, double radius_m, Vec2& out) {
  out = robot;
  if (m.isFree(robot, mask)) return true;
  const std::int64_t c = GridSearch::nearestFreeCell(m, mask, robot, radius_m);
  if (c < 0) return false;
  out = m.grid.cellCenter(static_cast<int>(c % m.grid.size), static_cast<int>(c / m.grid.size));
  return true;
}

bool executionDone(const map::OccupancyGrid& m, map::FreeMask mask, const Vec2& robot, const std::vector<Vec2>& path,
                   const ControlFeedback& last, int frames, int max_frames, double tolerance_m) {
  return path.empty() || (robot - path.back()).norm() <= tolerance_m || last.status == ControlFeedback::Status::Reached ||
         last.status == ControlFeedback::Status::Blocked || frames > max_frames || !m.isFree(path.back(), mask);
}

int growTree(ViewTree& tree, Rng& rng, const map::OccupancyGrid& m, const Vec2& centre, std::vector<Vec2>& kept,
             const TreeGrowth& g, const std::function<int(int, const Vec2&)>& add) {
  int best = -1;
  auto tryAdd = [&](const Vec2& q) {
    const int n = tree.nearest(q);
    const int i = add(n, ViewTree::steer(tree[static_cast<std::size_t>(n)].p_O, q, g.extension_m));
    if (i >= 0 && (best < 0 || tree[static_cast<std::size_t>(i)].score > tree[static_cast<std::size_t>(best)].score))
      best = i;
  };
  for (const Vec2& q : kept) tryAdd(q);
  kept.clear();
  int ix = 0, iy = 0;
  for (int s = 0; s < g.max_samples && static_cast<int>(tree.size()) <= g.max_nodes; ++s) {
    if (static_cast<int>(tree.size()) > g.min_nodes && best >= 0 &&
        tree[static_cast<std::size_t>(best)].score > g.zero_gain)
      break;
    const Vec2 q = ViewTree::sampleDisc(rng, centre, g.sample_radius_m);
    if (m.grid.cellOf(q, ix, iy)) tryAdd(q);
  }
  return best;
}

std::vector<Vec2> takeFirstEdge(const ViewTree& tree, int best, const Vec2& robot, std::vector<Vec2>& kept) {
  const std::vector<int> b = tree.branch(best);
  for (std::size_t k = 2; k < b.size(); ++k) kept.push_back(tree[static_cast<std::size_t>(b[k])].p_O);
  return {robot, tree[static_cast<std::size_t>(b.size() > 1 ? b[1] : b[0])].p_O};
}

std::vector<Vec2> GoalCheck::pathToGoal(GridSearch& search, const map::OccupancyGrid& m, const Vec2& robot,
                                        const Vec2& goal, double start_radius_m, bool executing, int period) {
  if ((executing && ++age_ < period) || !m.isFree(goal, map::FreeMask::Strict)) return {};
  age_ = 0;
  return search.shortestPath(m, map::FreeMask::Strict, robot, goal, start_radius_m);
}

}  // namespace hitmap::planners
