#include "hitmap/roadmap/BindParams.h"

namespace hitmap::roadmap {

void bindParams(io::ParamTable& t, const std::string& prefix, Roadmap::Params& p) {
  HITMAP_PARAM(t, prefix, p, sample_interval_m, "lattice spacing, a whole number of cells (paper: sim 0.3, real 0.8)");
  HITMAP_PARAM(t, prefix, p, reachable_only, "vertices only on cells the frontier wave reached from the robot");
}

}  // namespace hitmap::roadmap
