#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/io/ParamTable.h"
#include "hitmap/map/Inflation.h"
#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/planners/aep/AepPlanner.h"
#include "hitmap/planners/nbv/NbvPlanner.h"
#include "hitmap/planners/nbv/ViewGain.h"
#include "hitmap/world/WorldLoader.h"
#include "support/NavigationConfig.h"

using hitmap::Pose2;
using hitmap::Vec2;
using hitmap::map::CellClass;
using hitmap::map::FreeMask;
using hitmap::map::OccupancyGrid;
using hitmap::planners::AepPlanner;
using hitmap::planners::ControlFeedback;
using hitmap::planners::NbvPlanner;
using hitmap::planners::ViewGainParams;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A 20 x 20 m map at 0.1 m with its origin at (0, 0); classOf(x, y) of each cell centre.
OccupancyGrid makeMap(const std::function<CellClass(double, double)>& classOf) {
  hitmap::map::WindowGrid g;
  g.size = 200;
  g.resolution_m = 0.1;
  g.origin_O = Vec2::Zero();
  std::vector<CellClass> classes(g.cellCount());
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      const Vec2 c = g.cellCenter(ix, iy);
      classes[g.index(ix, iy)] = classOf(c.x(), c.y());
    }
  hitmap::map::Inflation::Params ip;
  ip.robot_radius_m = 0.27;
  hitmap::map::Inflation inflation(ip);
  inflation.update(g, classes);
  OccupancyGrid out;
  hitmap::map::makeOccupancyGrid(classes, inflation, out);
  return out;
}

bool in(double v, double lo, double hi) { return v >= lo && v < hi; }

// Known ground everywhere but a 1 x 1 m unknown square (100 cells) 2 m ahead of (5, 10).
CellClass squareAhead(double x, double y) {
  return in(x, 7.0, 8.0) && in(y, 9.5, 10.5) ? CellClass::Unknown : CellClass::Traversable;
}

ViewGainParams camera() { return hitmap::planners::viewGainParams(5.0, 0.4, 77.0); }

}  // namespace

TEST(ViewGain, CountsTheUnknownCellsInTheFieldOfView) {
  const OccupancyGrid m = makeMap(squareAhead);
  EXPECT_NEAR(hitmap::planners::viewGain(m, Vec2(5.0, 10.0), 0.0, camera()), 100.0, 2.0);
  // Facing away, or from beyond the range (the square's near side 5.5 m away), nothing.
  EXPECT_NEAR(hitmap::planners::viewGain(m, Vec2(5.0, 10.0), kPi, camera()), 0.0, 1e-9);
  EXPECT_NEAR(hitmap::planners::viewGain(m, Vec2(1.5, 10.0), 0.0, camera()), 0.0, 1e-9);
  // Turned by 60 deg the square lies outside the +-38.5 deg fan.
  EXPECT_NEAR(hitmap::planners::viewGain(m, Vec2(5.0, 10.0), kPi / 3.0, camera()), 0.0, 1e-9);
}

TEST(ViewGain, AFullyUnknownMapGivesTheFansArea) {
  const OccupancyGrid m = makeMap([](double, double) { return CellClass::Unknown; });
  // 0.5 * hfov * (5^2 - 0.4^2) m^2 in 0.01 m^2 cells; outside the window counts as unknown too.
  const double expected = 0.5 * (77.0 * kPi / 180.0) * (25.0 - 0.16) / 0.01;
  EXPECT_NEAR(hitmap::planners::viewGain(m, Vec2(10.0, 10.0), 0.3, camera()), expected, 0.005 * expected);
  EXPECT_NEAR(hitmap::planners::viewGain(m, Vec2(1.0, 1.0), -2.0, camera()), expected, 0.005 * expected);
}

TEST(ViewGain, AWallOccludesHalfTheSquare) {
  // A wall at x = 6 m in front of the upper half of the square's lines of sight (y in [10, 10.5)).
  const OccupancyGrid m = makeMap([](double x, double y) {
    if (in(x, 6.0, 6.1) && in(y, 10.0, 10.5)) return CellClass::NonTraversable;
    return squareAhead(x, y);
  });
  EXPECT_NEAR(hitmap::planners::viewGain(m, Vec2(5.0, 10.0), 0.0, camera()), 50.0, 2.0);
}

