#include "hitmap/state_spaces/HiTMapPlannerData.h"

#include <gtest/gtest.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/graphml.hpp>
#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <ompl/base/PlannerDataStorage.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"
#include "hitmap/frontier/FrontierDetector.h"
#include "hitmap/roadmap/Roadmap.h"
#include "hitmap/state_spaces/LocalMapSpace.h"
#include "hitmap/topology/LocalArea.h"
#include "hitmap/topology/Topology.h"
#include "support/Expect.h"
#include "support/OccupancyMaps.h"

namespace ob = ompl::base;
namespace pt = boost::property_tree;

using hitmap::Pose2;
using hitmap::Rng;
using hitmap::Vec2;
using hitmap::Vec2i;
using hitmap::map::CellClass;
using hitmap::state_spaces::GraphEdgeLayer;
using hitmap::state_spaces::GraphVertexKind;
using hitmap::state_spaces::HiTMapEdge;
using hitmap::state_spaces::HiTMapVertex;
using hitmap::state_spaces::positionOf;
using hitmap::test::errorOf;
using hitmap::test::expectContains;
using hitmap::test::ScratchDir;
using hitmap::topology::LocalArea;
using hitmap::topology::LocalAreaEdgeKind;
using hitmap::topology::SubmapEdgeKind;
using hitmap::topology::Topology;

namespace {

constexpr std::uint64_t kSeed = 20240611;  // the pillars of the synthetic world
constexpr int kK = 3;                     // cells per lattice interval (0.3 m at 0.1 m)
constexpr double kRes = 0.1;
constexpr int kWindow = 50;               // 5 m local map

const bool kQuietOmpl = [] {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  return true;
}();

// A robot driving 12 m east through a strip of seeded 2 x 2 pillars, unknown land north of y = 1.2 m (a
// frontier all along), frames as the HiTMap facade runs them; then an accepted loop from submap 0 to the current
// one, measured off, and a pose-graph correction, so the anchors in O are not where they were created.
struct Scene {
  hitmap::map::OccupancyGrid map;
  hitmap::roadmap::Roadmap roadmap{hitmap::roadmap::Roadmap::Params{0.3}};
  Topology topology{Topology::Params{}};
  LocalArea area{LocalArea::Params{}};
  std::set<std::pair<int, int>> pillars;  // lower-left global cells

