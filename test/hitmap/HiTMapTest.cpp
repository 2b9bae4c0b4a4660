#include "hitmap/hitmap/HiTMap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "support/GroundTruthPath.h"
#include "hitmap/common/Options.h"
#include "hitmap/common/Rng.h"
#include "hitmap/map/GlobalElevationMap.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/sim/OdometryDrift.h"
#include "hitmap/sim/PlaceRecognizer.h"
#include "hitmap/world/HeightFieldRayCaster.h"
#include "hitmap/world/WorldLoader.h"

using hitmap::HiTMap;
using hitmap::Pose2;
using hitmap::Rng;
using hitmap::Vec2;
using hitmap::Vec2i;
using hitmap::topology::LocalAreaEdgeKind;

namespace {

// The paper's two configurations (Table I).
HiTMap::Params simParams() {
  HiTMap::Params p;
  p.mapper.elevation.size_m = 5.0;
  p.mapper.elevation.resolution_m = 0.1;
  p.roadmap.sample_interval_m = 0.3;
  p.topology.submap_interval_m = 5.0;
  return p;
}
HiTMap::Params realParams() {
  HiTMap::Params p;
  p.mapper.elevation.size_m = 15.0;
  p.mapper.elevation.resolution_m = 0.2;
  p.mapper.frontiers.start_search_radius_m = 1.0;
  p.roadmap.sample_interval_m = 0.8;
  p.topology.submap_interval_m = 10.0;
  return p;
}

struct DriveOptions {
  bool lidar = false;
  hitmap::sim::OdometryDrift::Params drift;
  bool place_recognition = false;
  hitmap::sim::PlaceRecognizer::Params recognizer;
  std::uint64_t seed = 1;
  // Build the local area after each update, as a planner does (it is where covered submaps are retired), and
  // drop the retired submaps' keyframes from the recognizer, as the episode loop does.
  bool build_local_area = false;
};

// Drives the robot along poses (true, in W) and feeds HiTMap each frame; O starts at the true start pose.
struct Drive {
  hitmap::world::World world;
  std::unique_ptr<hitmap::world::HeightFieldRayCaster> caster;
  std::unique_ptr<HiTMap> map;
  std::vector<Pose2> true_anchors;  // T_W_M of each submap, at its creation
  std::vector<Pose2> odom_anchors;  // T_O_M (the odometry estimate then)
  std::size_t loops = 0, accepted = 0;
  std::size_t retired_candidates = 0;  // candidates proposing a submap already retired

  Drive(const std::string& uri, const HiTMap::Params& params) : world(hitmap::world::loadWorld(uri)) {
    caster = std::make_unique<hitmap::world::HeightFieldRayCaster>(world);
    map = std::make_unique<HiTMap>(params);
  }

  void run(const std::vector<Pose2>& poses, const DriveOptions& o,
           const std::function<void(std::size_t)>& after_frame = nullptr) {
    Rng rng(o.seed);
    hitmap::sim::DepthCamera camera(*caster, hitmap::sim::DepthCamera::Params{});
    hitmap::sim::Lidar lidar(*caster, hitmap::sim::Lidar::Params{});
    hitmap::sim::OdometryDrift odom(o.drift, o.seed + 1, poses.front());
    hitmap::sim::PlaceRecognizer recognizer(o.recognizer, o.seed + 2);
    hitmap::sim::SensorFrame frame;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Pose2& T_W_B = poses[i];
      const Pose2 T_O_B = i == 0 ? odom.estimate() : odom.update(poses[i - 1].inverse() * T_W_B);
      if (o.lidar)
        lidar.capture(T_W_B, rng, frame);
      else
        camera.capture(T_W_B, rng, frame);
      // The sensor as the robot believes it is: the true mounting on the estimated pose.
      const Pose2 T_O_W = T_O_B * T_W_B.inverse();
      const hitmap::Iso3 T_O_S = T_O_W.toIso3(0.0) * frame.T_W_S;
      std::optional<hitmap::LoopCandidate> candidate;
      if (o.place_recognition && map->currentSubmap() >= 0)
        if (auto c = recognizer.query(map->currentSubmap(), T_W_B)) candidate = hitmap::LoopCandidate{c->submap_id, c->T_K_B};
      if (candidate && map->topology().isRetired(candidate->submap_id)) ++retired_candidates;
      const auto& f = map->update(frame.cloud, T_O_S, T_O_B, world.groundHeight(T_W_B.x, T_W_B.y), candidate);
      if (f.new_submap) {
        true_anchors.push_back(T_W_B);
        odom_anchors.push_back(T_O_B);
        recognizer.addKeyframe(f.submap_id, T_W_B);
      }
      if (f.loop) {
        ++loops;
        accepted += f.loop->accepted;
      }
      if (o.build_local_area) {
        map->localArea();
        for (int id : map->retiredThisFrame()) recognizer.removeKeyframes(id);
      }
      if (after_frame) after_frame(i);
    }
  }

