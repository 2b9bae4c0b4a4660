#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hitmap/planners/ExplorationPlanner.h"

namespace hitmap::planners {

// Every planner by name, in one place (DESIGN 5.7).
std::vector<std::string> plannerNames();
// Throws hitmap::Error naming the unknown planner and listing the known ones.
std::unique_ptr<ExplorationPlanner> makePlanner(const std::string& name);

}  // namespace hitmap::planners