  Scene() {
    Rng rng(kSeed);
    while (pillars.size() < 30) {
      const int gx = static_cast<int>(rng.uniformInt(-20, 140)), gy = static_cast<int>(rng.uniformInt(-18, 8));
      if (gy >= -5 && gy <= 4) continue;  // keep the robot's lane clear
      pillars.insert({gx, gy});
    }
    const auto world = [this](int gx, int gy) {
      if (gy >= 12) return CellClass::Unknown;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx)
          if (pillars.count({gx - dx, gy - dy})) return CellClass::NonTraversable;
      return CellClass::Traversable;
    };
    hitmap::frontier::FrontierDetector detector(hitmap::frontier::FrontierDetector::Params{});
    hitmap::frontier::FrontierResult fr;
    for (int step = 0; step <= 40; ++step) {
      const Vec2i origin(-kWindow / 2 + kK * step, -kWindow / 2);
      map = hitmap::test::makeMap(kWindow, kRes, origin, world);
      detector.update(map.grid, map.classes, map.free, kWindow / 2, kWindow / 2, fr);
      const auto frame = static_cast<std::uint32_t>(1 + step);
      topology.advance(Pose2(kK * kRes * step, 0.0, 0.0), frame, kK, kRes);
      topology.freeze(roadmap.update(map, &fr, frame, topology.currentId()));
    }
    hitmap::topology::LoopRecord loop;
    loop.from = 0;
    loop.to = topology.currentId();
    loop.frame = 41;
    loop.accepted = true;
    const Pose2 measured = topology.submap(0)->anchorOdometry().inverse() *
                           topology.submap(loop.to)->anchorOdometry() * Pose2(0.3, -0.2, 0.03);
    topology.addLoop(loop, measured, {});
    topology.correct();
    area.build(topology, roadmap, &map);
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

ob::SpaceInformationPtr areaSpace() {
  return hitmap::state_spaces::makeGraphSpaceInformation(hitmap::state_spaces::graphBounds(scene().area, 1.0));
}
ob::SpaceInformationPtr topologySpace() {
  return hitmap::state_spaces::makeGraphSpaceInformation(hitmap::state_spaces::graphBounds(scene().topology, 1.0));
}

const HiTMapVertex& hitmapVertex(const ob::PlannerData& pd, unsigned i) {
  const auto* v = dynamic_cast<const HiTMapVertex*>(&pd.getVertex(i));
  if (v == nullptr) throw std::runtime_error("vertex " + std::to_string(i) + " is not a HiTMapVertex");
  return *v;
}
const HiTMapEdge& hitmapEdge(const ob::PlannerData& pd, unsigned a, unsigned b) {
  const auto* e = dynamic_cast<const HiTMapEdge*>(&pd.getEdge(a, b));
  if (e == nullptr) throw std::runtime_error("edge " + std::to_string(a) + "->" + std::to_string(b) + " is not a HiTMapEdge");
  return *e;
}
double weightOf(const ob::PlannerData& pd, unsigned a, unsigned b) {
  ob::Cost w(-1.0);
  EXPECT_TRUE(pd.getEdgeWeight(a, b, &w));
  return w.value();
}

// Every vertex (state, tags) and directed edge (kind, length, weight) of b equals a's.
void expectSameGraph(const ob::PlannerData& a, const ob::PlannerData& b) {
  ASSERT_EQ(a.numVertices(), b.numVertices());
  ASSERT_EQ(a.numEdges(), b.numEdges());
  for (unsigned i = 0; i < a.numVertices(); ++i) {
    EXPECT_EQ(positionOf(a.getVertex(i).getState()), positionOf(b.getVertex(i).getState())) << "vertex " << i;
    const HiTMapVertex &va = hitmapVertex(a, i), &vb = hitmapVertex(b, i);
    EXPECT_EQ(va.kind(), vb.kind());
    EXPECT_EQ(va.submap(), vb.submap());
    EXPECT_EQ(va.index(), vb.index());
    EXPECT_EQ(va.isFrontier(), vb.isFrontier());
    EXPECT_EQ(va.getTag(), vb.getTag());
    std::vector<unsigned> ta, tb;
    a.getEdges(i, ta);
    b.getEdges(i, tb);
    std::sort(ta.begin(), ta.end());
    std::sort(tb.begin(), tb.end());
    ASSERT_EQ(ta, tb) << "out-edges of vertex " << i;
    for (unsigned j : ta) {
      const HiTMapEdge &ea = hitmapEdge(a, i, j), &eb = hitmapEdge(b, i, j);
      EXPECT_EQ(ea.layer(), eb.layer());
      EXPECT_STREQ(ea.kindName(), eb.kindName());
      EXPECT_EQ(ea.length(), eb.length());
      EXPECT_EQ(weightOf(a, i, j), weightOf(b, i, j));
    }
  }
}

// GraphML read back as XML: per node and per edge, attribute name -> text.
struct ParsedGraphML {
  std::map<std::string, std::pair<std::string, std::string>> keys;  // name -> (for, type)
  std::string edgedefault;
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> nodes;  // id, data
  struct Edge {
    std::string source, target;
    std::map<std::string, std::string> data;
  };
  std::vector<Edge> edges;
};

ParsedGraphML parseGraphML(const std::string& xml) {
  std::istringstream in(xml);
  pt::ptree tree;
  pt::read_xml(in, tree);
  ParsedGraphML out;
  std::map<std::string, std::string> name_of;
  const pt::ptree& root = tree.get_child("graphml");
  for (const auto& [tag, child] : root) {
    if (tag != "key") continue;
    // The attribute names hold dots, ptree's default path separator.
    const pt::ptree& a = child.get_child("<xmlattr>");
    const std::string name = a.get<std::string>(pt::ptree::path_type("attr.name", '/'));
    name_of[a.get<std::string>("id")] = name;
    out.keys[name] = {a.get<std::string>("for"), a.get<std::string>(pt::ptree::path_type("attr.type", '/'))};
  }
  const pt::ptree& graph = root.get_child("graph");
  out.edgedefault = graph.get<std::string>("<xmlattr>.edgedefault");
  auto dataOf = [&](const pt::ptree& element) {
    std::map<std::string, std::string> data;
    for (const auto& [tag, d] : element)
      if (tag == "data") data[name_of.at(d.get<std::string>("<xmlattr>.key"))] = d.data();
    return data;
  };
  for (const auto& [tag, child] : graph) {
    if (tag == "node") out.nodes.push_back({child.get<std::string>("<xmlattr>.id"), dataOf(child)});
    if (tag == "edge")
      out.edges.push_back({child.get<std::string>("<xmlattr>.source"), child.get<std::string>("<xmlattr>.target"),
                           dataOf(child)});
  }
  return out;
}

// Checks the GraphML of pd attribute by attribute.
void expectGraphMLOf(const ob::PlannerData& pd, const std::string& xml) {
  const ParsedGraphML g = parseGraphML(xml);
  EXPECT_EQ(g.edgedefault, "directed");
  const std::map<std::string, std::pair<std::string, std::string>> keys = {
      {"x", {"node", "double"}},       {"y", {"node", "double"}},          {"tag", {"node", "int"}},
      {"submap", {"node", "int"}},     {"index", {"node", "long"}},        {"frontier", {"node", "boolean"}},
      {"vertex_kind", {"node", "string"}}, {"edge_kind", {"edge", "string"}}, {"length", {"edge", "double"}},
      {"weight", {"edge", "double"}}};
  EXPECT_EQ(g.keys, keys);
  ASSERT_EQ(g.nodes.size(), pd.numVertices());
  for (unsigned i = 0; i < pd.numVertices(); ++i) {
    const auto& [id, d] = g.nodes[i];
    EXPECT_EQ(id, "n" + std::to_string(i));
    ASSERT_EQ(d.size(), 7u) << "node " << i << " lacks attributes";
    const HiTMapVertex& v = hitmapVertex(pd, i);
    const Vec2 p = positionOf(v.getState());
    EXPECT_EQ(std::stod(d.at("x")), p.x()) << "node " << i;  // full precision: exact
    EXPECT_EQ(std::stod(d.at("y")), p.y()) << "node " << i;
    EXPECT_EQ(std::stoi(d.at("tag")), v.getTag());
    EXPECT_EQ(std::stoi(d.at("submap")), v.submap());
    EXPECT_EQ(std::stol(d.at("index")), static_cast<long>(v.index()));
    EXPECT_EQ(d.at("frontier"), v.isFrontier() ? "1" : "0");
    EXPECT_EQ(d.at("vertex_kind"), v.kindName());
  }
  ASSERT_EQ(g.edges.size(), pd.numEdges());
  std::set<std::pair<unsigned, unsigned>> seen;
  for (const auto& e : g.edges) {
    ASSERT_EQ(e.data.size(), 3u);
    const auto a = static_cast<unsigned>(std::stoul(e.source.substr(1)));
    const auto b = static_cast<unsigned>(std::stoul(e.target.substr(1)));
    ASSERT_TRUE(pd.edgeExists(a, b)) << e.source << "->" << e.target;
    EXPECT_TRUE(seen.insert({a, b}).second) << "edge written twice";
    const HiTMapEdge& h = hitmapEdge(pd, a, b);
    EXPECT_EQ(e.data.at("edge_kind"), h.kindName());
    EXPECT_EQ(std::stod(e.data.at("length")), h.length());
    EXPECT_EQ(std::stod(e.data.at("weight")), weightOf(pd, a, b));
  }
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(PlannerDataExport, TheSceneHasEveryKindOfVertexAndEdge) {
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  const Scene& s = scene();
  ASSERT_EQ(s.topology.submapCount(), 3u);
  EXPECT_EQ(s.area.submaps().size(), 3u);  // the loop makes submap 0 a neighbour of the current one
  std::map<LocalAreaEdgeKind, int> kinds;
  for (const auto& e : s.area.edges()) ++kinds[e.kind];
  // (Stitches need a frozen vertex in the live window away from the pending joins: TopologyTest makes one.)
  for (auto k : {LocalAreaEdgeKind::Live, LocalAreaEdgeKind::Submap, LocalAreaEdgeKind::Cross, LocalAreaEdgeKind::Pending})
    EXPECT_GT(kinds[k], 0) << "no edge of kind " << static_cast<int>(k);
  int live_frontiers = 0, frozen_frontiers = 0;
  for (const auto& n : s.area.nodes()) (n.ref.isLive() ? live_frontiers : frozen_frontiers) += n.frontier;
  EXPECT_GT(live_frontiers, 0);
  EXPECT_GT(frozen_frontiers, 0);
  // Each node pair is one LocalArea edge, so the export adds exactly two PlannerData edges per edge.
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (const auto& e : s.area.edges()) pairs.insert(std::minmax(e.a, e.b));
  EXPECT_EQ(pairs.size(), s.area.edges().size());
}

TEST(PlannerDataExport, LocalAreaGivesOneVertexPerNodeAtItsPositionAndBothDirectionsOfEveryEdge) {
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  const Scene& s = scene();
  const auto si = areaSpace();
  ob::PlannerData pd(si);
  hitmap::state_spaces::exportLocalArea(s.area, si, pd);
  ASSERT_EQ(pd.numVertices(), s.area.nodes().size());
  EXPECT_EQ(pd.numEdges(), 2 * s.area.edges().size());
  for (unsigned i = 0; i < pd.numVertices(); ++i) {
    const auto& n = s.area.nodes()[i];
    const HiTMapVertex& v = hitmapVertex(pd, i);
    EXPECT_EQ(positionOf(v.getState()), n.position_O) << "vertex " << i;
    EXPECT_TRUE(si->satisfiesBounds(v.getState()));
    EXPECT_EQ(v.kind(), GraphVertexKind::Roadmap);
    EXPECT_EQ(v.submap(), n.ref.submap);
    EXPECT_EQ(v.index(), n.ref.index);
    EXPECT_EQ(v.isFrontier(), n.frontier);
    EXPECT_EQ(v.isLive(), n.ref.isLive());
    EXPECT_EQ(v.getTag(), n.ref.submap);
  }
  for (const auto& e : s.area.edges())
    for (auto [a, b] : {std::make_pair(e.a, e.b), std::make_pair(e.b, e.a)}) {
      ASSERT_TRUE(pd.edgeExists(a, b)) << a << "->" << b;
      const HiTMapEdge& h = hitmapEdge(pd, a, b);
      EXPECT_EQ(h.layer(), GraphEdgeLayer::Roadmap);
      EXPECT_EQ(h.localAreaKind(), e.kind);
      EXPECT_EQ(h.length(), static_cast<double>(e.length_m));
      EXPECT_EQ(weightOf(pd, a, b), static_cast<double>(e.length_m));
    }
  EXPECT_EQ(pd.numStartVertices() + pd.numGoalVertices(), 0u);

  // Exporting again into a used PlannerData replaces everything. OMPL 1.5.2's clear() alone keeps the start
  // marks and the state index (then addVertex drops vertices whose new state reuses an old state's memory).
  ASSERT_TRUE(pd.markStartState(pd.getVertex(0).getState()));
  for (int round = 0; round < 3; ++round) {
    hitmap::state_spaces::exportLocalArea(s.area, si, pd);
    ASSERT_EQ(pd.numVertices(), s.area.nodes().size()) << "round " << round;
    EXPECT_EQ(pd.numEdges(), 2 * s.area.edges().size());
    EXPECT_EQ(pd.numStartVertices(), 0u);
    for (unsigned i = 0; i < pd.numVertices(); ++i) {
      EXPECT_EQ(positionOf(pd.getVertex(i).getState()), s.area.nodes()[i].position_O);
      EXPECT_EQ(pd.vertexIndex(pd.getVertex(i)), i);
    }
  }

  // On the local map's own SpaceInformation the export is the same, but the merged submaps reach beyond the
  // window its bounds cover: why graphBounds exists.
  auto map = std::make_shared<hitmap::map::OccupancyGrid>(s.map);
  const auto local = hitmap::state_spaces::makeLocalMapSpaceInformation(map, {});
  ob::PlannerData on_local(local);
  hitmap::state_spaces::exportLocalArea(s.area, local, on_local);
  ASSERT_EQ(on_local.numVertices(), pd.numVertices());
  int outside = 0;
  for (unsigned i = 0; i < on_local.numVertices(); ++i) {
    EXPECT_EQ(positionOf(on_local.getVertex(i).getState()), s.area.nodes()[i].position_O);
    outside += !local->satisfiesBounds(on_local.getVertex(i).getState());
  }
  EXPECT_GT(outside, 0);
}

TEST(PlannerDataExport, TopologyGivesOneVertexPerSubmapAtItsCorrectedAnchorAndEdgesWithTheirKind) {
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  const Scene& s = scene();
  const Topology& t = s.topology;
  const auto si = topologySpace();
  ob::PlannerData pd(si);
  hitmap::state_spaces::exportTopology(t, si, pd);
  ASSERT_EQ(pd.numVertices(), t.submapCount());
  EXPECT_EQ(pd.numEdges(), 2 * t.edges().size());
  for (int id = 0; id < static_cast<int>(t.submapCount()); ++id) {
    const HiTMapVertex& v = hitmapVertex(pd, static_cast<unsigned>(id));
    EXPECT_EQ(positionOf(v.getState()), t.anchorInOdometry(id).translation()) << "submap " << id;
    EXPECT_EQ(v.kind(), GraphVertexKind::Anchor);
    EXPECT_EQ(v.submap(), id);
    EXPECT_EQ(v.index(), 0u);
    bool frontier = false;
    for (std::uint32_t i = 0; i < t.submap(id)->vertexCount(); ++i) frontier = frontier || t.isFrontier(id, i);
    EXPECT_EQ(v.isFrontier(), frontier);
  }
  // The correction moved submap 0 away from where it was created.
  EXPECT_GT((t.anchorInOdometry(0).translation() - t.submap(0)->anchorOdometry().translation()).norm(), 1e-3);
  std::map<SubmapEdgeKind, int> kinds;
  for (const auto& e : t.edges()) {
    ++kinds[e.kind];
    const double length = (t.anchorInOdometry(e.a).translation() - t.anchorInOdometry(e.b).translation()).norm();
    for (auto [a, b] : {std::make_pair(e.a, e.b), std::make_pair(e.b, e.a)}) {
      const auto ua = static_cast<unsigned>(a), ub = static_cast<unsigned>(b);
      ASSERT_TRUE(pd.edgeExists(ua, ub));
      const HiTMapEdge& h = hitmapEdge(pd, ua, ub);
      EXPECT_EQ(h.layer(), GraphEdgeLayer::Topology);
      EXPECT_EQ(h.submapKind(), e.kind);
      EXPECT_DOUBLE_EQ(h.length(), length);
      EXPECT_EQ(weightOf(pd, ua, ub), h.length());
    }
  }
  EXPECT_EQ(kinds[SubmapEdgeKind::Sequential], 2);
  EXPECT_EQ(kinds[SubmapEdgeKind::Loop], 1);

  // The helper's bounds are the anchors' box plus the margin, exactly.
  const hitmap::Bounds2 b = hitmap::state_spaces::graphBounds(t, 0.5);
  double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
  for (int id = 0; id < static_cast<int>(t.submapCount()); ++id) {
    const Vec2 p = t.anchorInOdometry(id).translation();
    min_x = std::min(min_x, p.x()), max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y()), max_y = std::max(max_y, p.y());
  }
  EXPECT_EQ(b.min_x, min_x - 0.5);
  EXPECT_EQ(b.max_x, max_x + 0.5);
  EXPECT_EQ(b.min_y, min_y - 0.5);
  EXPECT_EQ(b.max_y, max_y + 0.5);
  for (unsigned i = 0; i < pd.numVertices(); ++i) EXPECT_TRUE(si->satisfiesBounds(pd.getVertex(i).getState()));
}

TEST(PlannerDataExport, DerivedTagsSurviveCloneAndNameTheirKind) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::State* state = space->allocState();
  const HiTMapVertex v(state, GraphVertexKind::Roadmap, 4, 17, true);
  std::unique_ptr<ob::PlannerDataVertex> vc(v.clone());
  const auto* c = dynamic_cast<const HiTMapVertex*>(vc.get());
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->getState(), state);
  EXPECT_EQ(c->kind(), GraphVertexKind::Roadmap);
  EXPECT_EQ(c->submap(), 4);
  EXPECT_EQ(c->index(), 17u);
  EXPECT_TRUE(c->isFrontier());
  EXPECT_FALSE(c->isLive());
  EXPECT_EQ(c->getTag(), 4);
  EXPECT_TRUE(*c == v);  // same state: the same vertex for PlannerData
  EXPECT_STREQ(HiTMapVertex(state, GraphVertexKind::Anchor, 2, 0, false).kindName(), "anchor");
  EXPECT_STREQ(hitmap::state_spaces::vertexKindName(ob::PlannerDataVertex(state)), "plain");