  // Mean distance of the submap anchors from their true positions: as the pose graph has them now, and as the
  // drifted odometry had them.
  // Over the submaps `counted` names (all when empty).
  double meanAnchorError(const std::function<bool(int)>& counted = {}) const {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t s = 0; s < true_anchors.size(); ++s) {
      if (counted && !counted(static_cast<int>(s))) continue;
      sum += (map->topology().anchorEstimate(static_cast<int>(s)).translation() - true_anchors[s].translation()).norm();
      ++n;
    }
    return sum / static_cast<double>(n);
  }
  double meanOdometryError() const {
    double sum = 0.0;
    for (std::size_t s = 0; s < true_anchors.size(); ++s)
      sum += (odom_anchors[s].translation() - true_anchors[s].translation()).norm();
    return sum / static_cast<double>(true_anchors.size());
  }
};

// Lidar, odometry drift (0.01 m/sqrt(m), 0.0015 rad/m heading bias) and place recognition within 5 m: the drifted
// campus runs.
DriveOptions driftedLidarWithPlaceRecognition(std::uint64_t seed) {
  DriveOptions o;
  o.lidar = true;
  o.seed = seed;
  o.drift.trans_noise_per_m = 0.01;
  o.drift.rot_noise_per_m = 0.002;
  o.drift.yaw_bias_per_m = 0.0015;
  o.place_recognition = true;
  o.recognizer.radius_m = 5.0;
  o.recognizer.exclude_recent = 3;
  o.recognizer.xy_noise_m = 0.05;
  o.recognizer.yaw_noise_rad = 0.01;
  return o;
}

std::vector<Pose2> routePoses(const hitmap::world::World& world, const std::vector<Vec2>& waypoints, double step_m) {
  return hitmap::test::posesAlong(hitmap::test::groundTruthRoute(world, waypoints, 0.3), step_m);
}

// Every edge of the local area merged over all submaps (no drift: O == W), checked against the ground truth.
std::size_t expectNoEdgeCrossesAnObstacle(Drive& d) {
  hitmap::topology::LocalArea::Params all;
  all.hops = 1 << 20;
  all.max_submaps = 0;
  all.clear_known_frontiers = false;
  hitmap::topology::LocalArea area(all);
  auto& topology = const_cast<hitmap::topology::Topology&>(d.map->topology());
  area.build(topology, d.map->roadmap(), nullptr);
  std::size_t checked = 0;
  for (const auto& e : area.edges()) {
    const Vec2& a = area.nodes()[e.a].position_O;
    const Vec2& b = area.nodes()[e.b].position_O;
    EXPECT_FALSE(hitmap::test::crossesBlockedCell(d.world, a, b))
        << "edge kind " << static_cast<int>(e.kind) << " from " << a.transpose() << " to " << b.transpose() << ": "
        << hitmap::test::describeBlocked(d.world, a, b);
    ++checked;
  }
  return checked;
}

}  // namespace

