#include "hitmap/hitmap/BindParams.h"

#include "hitmap/frontier/BindParams.h"
#include "hitmap/map/BindParams.h"
#include "hitmap/roadmap/BindParams.h"
#include "hitmap/topology/BindParams.h"

namespace hitmap {

void bindParams(io::ParamTable& table, const std::string& prefix, LocalMapper::Params& p) {
  map::bindParams(table, io::ParamTable::join(prefix, "elevation"), p.elevation);
  map::bindParams(table, io::ParamTable::join(prefix, "traversability"), p.traversability);
  map::bindParams(table, io::ParamTable::join(prefix, "inflation"), p.inflation);
  frontier::bindParams(table, io::ParamTable::join(prefix, "frontiers"), p.frontiers);
  HITMAP_PARAM(table, prefix, p, initial_ground_radius_m, "unknown cells this near the first pose are assumed ground (0: off)");
  HITMAP_PARAM(table, prefix, p, initial_ground_sigma_m, "standard deviation of that assumed ground");
  HITMAP_PARAM(table, prefix, p, footprint_ground_radius_m, "unknown cells this near the robot are assumed ground every frame (0: off)");
  HITMAP_PARAM(table, prefix, p, remember_seen, "cells the rolling window forgot make no frontier (map::SeenMask)");
  HITMAP_PARAM(table, prefix, p, seen_forget_frames,
               "the seen mask forgets tiles untouched this many frames (0: never)");
  HITMAP_PARAM(table, prefix, p, hide_unknown_beside_obstacles,
               "unknown cells next to an obstacle count as hidden for the mask the controller drives on");
}

void bindParams(io::ParamTable& table, const std::string& prefix, HiTMap::Params& p) {
  bindParams(table, prefix, p.mapper);
  roadmap::bindParams(table, io::ParamTable::join(prefix, "roadmap"), p.roadmap);
  topology::bindParams(table, io::ParamTable::join(prefix, "topology"), p.topology);
  topology::bindParams(table, io::ParamTable::join(prefix, "local_area"), p.local_area);
  topology::bindParams(table, io::ParamTable::join(prefix, "loops"), p.loops);
  HITMAP_PARAM(table, prefix, p, correct_on_loop, "solve the pose graph after each loop candidate");
  HITMAP_PARAM(table, prefix, p, check_loops, "the connectivity check of loop candidates (false: accept every candidate)");
  HITMAP_PARAM(table, prefix, p, loops_per_submap,
               "accepted loops per current submap; further candidates there are skipped (0: no limit)");
  HITMAP_PARAM(table, prefix, p, retire_covered,
               "a submap the local area leaves out as covered (local_area.skip_covered) by frozen submaps of a later "
               "pass drops its roadmap for good");
}

}  // namespace hitmap