TEST(ViewGain, TheBestYawWindowFacesTheUnknownSquare) {
  // The square behind the robot: the AEP gain finds it at yaw pi.
  const OccupancyGrid m = makeMap([](double x, double y) {
    return in(x, 2.0, 3.0) && in(y, 9.5, 10.5) ? CellClass::Unknown : CellClass::Traversable;
  });
  AepPlanner aep(AepPlanner::Params{});
  const hitmap::planners::BestYaw g = aep.gainAt(m, Vec2(5.0, 10.0));
  EXPECT_NEAR(g.gain, 100.0, 2.0);
  EXPECT_LT(std::abs(std::remainder(g.yaw_rad - kPi, 2.0 * kPi)), 38.5 * kPi / 180.0 - 14.1 * kPi / 180.0);
  std::vector<double> sectors{0, 1, 5, 1, 0, 0, 3, 3};
  const auto w = hitmap::planners::bestYawWindow(sectors, 3);
  EXPECT_DOUBLE_EQ(w.gain, 7.0);
  EXPECT_NEAR(w.yaw_rad, 2.5 * 2.0 * kPi / 8.0, 1e-12);  // sectors 1..3, centre of sector 2
}

namespace {

// Known free ground within 3 m of (10, 10), unknown beyond; a wall north of it.
CellClass island(double x, double y) {
  if (in(x, 9.0, 11.0) && in(y, 11.5, 11.7)) return CellClass::NonTraversable;
  return std::hypot(x - 10.0, y - 10.0) < 3.0 ? CellClass::Traversable : CellClass::Unknown;
}

template <class P>
void expectTreeInKnownFreeSpace(const P& planner, const OccupancyGrid& m, double extension_m) {
  const auto& t = planner.tree();
  ASSERT_GT(t.size(), 1u);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const auto& n = t[i];
    ASSERT_GE(n.parent, 0);
    EXPECT_TRUE(m.isFree(n.p_O, FreeMask::Strict)) << "node " << i;
    EXPECT_LE((n.p_O - t[static_cast<std::size_t>(n.parent)].p_O).norm(), extension_m + 1e-9);
  }
}

}  // namespace