TEST(HiTMap, NoRoadmapEdgeLiveOrFrozenCrossesAGroundTruthObstacle) {
  for (const char* uri : {"scene:bugtrap", "scene:rooms", "scene:forest"}) {
    SCOPED_TRACE(std::string(uri) + ", seed 1");
    Drive d(uri, simParams());
    const auto& q = d.world.queries().front();
    const auto poses = routePoses(d.world, {q.start, q.goal}, 0.13);
    double length = 0.0;
    for (std::size_t i = 1; i < poses.size(); ++i) length += (poses[i].translation() - poses[i - 1].translation()).norm();
    // Coverage on the way (every 25th frame): each cell the wave reached from the robot, in a live bin, lies
    // within half a lattice diagonal of a live vertex (vertices stand only where the wave reached, so the
    // vertex is in the cell's own component).
    std::size_t covered_checks = 0;
    d.run(poses, DriveOptions{}, [&](std::size_t i) {
      if (i % 25 != 0) return;
      const auto& occ = d.map->occupancy();
      const auto& fr = d.map->mapper().frontiers();
      const auto vs = d.map->roadmap().vertices();
      const int k = d.map->roadmap().cellsPerInterval(), h = k / 2, n = occ.grid.size;
      const Vec2i o(static_cast<int>(std::lround(occ.grid.origin_O.x() / occ.grid.resolution_m)),
                    static_cast<int>(std::lround(occ.grid.origin_O.y() / occ.grid.resolution_m)));
      const double radius = k * occ.grid.resolution_m * std::sqrt(2.0) / 2.0 + 1e-9;
      for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) {
          const std::size_t c = occ.grid.index(ix, iy);
          if (!occ.free[c] || !fr.isReached(c)) continue;
          const int bx = static_cast<int>(std::floor((o.x() + ix + h) / static_cast<double>(k)));
          const int by = static_cast<int>(std::floor((o.y() + iy + h) / static_cast<double>(k)));
          if (k * bx - h < o.x() || k * bx - h + k > o.x() + n || k * by - h < o.y() || k * by - h + k > o.y() + n)
            continue;  // not a live bin
          const Vec2 p = occ.grid.cellCenter(ix, iy);
          const bool covered = std::any_of(vs.begin(), vs.end(), [&](const auto& v) { return (v.position_O - p).norm() <= radius; });
          ASSERT_TRUE(covered) << "frame " << i << ": reached cell " << p.transpose() << " has no vertex within " << radius;
          ++covered_checks;
        }
    });
    EXPECT_GT(covered_checks, 1000u);
    const auto& t = d.map->topology();
    // A submap every 5 m of travel (the first at the start).
    EXPECT_NEAR(static_cast<double>(t.submapCount()), std::floor(length / 5.0) + 1.0, 1.0) << length << " m";
    std::size_t frozen = 0, cross_kinds = 0;
    for (std::size_t s = 0; s < t.submapCount(); ++s) frozen += t.submap(static_cast<int>(s))->vertexCount();
    EXPECT_GT(frozen, 100u);
    EXPECT_GT(d.map->roadmap().vertexCount(), 20u);
    cross_kinds = t.crossEdgeCount();
    EXPECT_GT(cross_kinds, 0u) << "consecutive submaps are joined by roadmap edges";
    const std::size_t checked = expectNoEdgeCrossesAnObstacle(d);
    EXPECT_GT(checked, frozen);
    // Consecutive submaps are topology neighbours.
    for (int s = 1; s < static_cast<int>(t.submapCount()); ++s) {
      const auto n = t.neighbours(s);
      EXPECT_NE(std::find(n.begin(), n.end(), s - 1), n.end()) << "submap " << s;
    }
  }
}

TEST(HiTMap, ActiveMemoryStaysBoundedWhileStoredMemoryGrowsWithTheRoute) {
  Drive d("scene:campus", simParams());
  const auto poses = routePoses(d.world, {{2.0, 2.3}, {20.6, 2.3}, {20.6, 22.6}}, 0.13);
  std::size_t active_mid = 0, stored_mid = 0;
  d.run(poses, DriveOptions{}, [&](std::size_t i) {
    if (i == poses.size() / 2) {
      d.map->localArea();
      active_mid = d.map->memory().active();
      stored_mid = d.map->memory().topology;
    }
  });
  d.map->localArea();
  const auto m = d.map->memory();
  EXPECT_LT(m.active(), active_mid * 5 / 4) << "active " << m.active() << " vs " << active_mid;
  EXPECT_GT(m.topology, stored_mid * 3 / 2) << "stored " << m.topology << " vs " << stored_mid;
  std::cout << "campus 39 m, sim config: active " << m.active() << " B, stored " << m.topology << " B, "
            << d.map->topology().submapCount() << " submaps\n";
}