  const std::vector<std::pair<LocalAreaEdgeKind, const char*>> roadmap = {
      {LocalAreaEdgeKind::Live, "live"}, {LocalAreaEdgeKind::Submap, "submap"},
      {LocalAreaEdgeKind::Cross, "cross"}, {LocalAreaEdgeKind::Pending, "pending"},
      {LocalAreaEdgeKind::Stitch, "stitch"}};
  for (const auto& [kind, name] : roadmap) {
    const HiTMapEdge e(kind, 0.42);
    std::unique_ptr<ob::PlannerDataEdge> ec(e.clone());
    const auto* c2 = dynamic_cast<const HiTMapEdge*>(ec.get());
    ASSERT_NE(c2, nullptr);
    EXPECT_EQ(c2->layer(), GraphEdgeLayer::Roadmap);
    EXPECT_EQ(c2->localAreaKind(), kind);
    EXPECT_EQ(c2->length(), 0.42);
    EXPECT_STREQ(c2->kindName(), name);
    expectContains(errorOf([&] { c2->submapKind(); }), {"HiTMapEdge", name, "no SubmapEdgeKind"});
  }
  const std::vector<std::pair<SubmapEdgeKind, const char*>> topo = {{SubmapEdgeKind::Sequential, "sequential"},
                                                                    {SubmapEdgeKind::Loop, "loop"},
                                                                    {SubmapEdgeKind::Adjacent, "adjacent"},
                                                                    {SubmapEdgeKind::Bridged, "bridged"}};
  for (const auto& [kind, name] : topo) {
    const HiTMapEdge e(kind, 5.5);
    std::unique_ptr<ob::PlannerDataEdge> ec(e.clone());
    const auto* c2 = dynamic_cast<const HiTMapEdge*>(ec.get());
    ASSERT_NE(c2, nullptr);
    EXPECT_EQ(c2->layer(), GraphEdgeLayer::Topology);
    EXPECT_EQ(c2->submapKind(), kind);
    EXPECT_EQ(c2->length(), 5.5);
    EXPECT_STREQ(c2->kindName(), name);
    expectContains(errorOf([&] { c2->localAreaKind(); }), {"HiTMapEdge", name, "no LocalAreaEdgeKind"});
  }
  EXPECT_STREQ(hitmap::state_spaces::edgeKindName(ob::PlannerDataEdge()), "plain");
  space->freeState(state);
}

