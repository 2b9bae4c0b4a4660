#include "hitmap/planners/Registry.h"

#include "hitmap/common/Error.h"
#include "hitmap/planners/frontier/FrontierPlanner.h"
#include "hitmap/planners/gem_costmap/GemCostmapPlanner.h"
#include "hitmap/planners/hitmap/HiTMapPlanner.h"
#include "hitmap/planners/ompl_query/OmplReplanner.h"
#include "hitmap/planners/nbv/NbvPlanner.h"
#include "hitmap/planners/aep/AepPlanner.h"
#include "hitmap/planners/examples/GreedyLocalPlanner.h"

namespace hitmap::planners {

namespace {

struct Entry {
  const char* name;
  std::unique_ptr<PlannerFactory> (*factory)();
};

template <class P>
std::unique_ptr<PlannerFactory> factoryOf() {
  return std::make_unique<ParamsFactory<P>>();
}

// The one list of planners. Add a line here for a new planner (README "Adding a planner").
const Entry kPlanners[] = {
    {"hitmap", &factoryOf<HiTMapPlanner>},
    {"ompl:RRT", [] { return omplReplannerFactory("RRT"); }},
    {"ompl:RRTConnect", [] { return omplReplannerFactory("RRTConnect"); }},
    {"gem_costmap", &factoryOf<GemCostmapPlanner>},
    {"frontier", &factoryOf<FrontierPlanner>},
    {"nbv", &factoryOf<NbvPlanner>},
    {"aep", &factoryOf<AepPlanner>},
    {"example_greedy", &factoryOf<GreedyLocalPlanner>},
};

}  // namespace

std::vector<std::string> plannerNames() {
  std::vector<std::string> names;
  for (const Entry& e : kPlanners) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<PlannerFactory> plannerFactory(const std::string& name) {
  if (name.rfind("ompl:", 0) == 0) return omplReplannerFactory(name.substr(5));  // any OMPL planner
  for (const Entry& e : kPlanners)
    if (name == e.name) return e.factory();
  std::string known;
  for (const auto& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown planner '" + name + "' (known: " + known + ")");
}

std::unique_ptr<ExplorationPlanner> makePlanner(const std::string& name) { return plannerFactory(name)->make(); }

}  // namespace hitmap::planners
