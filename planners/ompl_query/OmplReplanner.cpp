#include "hitmap/planners/ompl_query/OmplReplanner.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/samplers/UniformValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/stride/STRIDE.h>

#include <cmath>
#include <functional>
#include <utility>

#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"
#include "hitmap/common/Timer.h"
#include "hitmap/planners/common/GridSearch.h"
#include "hitmap/state_spaces/LocalMapSpace.h"

namespace hitmap::planners {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

using Maker = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

template <class P>
std::pair<const char*, Maker> entry(const char* name) {
  return {name, [](const ob::SpaceInformationPtr& si) -> ob::PlannerPtr { return std::make_shared<P>(si); }};
}

const std::vector<std::pair<const char*, Maker>>& makers() {
  static const std::vector<std::pair<const char*, Maker>> m = {
      entry<og::RRT>("RRT"),
      entry<og::RRTConnect>("RRTConnect"),
      entry<og::RRTstar>("RRTstar"),
      entry<og::InformedRRTstar>("InformedRRTstar"),
      entry<og::RRTsharp>("RRTsharp"),
      entry<og::LazyRRT>("LazyRRT"),
      entry<og::TRRT>("TRRT"),
      entry<og::BiTRRT>("BiTRRT"),
      entry<og::PRM>("PRM"),
      entry<og::PRMstar>("PRMstar"),
      entry<og::LazyPRM>("LazyPRM"),
      entry<og::LazyPRMstar>("LazyPRMstar"),
      entry<og::BITstar>("BITstar"),
      entry<og::ABITstar>("ABITstar"),
      entry<og::FMT>("FMT"),
      entry<og::BFMT>("BFMT"),
      entry<og::KPIECE1>("KPIECE1"),
      entry<og::BKPIECE1>("BKPIECE1"),
      entry<og::LBKPIECE1>("LBKPIECE1"),
      entry<og::EST>("EST"),
      entry<og::BiEST>("BiEST"),
      entry<og::ProjEST>("ProjEST"),
      entry<og::SBL>("SBL"),
      entry<og::STRIDE>("STRIDE"),
  };
  return m;
}

const Maker& makerOf(const std::string& name) {
  for (const auto& [n, make] : makers())
    if (name == n) return make;
  std::string known;
  for (const auto& n : omplPlannerNames()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown OMPL planner '" + name + "' (known: " + known + ")");
}

// RealVectorStateSampler with a local seed.
class SeededRealVectorSampler : public ob::RealVectorStateSampler {
 public:
  SeededRealVectorSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// Greedy line of sight: from each kept state, the farthest later one the motion validator joins directly.
void shortcut(og::PathGeometric& path, const ob::SpaceInformationPtr& si) {
  auto& s = path.getStates();
  if (s.size() < 3) return;
  std::vector<bool> keep(s.size(), false);
  keep.front() = keep.back() = true;
  std::size_t i = 0;
  while (i + 1 < s.size()) {
    std::size_t j = s.size() - 1;
    while (j > i + 1 && !si->checkMotion(s[i], s[j])) --j;
    keep[j] = true;
    i = j;
  }
  std::vector<ob::State*> out;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (keep[k])
      out.push_back(s[k]);
    else
      si->freeState(s[k]);
  }
  s = std::move(out);
}

}  // namespace

std::vector<std::string> omplPlannerNames() {
  std::vector<std::string> names;
  for (const auto& [n, make] : makers()) names.emplace_back(n);
  return names;
}

ob::PlannerPtr makeOmplPlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  return makerOf(name)(si);
}

void seedSamplers(const ob::SpaceInformationPtr& si, std::uint64_t seed) {
  auto counter = std::make_shared<std::uint64_t>(0);
  auto next = [seed, counter]() { return static_cast<std::uint32_t>(Rng::derive(seed, (*counter)++) & 0xffffffffu); };
  si->getStateSpace()->setStateSamplerAllocator([next](const ob::StateSpace* space) -> ob::StateSamplerPtr {
    return std::make_shared<SeededRealVectorSampler>(space, next());
  });
  // UniformValidStateSampler draws through allocStateSampler(), so through the seeded samplers above.
  si->setValidStateSamplerAllocator([](const ob::SpaceInformation* s) -> ob::ValidStateSamplerPtr {
    return std::make_shared<ob::UniformValidStateSampler>(s);
  });
}

OmplReplanner::OmplReplanner(const std::string& planner, const Params& p) : planner_(planner), params_(p) {
  makerOf(planner);  // refuses an unknown name now, not at the first step
  if (!(p.plan_time_s > 0.0) || !std::isfinite(p.plan_time_s))
    throw Error("OmplReplanner: plan_time_s must be finite and > 0, got " + formatNumber(p.plan_time_s));
  if (!(p.start_radius_m >= 0.0) || !(p.goal_radius_m >= 0.0) || !std::isfinite(p.start_radius_m) ||
      !std::isfinite(p.goal_radius_m))
    throw Error("OmplReplanner: start_radius_m and goal_radius_m must be finite and >= 0");
  state_spaces::checkerFromName(p.checker);
}