TEST(PlannerDataExport, GraphMLCarriesEveryAttributeAndParsesBackEqual) {
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  const ScratchDir dir;
  const auto si = areaSpace();
  ob::PlannerData area(si);
  hitmap::state_spaces::exportLocalArea(scene().area, si, area);
  std::ostringstream xml;
  hitmap::state_spaces::writeGraphML(area, xml);
  expectGraphMLOf(area, xml.str());
  hitmap::state_spaces::writeGraphMLFile(area, dir.file("area.graphml"));
  EXPECT_EQ(slurp(dir.file("area.graphml")), xml.str());

  const auto tsi = topologySpace();
  ob::PlannerData topo(tsi);
  hitmap::state_spaces::exportTopology(scene().topology, tsi, topo);
  std::ostringstream txml;
  hitmap::state_spaces::writeGraphML(topo, txml);
  expectGraphMLOf(topo, txml.str());
  EXPECT_NE(txml.str().find(">loop</data>"), std::string::npos);
  EXPECT_NE(txml.str().find(">anchor</data>"), std::string::npos);

  // OMPL's own writer keeps only coords and weight: what this writer is for.
  std::ostringstream stock;
  area.printGraphML(stock);
  EXPECT_EQ(stock.str().find("frontier"), std::string::npos);
}