TEST(NbvPlanner, SameSeedSamePlanAndTheTreeStaysInKnownFreeSpace) {
  const OccupancyGrid m = makeMap(island);
  for (std::size_t seed : {1u, 7u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    NbvPlanner::Params p;
    p.seed = seed;
    NbvPlanner a(p), b(p);
    const Pose2 robot(10.0, 10.0, 0.0);
    const Vec2 goal(18.0, 18.0);  // unknown: explore
    const auto pa = a.decide(m, robot, goal, ControlFeedback{});
    const auto pb = b.decide(m, robot, goal, ControlFeedback{});
    EXPECT_EQ(pa.mode, "explore");
    ASSERT_EQ(pa.waypoints_O.size(), 2u);
    ASSERT_EQ(pb.waypoints_O.size(), 2u);
    EXPECT_EQ(pa.waypoints_O[1], pb.waypoints_O[1]);
    ASSERT_EQ(a.tree().size(), b.tree().size());
    for (std::size_t i = 0; i < a.tree().size(); ++i) EXPECT_EQ(a.tree()[i].p_O, b.tree()[i].p_O);
    expectTreeInKnownFreeSpace(a, m, p.extension_m);
    // The first edge goes from the robot about 1 m towards the unknown ring; a wall-facing view has less gain.
    EXPECT_NEAR((pa.waypoints_O[1] - robot.translation()).norm(), 1.0, 1e-6);
    // Until reached, the same edge (no re-plan).
    const auto again = a.decide(m, robot, goal, ControlFeedback{});
    EXPECT_EQ(again.waypoints_O.back(), pa.waypoints_O[1]);
  }
  NbvPlanner::Params p1, p2;
  p2.seed = 2;
  NbvPlanner a(p1), b(p2);
  a.decide(m, Pose2(10.0, 10.0, 0.0), Vec2(18.0, 18.0), ControlFeedback{});
  b.decide(m, Pose2(10.0, 10.0, 0.0), Vec2(18.0, 18.0), ControlFeedback{});
  EXPECT_NE(a.tree()[1].p_O, b.tree()[1].p_O);
}

TEST(NbvPlanner, HeadsForTheGoalWhenItIsReachableInKnownSpace) {
  const OccupancyGrid m = makeMap(island);
  for (int which = 0; which < 2; ++which) {
    SCOPED_TRACE(which == 0 ? "nbv" : "aep");
    hitmap::planners::Plan plan;
    if (which == 0) {
      NbvPlanner nbv(NbvPlanner::Params{});
      plan = nbv.decide(m, Pose2(10.0, 10.0, 0.0), Vec2(11.5, 9.0), ControlFeedback{});
    } else {
      AepPlanner aep(AepPlanner::Params{});
      plan = aep.decide(m, Pose2(10.0, 10.0, 0.0), Vec2(11.5, 9.0), ControlFeedback{});
    }
    EXPECT_EQ(plan.mode, "goal");
    ASSERT_GE(plan.waypoints_O.size(), 2u);
    EXPECT_LT((plan.waypoints_O.back() - Vec2(11.5, 9.0)).norm(), 0.08);
  }
}

TEST(AepPlanner, SameSeedSamePlanAndTheCacheHoldsTheEvaluatedNodes) {
  const OccupancyGrid m = makeMap(island);
  const std::size_t seed = 3;
  SCOPED_TRACE("seed " + std::to_string(seed));
  AepPlanner::Params p;
  p.seed = seed;
  AepPlanner a(p), b(p);
  const auto pa = a.decide(m, Pose2(10.0, 10.0, 0.0), Vec2(18.0, 18.0), ControlFeedback{});
  const auto pb = b.decide(m, Pose2(10.0, 10.0, 0.0), Vec2(18.0, 18.0), ControlFeedback{});
  EXPECT_EQ(pa.mode, "explore");
  ASSERT_EQ(pa.waypoints_O.size(), 2u);
  ASSERT_EQ(pb.waypoints_O.size(), 2u);
  EXPECT_EQ(pa.waypoints_O[1], pb.waypoints_O[1]);
  expectTreeInKnownFreeSpace(a, m, p.extension_m + 0.5);  // RRT* parents come from within extension + 0.5 m
  const auto cache = a.cache();
  EXPECT_GE(cache.size(), 5u);
  for (const auto& c : cache) EXPECT_NEAR(c.gain, a.gainAt(m, c.p_O).gain, 1e-9);
}

TEST(AepPlanner, GoesToTheBestCachedNodeWhenTheLocalGainIsLow) {
  // Learn a cache on the island, then the same place fully known except an unknown patch far east: the local
  // tree (sampled within 1 m) finds no gain, the cached nodes near the patch still see it.
  AepPlanner::Params p;
  p.sample_radius_m = 1.0;
  p.max_nodes = 20;
  AepPlanner aep(p);
  const OccupancyGrid learn = makeMap(island);
  aep.decide(learn, Pose2(10.0, 10.0, 0.0), Vec2(30.0, 30.0), ControlFeedback{});
  // Later: everything known but a patch 3..5 m east of the island's east rim.
  const OccupancyGrid later = makeMap([](double x, double y) {
    if (in(x, 14.0, 16.0) && in(y, 8.0, 12.0)) return CellClass::Unknown;
    return std::hypot(x - 10.0, y - 10.0) < 3.0 || x < 14.0 ? CellClass::Traversable : CellClass::NonTraversable;
  });
  ControlFeedback reached;
  reached.status = ControlFeedback::Status::Reached;
  const auto plan = aep.decide(later, Pose2(7.5, 10.0, 0.0), Vec2(30.0, 30.0), reached);
  EXPECT_EQ(plan.mode, "global");
  ASSERT_GE(plan.waypoints_O.size(), 2u);
  EXPECT_GT(plan.waypoints_O.back().x(), 10.0);  // towards the patch
}

TEST(ViewPlanners, ParamsAreBoundAndBadValuesRefused) {
  for (const char* name : {"nbv", "aep"}) {
    SCOPED_TRACE(name);
    auto factory = hitmap::planners::plannerFactory(name);
    hitmap::io::ParamTable table;
    factory->bind(table, name);
    for (const char* key : {".seed", ".lambda", ".extension_m", ".hfov_deg", ".range_m", ".zero_gain"})
      EXPECT_TRUE(table.has(std::string(name) + key)) << key;
    table.set(std::string(name) + ".lambda=0.3");
    EXPECT_EQ(factory->make()->name(), name);
    table.set(std::string(name) + ".extension_m=-1");
    try {
      factory->make();
      FAIL() << "a negative extension_m was accepted";
    } catch (const hitmap::Error& e) {
      EXPECT_NE(std::string(e.what()).find("extension_m must be finite and > 0"), std::string::npos) << e.what();
    }
  }
}

namespace {

// Records the planner's time per frame.
class TimedAgent : public hitmap::sim::Agent {
 public:
  TimedAgent(hitmap::navigation::NavigationAgent& a, const hitmap::planners::ExplorationPlanner& p) : a_(a), p_(p) {}
  hitmap::sim::AgentCommand step(const hitmap::sim::AgentInput& in) override {
    const auto c = a_.step(in);
    ms_.push_back(p_.lastTimes().plan_ms);
    map_ms_.push_back(p_.lastTimes().map_ms);
    ++modes_[a_.lastPlan().mode];
    if (std::getenv("HITMAP_VIEW_TRACE")) {
      const auto& w = a_.lastPlan().waypoints_O;
      std::fprintf(stderr, "frame %u at %.2f %.2f %s to %.2f %.2f control %d v %.2f w %.2f\n", in.frame, in.T_O_B.x,
                   in.T_O_B.y, a_.lastPlan().mode.c_str(), w.empty() ? 0.0 : w.back().x(), w.empty() ? 0.0 : w.back().y(),
                   static_cast<int>(a_.lastControl()), c.v_mps, c.w_rps);
    }
    return c;
  }
  int currentSubmap() const override { return a_.currentSubmap(); }
  bool startedSubmap() const override { return a_.startedSubmap(); }
  // Medians of the decision's and of the planner's own map update's times.
  double medianPlanMs() { return median(ms_); }
  // ... of the frames that re-planned (the others follow the edge being executed).
  double medianReplanMs() {
    std::vector<double> v;
    for (double x : ms_)
      if (x > 0.05) v.push_back(x);
    return median(v);
  }
  double medianMapMs() { return median(map_ms_); }
  std::string modes() const {
    std::string s;
    for (const auto& kv : modes_) s += kv.first + "=" + std::to_string(kv.second) + " ";
    return s;
  }

 private:
  static double median(std::vector<double>& v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  }

  hitmap::navigation::NavigationAgent& a_;
  const hitmap::planners::ExplorationPlanner& p_;
  std::vector<double> ms_, map_ms_;
  std::map<std::string, int> modes_;
};

}  // namespace

// One episode per planner and scene (seed 1): no collision; termination, frames, path length and the median
// planning time are printed (success is not required of these baselines). HITMAP_VIEW_FRAMES overrides the
// frame limit for longer runs.
class ViewPlannerEpisode : public testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(ViewPlannerEpisode, EndsWithoutCollision) {
  const char* planner = GetParam().first;
  const std::string uri = std::string("scene:") + GetParam().second;
  const std::uint64_t seed = 1;
  SCOPED_TRACE(uri + " " + planner + ", seed " + std::to_string(seed));
  const auto world = hitmap::world::loadWorld(uri);
  const auto& q = world.queries().front();
  auto owned = hitmap::planners::makePlanner(planner);
  const hitmap::planners::ExplorationPlanner& p = *owned;
  hitmap::navigation::NavigationAgent agent(hitmap::test::simAgentConfig(), std::move(owned));
  TimedAgent timed(agent, p);
  hitmap::sim::EpisodeParams ep;
  ep.seed = seed;
  ep.max_frames = std::getenv("HITMAP_VIEW_FRAMES") ? std::atoi(std::getenv("HITMAP_VIEW_FRAMES")) : 400;
  const auto r = hitmap::sim::runEpisode(world, Pose2(q.start.x(), q.start.y(), q.start_yaw), q.goal, timed, ep);
  std::printf("%s %s: %s in %d frames, %.1f m, final distance %.1f m, median ms: plan %.2f "
              "(re-plans %.2f), costmap %.2f; modes %s\n", uri.c_str(), planner, hitmap::sim::terminationName(r.termination),
              r.frames, r.path_length_m, r.final_distance_m, timed.medianPlanMs(), timed.medianReplanMs(), timed.medianMapMs(),
              timed.modes().c_str());
  EXPECT_NE(r.termination, hitmap::sim::Termination::Collision);
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, ViewPlannerEpisode,
    testing::Values(std::make_pair("nbv", "forest"), std::make_pair("nbv", "rooms"), std::make_pair("nbv", "bugtrap"),
                    std::make_pair("aep", "forest"), std::make_pair("aep", "rooms"), std::make_pair("aep", "bugtrap")),
    [](const testing::TestParamInfo<std::pair<const char*, const char*>>& i) {
      return std::string(i.param.first) + "_" + i.param.second;
    });
