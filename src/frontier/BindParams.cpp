#include "hitmap/frontier/BindParams.h"

namespace hitmap::frontier {

void bindParams(io::ParamTable& t, const std::string& prefix, FrontierDetector::Params& p) {
  HITMAP_PARAM(t, prefix, p, min_cluster_cells, "smaller frontier clusters are dropped");
  HITMAP_PARAM(t, prefix, p, start_search_radius_m, "how far from the robot cell the wave may start");
  HITMAP_PARAM(t, prefix, p, window_edge_is_frontier, "cells beyond the window edge count as unknown");
}

}  // namespace hitmap::frontier