// Boost's GraphML reader (the standard one in C++; networkx reads the same format) takes the file and finds
// every node and edge with the attributes declared and typed.
TEST(PlannerDataExport, GraphMLLoadsWithBoostReadGraphml) {
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  const auto si = areaSpace();
  ob::PlannerData area(si);
  hitmap::state_spaces::exportLocalArea(scene().area, si, area);
  std::stringstream xml;
  hitmap::state_spaces::writeGraphML(area, xml);

  struct Node {
    double x = 0, y = 0;
    int submap = 0;
    bool frontier = false;
    std::string kind;
  };
  struct Link {
    double length = 0, weight = 0;
    std::string kind;
  };
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, Node, Link>;
  Graph g;
  boost::dynamic_properties dp(boost::ignore_other_properties);
  dp.property("x", boost::get(&Node::x, g));
  dp.property("y", boost::get(&Node::y, g));
  dp.property("submap", boost::get(&Node::submap, g));
  dp.property("frontier", boost::get(&Node::frontier, g));
  dp.property("vertex_kind", boost::get(&Node::kind, g));
  dp.property("length", boost::get(&Link::length, g));
  dp.property("weight", boost::get(&Link::weight, g));
  dp.property("edge_kind", boost::get(&Link::kind, g));
  boost::read_graphml(xml, g, dp);

  ASSERT_EQ(boost::num_vertices(g), area.numVertices());
  ASSERT_EQ(boost::num_edges(g), area.numEdges());
  const auto& nodes = scene().area.nodes();
  std::size_t frontier = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    EXPECT_EQ(g[i].x, nodes[i].position_O.x());  // written in shortest exact form: equal, not near
    EXPECT_EQ(g[i].y, nodes[i].position_O.y());
    EXPECT_EQ(g[i].submap, nodes[i].ref.submap);
    EXPECT_EQ(g[i].frontier, nodes[i].frontier);
    EXPECT_EQ(g[i].kind, "roadmap");
    frontier += g[i].frontier;
  }
  EXPECT_GT(frontier, 0u);
  std::set<std::string> kinds;
  for (auto [e, end] = boost::edges(g); e != end; ++e) {
    EXPECT_EQ(g[*e].length, g[*e].weight);
    kinds.insert(g[*e].kind);
  }
  EXPECT_EQ(kinds.size(), 4u);  // live, submap, cross and pending edges all present
}

