#pragma once

#include <string>

#include "hitmap/io/ParamTable.h"
#include "hitmap/topology/LocalArea.h"
#include "hitmap/topology/LoopValidator.h"
#include "hitmap/topology/PoseGraph.h"
#include "hitmap/topology/Topology.h"

namespace hitmap::topology {

// Bind every field of a topology Params struct under prefix; keys are the field names (DESIGN 4). The robust
// loss kind of PoseGraph::Params (an enum) is not bound yet; its scale and schedule are.
void bindParams(io::ParamTable& table, const std::string& prefix, Topology::Params& p);
void bindParams(io::ParamTable& table, const std::string& prefix, PoseGraph::Params& p);
void bindParams(io::ParamTable& table, const std::string& prefix, LocalArea::Params& p);
void bindParams(io::ParamTable& table, const std::string& prefix, LoopValidator::Params& p);

}  // namespace hitmap::topology