TEST(HiTMap, LowWallFalseLoopIsRejectedAndATrueRevisitIsAccepted) {
  Drive d("scene:lowwall", simParams());
  const auto& q = d.world.queries().front();
  // Start south of the wall, the long way round to the goal just north of it, and back.
  const auto poses = routePoses(d.world, {q.start, q.goal, q.start}, 0.13);
  DriveOptions o;
  o.place_recognition = true;
  o.recognizer.radius_m = 4.0;
  int rejected_across = 0, accepted_same_side = 0, accepted_across = 0;
  d.run(poses, o, [&](std::size_t i) {
    const auto& f = d.map->lastFrame();
    if (!f.loop) return;
    // Which side of the wall (y = 6) the candidate's keyframe and the robot are on, in the ground truth.
    const bool robot_north = poses[i].y > 6.0;
    const bool keyframe_north = d.true_anchors[f.loop->from].y > 6.0;
    if (robot_north != keyframe_north) {
      if (f.loop->accepted)
        ++accepted_across;
      else
        ++rejected_across;
      EXPECT_FALSE(f.loop->reason.empty());
    } else if (f.loop->accepted) {
      ++accepted_same_side;
    }
  });
  EXPECT_GT(rejected_across, 0) << "the route should give a candidate across the wall";
  EXPECT_EQ(accepted_across, 0);
  EXPECT_GT(accepted_same_side, 0) << "the return to the start should close a loop";
  // No edge of the merged roadmap - loop links included - crosses the wall.
  expectNoEdgeCrossesAnObstacle(d);
  for (const auto& e : d.map->topology().edges())
    if (e.kind == hitmap::topology::SubmapEdgeKind::Loop) {
      EXPECT_EQ(d.true_anchors[e.a].y > 6.0, d.true_anchors[e.b].y > 6.0) << "loop " << e.a << "-" << e.b;
    }
}

TEST(HiTMap, DriftedCampusRunWithLoopsEndsWithAnchorErrorsFiveTimesSmaller) {
  const std::uint64_t seed = 7;
  SCOPED_TRACE("seed " + std::to_string(seed));
  Drive d("scene:campus", realParams());
  // Twice round the south-west block, then round the south-middle one: three returns to known streets.
  const std::vector<Vec2> loop1 = {{2.0, 2.3}, {20.6, 2.3}, {20.6, 22.6}, {2.0, 22.6}, {2.0, 2.3}};
  std::vector<Vec2> waypoints = loop1;
  waypoints.insert(waypoints.end(), loop1.begin() + 1, loop1.end());
  for (const Vec2& p : std::vector<Vec2>{{20.6, 2.3}, {39.5, 2.3}, {39.5, 22.6}, {20.6, 22.6}, {20.6, 2.3}})
    waypoints.push_back(p);
  const auto poses = routePoses(d.world, waypoints, 0.25);
  const DriveOptions o = driftedLidarWithPlaceRecognition(seed);

  // Vertex positions in the anchor frames before each correction: a correction must not touch them.
  std::size_t corrections = 0;
  d.run(poses, o, [&](std::size_t) {
    if (d.map->lastFrame().correction) ++corrections;
  });
  const auto& t = d.map->topology();
  ASSERT_EQ(t.submapCount(), d.true_anchors.size());
  ASSERT_GT(d.accepted, 1u) << d.loops << " candidates";
  double before = 0.0, after = 0.0;
  for (std::size_t s = 0; s < t.submapCount(); ++s) {
    before += (d.odom_anchors[s].translation() - d.true_anchors[s].translation()).norm();
    after += (t.anchorEstimate(static_cast<int>(s)).translation() - d.true_anchors[s].translation()).norm();
  }
  before /= t.submapCount();
  after /= t.submapCount();
  std::cout << "campus drift: " << t.submapCount() << " submaps, " << d.loops << " loop candidates (" << d.accepted
            << " accepted), " << corrections << " corrections; mean anchor error " << before << " m before, " << after
            << " m after\n";
  EXPECT_GT(before, 1.0) << "the drift should be large enough to matter";
  EXPECT_LT(after * 5.0, before);
}