TEST(PlannerDataExport, GraphvizHasEveryVertexAtItsPositionAndEveryEdgeOnceWithItsColour) {
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  const ScratchDir dir;
  for (const bool topology : {false, true}) {
    SCOPED_TRACE(topology ? "topology" : "local area");
    const auto si = topology ? topologySpace() : areaSpace();
    ob::PlannerData pd(si);
    if (topology)
      hitmap::state_spaces::exportTopology(scene().topology, si, pd);
    else
      hitmap::state_spaces::exportLocalArea(scene().area, si, pd);
    std::ostringstream dot;
    hitmap::state_spaces::writeGraphviz(pd, dot);
    const std::string text = dot.str();
    EXPECT_EQ(text.rfind("digraph hitmap {\n", 0), 0u);
    EXPECT_EQ(text.substr(text.size() - 2), "}\n");
    // The value of attribute `name` in a line (the first `, name="` in it).
    const auto attribute = [](const std::string& line, const std::string& name) {
      const std::string key = ", " + name + "=\"";
      const std::size_t at = line.find(key);
      if (at == std::string::npos) return std::string();
      const std::size_t from = at + key.size();
      return line.substr(from, line.find('"', from) - from);
    };
    std::set<unsigned> nodes;
    std::set<std::pair<unsigned, unsigned>> pairs;
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
      unsigned a = 0, b = 0;
      double x = 0.0, y = 0.0;
      if (std::sscanf(line.c_str(), "  %u -> %u [dir=none,", &a, &b) == 2) {
        EXPECT_LT(a, b);
        ASSERT_TRUE(pd.edgeExists(a, b) && pd.edgeExists(b, a)) << line;
        EXPECT_TRUE(pairs.insert({a, b}).second) << line;
        const std::string kind = hitmapEdge(pd, a, b).kindName();
        const std::map<std::string, std::string> colours = {{"live", "black"},       {"submap", "gray60"},
                                                            {"cross", "darkgreen"},  {"pending", "orange"},
                                                            {"sequential", "blue"},  {"loop", "red"},
                                                            {"adjacent", "purple"}};
        EXPECT_EQ(attribute(line, "color"), colours.at(kind)) << line;
      } else if (std::sscanf(line.c_str(), "  %u [pos=\"%lf,%lf!\"", &a, &x, &y) == 3) {
        ASSERT_LT(a, pd.numVertices());
        EXPECT_TRUE(nodes.insert(a).second);
        const Vec2 p = positionOf(pd.getVertex(a).getState());
        EXPECT_NEAR(x, p.x(), 5e-5) << line;
        EXPECT_NEAR(y, p.y(), 5e-5) << line;
        const HiTMapVertex& v = hitmapVertex(pd, a);
        const std::string colour = v.kind() == GraphVertexKind::Anchor ? "blue"
                                   : v.isFrontier()                    ? "red"
                                   : v.isLive()                        ? "black"
                                                                       : "gray50";
        EXPECT_EQ(attribute(line, "color"), colour) << line;
        if (v.kind() == GraphVertexKind::Anchor) {
          EXPECT_EQ(attribute(line, "label"), std::to_string(v.submap()));
        }
      } else {
        EXPECT_EQ(line.find("->"), std::string::npos) << "an edge not written as an undirected pair: " << line;
      }
    }
    EXPECT_EQ(nodes.size(), pd.numVertices());
    EXPECT_EQ(2 * pairs.size(), pd.numEdges());  // every edge has both directions: one undirected line each
    hitmap::state_spaces::writeGraphvizFile(pd, dir.file("g.dot"));
    EXPECT_EQ(slurp(dir.file("g.dot")), text);
  }
}

