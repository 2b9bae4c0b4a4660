#include "hitmap/hitmap/BindParams.h"

#include <gtest/gtest.h>

#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/io/ParamTable.h"

// Every field of HiTMap::Params has its key, named after the field; --set reaches the nested structs.
TEST(HiTMapBindParams, EveryRepresentationParameterHasItsKeyAndSetChangesTheField) {
  hitmap::HiTMap::Params p;
  hitmap::io::ParamTable t;
  hitmap::bindParams(t, "", p);
  for (const char* key : {"elevation.size_m", "traversability.fit_exclude_above_m", "inflation.robot_radius_m",
                          "frontiers.min_cluster_cells", "roadmap.sample_interval_m", "roadmap.reachable_only",
                          "topology.submap_interval_m", "topology.pose_graph.loop_loss_scale", "local_area.hops",
                          "loops.min_connections", "correct_on_loop"})
    EXPECT_TRUE(t.has(key)) << key;
  t.set("roadmap.sample_interval_m=0.8");
  t.set("topology.pose_graph.loss_annealing_stages=2");
  t.set("local_area.hops=3");
  t.set("correct_on_loop=false");
  EXPECT_EQ(p.roadmap.sample_interval_m, 0.8);
  EXPECT_EQ(p.topology.pose_graph.loss_annealing_stages, 2);
  EXPECT_EQ(p.local_area.hops, 3);
  EXPECT_FALSE(p.correct_on_loop);
  try {
    t.set("topology.submap_intervl_m=3");
    FAIL() << "a misspelt key was accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("topology.submap_interval_m"), std::string::npos) << e.what();
  }
}
