#include "hitmap/topology/BindParams.h"

namespace hitmap::topology {

void bindParams(io::ParamTable& t, const std::string& prefix, Topology::Params& p) {
  HITMAP_PARAM(t, prefix, p, submap_interval_m, "travel between submaps (paper: sim 5, real 10)");
  HITMAP_PARAM(t, prefix, p, rejected_loop_sigma_scale, "sigmas of a rejected loop's constraint, times this");
  bindParams(t, io::ParamTable::join(prefix, "pose_graph"), p.pose_graph);
}

void bindParams(io::ParamTable& t, const std::string& prefix, PoseGraph::Params& p) {
  HITMAP_PARAM(t, prefix, p, odometry_sigma_xy_m, "odometry edge stddev, x and y");
  HITMAP_PARAM(t, prefix, p, odometry_sigma_yaw_rad, "odometry edge stddev, heading");
  HITMAP_PARAM(t, prefix, p, loop_sigma_xy_m, "loop edge stddev, x and y");
  HITMAP_PARAM(t, prefix, p, loop_sigma_yaw_rad, "loop edge stddev, heading");
  HITMAP_PARAM(t, prefix, p, loop_loss_scale, "robust loss scale on loops, in sigmas");
  HITMAP_PARAM(t, prefix, p, loss_annealing_stages, "robust loss annealing stages (1: none)");
  HITMAP_PARAM(t, prefix, p, loss_annealing_factor, "scale ratio between annealing stages");
  HITMAP_PARAM(t, prefix, p, max_iterations, "solver iterations per stage");
  HITMAP_PARAM(t, prefix, p, function_tolerance, "Ceres function tolerance");
  HITMAP_PARAM(t, prefix, p, gradient_tolerance, "Ceres gradient tolerance");
  HITMAP_PARAM(t, prefix, p, parameter_tolerance, "Ceres parameter tolerance");
}

void bindParams(io::ParamTable& t, const std::string& prefix, LocalArea::Params& p) {
  HITMAP_PARAM(t, prefix, p, hops, "topological neighbours of the current submap merged for planning");
  HITMAP_PARAM(t, prefix, p, clear_known_frontiers, "clear frozen frontier vertices the merge shows known");
  HITMAP_PARAM(t, prefix, p, window_submaps, "also merge the submaps that reach into the local map's window");
  HITMAP_PARAM(t, prefix, p, max_submaps, "at most this many submaps merged, the newest first after the current (0: no limit)");
  HITMAP_PARAM(t, prefix, p, skip_covered,
               "leave out a submap when this fraction of its vertices has a later pass's vertex within a lattice "
               "cell (0: off)");
  HITMAP_PARAM(t, prefix, p, skip_covered_after_m,
               "skip_covered: the least travel between a submap and the pass covering it");
}

void bindParams(io::ParamTable& t, const std::string& prefix, LoopValidator::Params& p) {
  HITMAP_PARAM(t, prefix, p, min_connections, "candidate vertices that must connect to the robot's roadmap");
  HITMAP_PARAM(t, prefix, p, connect_radius_m, "how far a placed vertex may be from a live one (0: a lattice diagonal)");
  HITMAP_PARAM(t, prefix, p, robot_radius_m, "how far the robot's vertex may be (0: a lattice diagonal)");
}

}  // namespace hitmap::topology
