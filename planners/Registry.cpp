#include "hitmap/planners/Registry.h"

#include "hitmap/common/Error.h"
#include "hitmap/planners/hitmap/HiTMapPlanner.h"

namespace hitmap::planners {

std::vector<std::string> plannerNames() { return {"hitmap"}; }

std::unique_ptr<ExplorationPlanner> makePlanner(const std::string& name) {
  if (name == "hitmap") return std::make_unique<HiTMapPlanner>(HiTMapPlanner::Params{});
  std::string known;
  for (const auto& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown planner '" + name + "' (known: " + known + ")");
}

}  // namespace hitmap::planners