TEST(HiTMap, ALoopBudgetPerSubmapSkipsTheCandidatesAfterItsAcceptedLoopsAndStillCorrectsTheDrift) {
  const std::uint64_t seed = 7;
  SCOPED_TRACE("seed " + std::to_string(seed));
  // Twice round the south-west block of the campus, drifted, with place recognition.
  const std::vector<Vec2> lap = {{2.0, 2.3}, {20.6, 2.3}, {20.6, 22.6}, {2.0, 22.6}, {2.0, 2.3}};
  std::vector<Vec2> waypoints = lap;
  waypoints.insert(waypoints.end(), lap.begin() + 1, lap.end());
  const DriveOptions o = driftedLidarWithPlaceRecognition(seed);
  auto params = realParams();
  params.loops_per_submap = 0;
  Drive all("scene:campus", params);
  const auto poses = routePoses(all.world, waypoints, 0.25);
  all.run(poses, o);
  EXPECT_EQ(all.map->skippedLoops(), 0u);

  params.loops_per_submap = 1;
  Drive one("scene:campus", params);
  std::size_t corrections = 0, skips_checked = 0, skipped_before = 0;
  one.run(poses, o, [&](std::size_t) {
    if (one.map->lastFrame().correction) ++corrections;
    if (one.map->skippedLoops() > skipped_before) {
      // Skipped only once the current submap has its one accepted loop.
      const int current = one.map->currentSubmap();
      const auto& loops = one.map->topology().loops();
      EXPECT_EQ(std::count_if(loops.begin(), loops.end(), [&](const auto& l) { return l.to == current && l.accepted; }),
                1);
      ++skips_checked;
    }
    skipped_before = one.map->skippedLoops();
  });
  // The place recognizer sees the same drive, so the same candidates: each handled or skipped.
  ASSERT_GT(one.map->skippedLoops(), 0u);
  EXPECT_EQ(skips_checked, one.map->skippedLoops());
  EXPECT_EQ(one.loops + one.map->skippedLoops(), all.loops);
  EXPECT_EQ(corrections, one.loops);
  std::map<int, int> accepted_per_submap;
  for (const auto& l : one.map->topology().loops()) accepted_per_submap[l.to] += l.accepted;
  for (const auto& [submap, accepted] : accepted_per_submap) EXPECT_LE(accepted, 1) << "submap " << submap;
  // Fewer constraints, the drift still corrected: the mean anchor error within 1.5x of every loop's.
  const double before = one.meanOdometryError();
  const auto meanError = [](const Drive& d) { return d.meanAnchorError(); };
  std::cout << "loop budget 1: " << one.loops << " of " << all.loops << " candidates handled (" << one.accepted
            << " vs " << all.accepted << " accepted); mean anchor error " << before << " m before, " << meanError(one)
            << " m after (every loop: " << meanError(all) << " m)\n";
  EXPECT_LT(meanError(one), 1.5 * meanError(all) + 0.05);
  EXPECT_LT(meanError(one) * 3.0, before);

  params.loops_per_submap = -1;
  EXPECT_THROW(HiTMap{params}, hitmap::Error);
}

