#pragma once

#include <string>

#include "hitmap/frontier/FrontierDetector.h"
#include "hitmap/io/ParamTable.h"

namespace hitmap::frontier {

// Binds every field of FrontierDetector::Params under prefix ("frontiers" -> "frontiers.min_cluster_cells");
// the keys are the field names (DESIGN 4). The struct must outlive the table.
void bindParams(io::ParamTable& table, const std::string& prefix, FrontierDetector::Params& p);

}  // namespace hitmap::frontier