TEST(PlannerDataStorageRoundTrip, RestoresPositionsEdgesWeightsAndTheDerivedTags) {
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  const ScratchDir dir;
  for (const bool topology : {false, true}) {
    SCOPED_TRACE(topology ? "topology" : "local area");
    const auto si = topology ? topologySpace() : areaSpace();
    ob::PlannerData pd(si);
    if (topology)
      hitmap::state_spaces::exportTopology(scene().topology, si, pd);
    else
      hitmap::state_spaces::exportLocalArea(scene().area, si, pd);
    const std::string path = dir.file(topology ? "topology.pdat" : "area.pdat");
    hitmap::state_spaces::storePlannerData(pd, path);

    // Into a PlannerData on another SpaceInformation over an equal space (what a later process has).
    const auto fresh = topology ? topologySpace() : areaSpace();
    ob::PlannerData back(fresh);
    hitmap::state_spaces::loadPlannerData(path, back);
    expectSameGraph(pd, back);

    // The file is OMPL's own format: the stock loader reads it, and our loader reads the stock writer's.
    ob::PlannerData stock(fresh);
    ob::PlannerDataStorage().load(path.c_str(), stock);
    expectSameGraph(pd, stock);
    const std::string stock_path = dir.file("stock.pdat");
    ob::PlannerDataStorage().store(pd, stock_path.c_str());
    EXPECT_EQ(slurp(stock_path), slurp(path));
    ob::PlannerData again(fresh);
    hitmap::state_spaces::loadPlannerData(stock_path, again);
    expectSameGraph(pd, again);
  }
}