TEST(HiTMap, RetiringCoveredSubmapsKeepsAboutALapOfRoadmapAndStillCorrectsTheDrift) {
  const std::uint64_t seed = 7;
  SCOPED_TRACE("seed " + std::to_string(seed));
  // Three times round the south-west block of the campus (78 m a lap, a submap every 10 m), drifted, with place
  // recognition; a later pass covers a submap 60 m of travel on (gap: 6 ids).
  const std::vector<Vec2> lap = {{2.0, 2.3}, {20.6, 2.3}, {20.6, 22.6}, {2.0, 22.6}, {2.0, 2.3}};
  std::vector<Vec2> waypoints = lap;
  for (int k = 0; k < 2; ++k) waypoints.insert(waypoints.end(), lap.begin() + 1, lap.end());
  DriveOptions o = driftedLidarWithPlaceRecognition(seed);
  o.build_local_area = true;
  auto params = realParams();
  params.local_area.skip_covered_after_m = 60.0;
  const int gap = 6;
  params.retire_covered = false;
  Drive keep("scene:campus", params);
  const auto poses = routePoses(keep.world, waypoints, 0.25);
  keep.run(poses, o);
  params.retire_covered = true;
  Drive retire("scene:campus", params);
  std::size_t reported = 0;
  retire.run(poses, o, [&](std::size_t) {
    for (int id : retire.map->retiredThisFrame()) {
      EXPECT_LE(id, retire.map->currentSubmap() - gap) << "retired too soon";
      EXPECT_TRUE(retire.map->topology().isRetired(id));
      ++reported;
    }
  });
  const auto& kt = keep.map->topology();
  const auto& rt = retire.map->topology();
  EXPECT_EQ(kt.retiredCount(), 0u);
  ASSERT_GT(rt.retiredCount(), 3u);
  EXPECT_EQ(reported, rt.retiredCount());
  EXPECT_EQ(retire.retired_candidates, 0u) << "the recognizer forgets retired submaps";
  std::size_t vertices = 0;
  for (int id = 0; id < static_cast<int>(rt.submapCount()); ++id) vertices += rt.submap(id)->vertexCount();
  EXPECT_EQ(vertices, rt.frozenVertexCount());
  EXPECT_LT(rt.frozenVertexCount(), kt.frozenVertexCount());
  EXPECT_LT(retire.map->memory().topology, keep.map->memory().topology);
  // A retired anchor is held where the last correction before it put it; no edge joins two of them.
  for (int id = 0; id < static_cast<int>(rt.submapCount()); ++id)
    EXPECT_EQ(rt.poseGraph().isRemoved(id), rt.isRetired(id)) << "submap " << id;
  for (const auto& e : rt.poseGraph().edges()) EXPECT_FALSE(rt.isRetired(e.from) && rt.isRetired(e.to));
  EXPECT_LT(rt.poseGraph().edges().size(), kt.poseGraph().edges().size());
  // The anchors still in the graph are corrected as well as with every submap kept (within 1.5x), though the loops
  // of the retired ones went with them.
  const double drift = retire.meanOdometryError();
  const auto meanError = [&](const Drive& d) { return d.meanAnchorError([&](int id) { return !rt.isRetired(id); }); };
  std::cout << "three laps: " << rt.submapCount() << " submaps, " << rt.retiredCount() << " retired; frozen vertices "
            << kt.frozenVertexCount() << " -> " << rt.frozenVertexCount() << ", stored bytes "
            << keep.map->memory().topology << " -> " << retire.map->memory().topology << "; loops " << keep.accepted
            << " / " << retire.accepted << " accepted; anchor error " << drift << " m drifted, " << meanError(keep)
            << " m keeping all, " << meanError(retire) << " m retiring\n";
  EXPECT_LT(meanError(retire), 1.5 * meanError(keep) + 0.05);
  EXPECT_LT(meanError(retire) * 3.0, drift);
}

TEST(HiTMap, ACorrectionMovesEachSubmapRigidlyWithItsAnchorAndLeavesTheLiveRoadmapAlone) {
  Drive d("scene:campus", realParams());
  const std::vector<Vec2> loop1 = {{2.0, 2.3}, {20.6, 2.3}, {20.6, 22.6}, {2.0, 22.6}, {2.0, 2.3}, {12.0, 2.3}};
  const auto poses = routePoses(d.world, loop1, 0.25);
  DriveOptions o;
  o.lidar = true;
  o.drift.yaw_bias_per_m = 0.002;
  o.drift.trans_noise_per_m = 0.01;
  o.place_recognition = true;
  o.recognizer.exclude_recent = 3;
  // Positions before the frame: submap vertices in O and in their anchors, live vertices in O.
  struct Snapshot {
    std::vector<std::vector<Vec2>> in_odom, in_anchor;
    std::vector<Pose2> anchors;
    std::vector<hitmap::roadmap::RoadmapVertex> live;
  };
  auto snapshot = [&]() {
    Snapshot s;
    const auto& t = d.map->topology();
    for (std::size_t i = 0; i < t.submapCount(); ++i) {
      const auto sm = t.submap(static_cast<int>(i));
      s.anchors.push_back(t.anchorInOdometry(static_cast<int>(i)));
      s.in_odom.emplace_back();
      s.in_anchor.emplace_back();
      for (std::uint32_t v = 0; v < sm->vertexCount(); ++v) {
        s.in_odom.back().push_back(t.positionInOdometry(static_cast<int>(i), v));
        s.in_anchor.back().push_back(sm->positionInAnchor(v));
      }
    }
    s.live = d.map->roadmap().vertices();
    return s;
  };
  Snapshot prev;
  int checked = 0;
  d.run(poses, o, [&](std::size_t) {
    const auto& f = d.map->lastFrame();
    if (f.correction && !prev.anchors.empty()) {
      const Snapshot now = snapshot();
      const auto& t = d.map->topology();
      for (std::size_t i = 0; i < prev.anchors.size(); ++i) {
        // The rigid motion of submap i's anchor in O; every old vertex moves with it, inside it nothing moves.
        const Pose2 delta = now.anchors[i] * prev.anchors[i].inverse();
        for (std::size_t v = 0; v < prev.in_odom[i].size(); ++v) {
          EXPECT_LT((now.in_anchor[i][v] - prev.in_anchor[i][v]).norm(), 1e-12);
          EXPECT_LT((now.in_odom[i][v] - delta * prev.in_odom[i][v]).norm(), 1e-9);
        }
      }
      // The current submap is the live window's frame: it does not move in O.
      const int c = t.currentId();
      if (c < static_cast<int>(prev.anchors.size())) {
        EXPECT_LT((now.anchors[c].translation() - prev.anchors[c].translation()).norm(), 1e-9);
      }
      // Live vertices that stayed keep their positions exactly.
      for (const auto& v : prev.live) {
        if (const auto* w = d.map->roadmap().findVertex(v.uid)) {
          EXPECT_EQ(w->position_O, v.position_O);
        }
      }
      ++checked;
    }
    prev = snapshot();
  });
  EXPECT_GT(checked, 0) << "the route should close a loop";
}