void bindParams(io::ParamTable& t, const std::string& prefix, OmplReplanner::Params& p) {
  HITMAP_PARAM(t, prefix, p, plan_time_s, "time each frame's OMPL planner runs (s)");
  HITMAP_PARAM(t, prefix, p, seed, "seed of the samplers, derived per frame (navigate: --seed unless set)");
  HITMAP_PARAM(t, prefix, p, start_radius_m, "how far a robot on a cell that is not free moves to a free one");
  HITMAP_PARAM(t, prefix, p, goal_radius_m, "how far a goal on a cell that is not free moves to a free one");
  t.addChoice(io::ParamTable::join(prefix, "checker"), &p.checker, {"grid", "fcl"}, "validity checker");
  HITMAP_PARAM(t, prefix, p, simplify, "shorten the path greedily by line of sight");
}

Plan OmplReplanner::step(const PlannerInput& in) {
  Plan plan;
  plan.mode = "none";
  if (in.map == nullptr) throw Error("OmplReplanner: no map");
  if (!costmap_) costmap_ = std::make_unique<GlobalCostmap>(GlobalCostmap::fromLocal(in.map->params().mapper));
  costmap_->update(in, {in.goal_O});
  times_ = PlannerTimes{};
  times_.map_ms = costmap_->lastUpdateMs();
  times_.correction_ms = costmap_->lastCorrectionMs();
  const Timer timer;

  auto grid = std::make_shared<const map::OccupancyGrid>(costmap_->occupancy());
  state_spaces::LocalMapSpaceOptions options;
  options.optimistic = true;
  options.checker = state_spaces::checkerFromName(params_.checker);
  const ob::SpaceInformationPtr si = state_spaces::makeLocalMapSpaceInformation(grid, options);
  seedSamplers(si, Rng::derive(params_.seed, in.frame));

  // Start and goal on free cells (optimistic), moved to the nearest free cell when they are not.
  const Vec2 robot = in.T_O_B.translation();
  auto onFree = [&](const Vec2& p, double radius_m, Vec2& out) {
    if (grid->isFree(p, map::FreeMask::Optimistic)) {
      out = p;
      return true;
    }
    const std::int64_t c = GridSearch::nearestFreeCell(*grid, map::FreeMask::Optimistic, p, radius_m);
    if (c < 0) return false;
    const int ix = static_cast<int>(c % grid->grid.size), iy = static_cast<int>(c / grid->grid.size);
    out = grid->grid.cellCenter(ix, iy);
    return true;
  };
  Vec2 start_O, goal_O;
  if (!onFree(robot, params_.start_radius_m, start_O) || !onFree(in.goal_O, params_.goal_radius_m, goal_O)) {
    status_ = "no free start or goal";
    times_.plan_ms = timer.elapsedMs();
    return plan;
  }

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
  state_spaces::setPosition(s.get(), start_O);
  state_spaces::setPosition(g.get(), goal_O);
  pdef->setStartAndGoalStates(s, g, 0.5 * grid->grid.resolution_m);
  const ob::PlannerPtr planner = makeOmplPlanner(planner_, si);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerStatus status = planner->solve(params_.plan_time_s);
  status_ = status.asString();
  if (status == ob::PlannerStatus::EXACT_SOLUTION || status == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    if (params_.simplify) shortcut(*path, si);
    plan.waypoints_O.push_back(robot);
    for (std::size_t k = 0; k < path->getStateCount(); ++k) {
      const Vec2 p = state_spaces::positionOf(path->getState(k));
      if ((p - plan.waypoints_O.back()).norm() > 1e-9) plan.waypoints_O.push_back(p);
    }
    plan.mode = status == ob::PlannerStatus::EXACT_SOLUTION ? "ompl" : "approximate";
  }
  times_.plan_ms = timer.elapsedMs();
  return plan;
}

namespace {

class OmplReplannerFactory : public PlannerFactory {
 public:
  explicit OmplReplannerFactory(std::string planner) : planner_(std::move(planner)) { makerOf(planner_); }
  void bind(io::ParamTable& table, const std::string& prefix) override { bindParams(table, prefix, params_); }
  std::unique_ptr<ExplorationPlanner> make() const override {
    return std::make_unique<OmplReplanner>(planner_, params_);
  }

 private:
  std::string planner_;
  OmplReplanner::Params params_;
};

}  // namespace

std::unique_ptr<PlannerFactory> omplReplannerFactory(const std::string& planner) {
  return std::make_unique<OmplReplannerFactory>(planner);
}

}  // namespace hitmap::planners