TEST(PlannerDataStorageRoundTrip, BadFilesAndMismatchedSpacesThrowNamingTheFile) {
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  const ScratchDir dir;
  const auto si = areaSpace();
  ob::PlannerData pd(si);
  hitmap::state_spaces::exportLocalArea(scene().area, si, pd);
  const std::string path = dir.file("area.pdat");
  hitmap::state_spaces::storePlannerData(pd, path);

  ob::PlannerData back(si);
  const std::string missing = dir.file("missing.pdat");
  expectContains(errorOf([&] { hitmap::state_spaces::loadPlannerData(missing, back); }), {missing, "cannot open"});
  const std::string junk = dir.write("junk.pdat", "this is not an archive\n");
  expectContains(errorOf([&] { hitmap::state_spaces::loadPlannerData(junk, back); }), {junk, "not a PlannerData archive"});
  const std::string empty = dir.write("empty.pdat", "");
  expectContains(errorOf([&] { hitmap::state_spaces::loadPlannerData(empty, back); }), {empty, "not a PlannerData archive"});
  const std::string bytes = slurp(path);
  // Archives that end in the vertices and in the edges (nothing read may leak: the ASan build checks it).
  for (const std::size_t keep : {bytes.size() / 40, bytes.size() / 2}) {
    const std::string cut = dir.write("cut.pdat", bytes.substr(0, keep));
    expectContains(errorOf([&] { hitmap::state_spaces::loadPlannerData(cut, back); }), {cut, "cannot read the PlannerData archive"});
    EXPECT_EQ(back.numVertices(), 0u) << "a failed load leaves the PlannerData empty";
    EXPECT_EQ(back.numEdges(), 0u);
  }

  auto se2 = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::SE2StateSpace>());
  ob::PlannerData on_se2(se2);
  expectContains(errorOf([&] { hitmap::state_spaces::loadPlannerData(path, on_se2); }),
                 {path, "state space signature", "does not match"});
  EXPECT_EQ(on_se2.numVertices(), 0u);

  // Export preconditions.
  expectContains(errorOf([&] { hitmap::state_spaces::exportLocalArea(scene().area, se2, on_se2); }),
                 {"exportLocalArea", "RealVectorStateSpace(2)"});
  ob::PlannerData other(areaSpace());
  expectContains(errorOf([&] { hitmap::state_spaces::exportTopology(scene().topology, si, other); }),
                 {"exportTopology", "another state space"});
  expectContains(errorOf([&] { hitmap::state_spaces::graphBounds(scene().topology, 0.0); }), {"graphBounds", "margin_m"});
  expectContains(errorOf([&] { hitmap::state_spaces::makeGraphSpaceInformation(hitmap::Bounds2{1.0, 1.0, 0.0, 2.0}); }),
                 {"makeGraphSpaceInformation", "non-empty"});

  // Writers into a directory that does not exist name the path.
  const std::string nowhere = dir.file("no/such/dir/g.graphml");
  expectContains(errorOf([&] { hitmap::state_spaces::writeGraphMLFile(pd, nowhere); }), {nowhere});
  expectContains(errorOf([&] { hitmap::state_spaces::storePlannerData(pd, nowhere); }), {nowhere});
  EXPECT_FALSE(std::filesystem::exists(dir.file("no")));
}