// Stored bytes per square metre explored (the area the GEM-like global map of the same frames knows), for the
// two configurations, and against that global map.
TEST(HiTMap, StoredSubmapsCostLittlePerSquareMetreExploredAndFarLessThanTheGlobalElevationMap) {
  struct Case {
    const char* name;
    HiTMap::Params params;
    bool lidar;
    double max_bytes_per_m2;
  };
  for (const Case& c : {Case{"sim", simParams(), false, 100.0}, Case{"real", realParams(), true, 20.0}}) {
    SCOPED_TRACE(std::string(c.name) + ", seed 1");
    Drive d("scene:campus", c.params);
    const auto poses = routePoses(d.world, {{2.0, 2.3}, {20.6, 2.3}, {20.6, 22.6}, {2.0, 22.6}, {2.0, 2.3}}, 0.13);
    hitmap::map::GlobalElevationMap gem(hitmap::map::GlobalElevationMap::Params::fromLocal(c.params.mapper.elevation));
    DriveOptions o;
    o.lidar = c.lidar;
    // The global map sees what the local one saw: the same frames, re-captured with the same seed.
    Rng rng(o.seed);
    hitmap::sim::DepthCamera camera(*d.caster, hitmap::sim::DepthCamera::Params{});
    hitmap::sim::Lidar lidar(*d.caster, hitmap::sim::Lidar::Params{});
    hitmap::sim::SensorFrame frame;
    d.run(poses, o, [&](std::size_t i) {
      if (d.map->lastFrame().new_submap) gem.beginSubmap(d.map->lastFrame().submap_id, poses[i]);
      if (c.lidar)
        lidar.capture(poses[i], rng, frame);
      else
        camera.capture(poses[i], rng, frame);
      gem.integrate(frame.cloud, frame.T_W_S, d.world.groundHeight(poses[i].x, poses[i].y));
    });
    const double res = c.params.mapper.elevation.resolution_m;
    const double explored_m2 = static_cast<double>(gem.knownCellCount()) * res * res;
    const double submaps = static_cast<double>(d.map->topology().submapBytes());
    const double stored = static_cast<double>(d.map->memory().topology);
    std::cout << c.name << ": explored " << explored_m2 << " m2, stored submaps " << submaps << " B ("
              << submaps / explored_m2 << " B/m2), whole topology layer " << stored << " B (" << stored / explored_m2
              << " B/m2), GlobalElevationMap " << gem.memoryBytes() << " B (" << gem.memoryBytes() / stored
              << "x the topology layer), active " << d.map->memory().active() << " B\n";
    EXPECT_GT(explored_m2, 200.0);
    EXPECT_LE(submaps / explored_m2, c.max_bytes_per_m2);
    EXPECT_GE(static_cast<double>(gem.memoryBytes()), 10.0 * stored);
  }
}
