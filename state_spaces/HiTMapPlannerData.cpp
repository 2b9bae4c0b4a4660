#include "hitmap/state_spaces/HiTMapPlannerData.h"

// The archive headers come before BOOST_CLASS_EXPORT_IMPLEMENT: it instantiates the pointer serializers for
// the archives included so far, and PlannerDataStorage uses the binary ones.
#include <boost/archive/archive_exception.hpp>
#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/graphml.hpp>
#include <boost/property_map/dynamic_property_map.hpp>
#include <ompl/base/PlannerDataStorage.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/io/AtomicFile.h"
#include "hitmap/state_spaces/LocalMapSpace.h"

BOOST_CLASS_EXPORT_IMPLEMENT(hitmap::state_spaces::HiTMapVertex)
BOOST_CLASS_EXPORT_IMPLEMENT(hitmap::state_spaces::HiTMapEdge)

namespace hitmap::state_spaces {

namespace ob = ompl::base;

namespace {

constexpr std::uint8_t kLocalAreaKinds = 5;  // LocalAreaEdgeKind::Live .. Stitch
constexpr std::uint8_t kSubmapKinds = 4;     // SubmapEdgeKind::Sequential .. Bridged
constexpr const char* kLocalAreaNames[kLocalAreaKinds] = {"live", "submap", "cross", "pending", "stitch"};
constexpr const char* kSubmapNames[kSubmapKinds] = {"sequential", "loop", "adjacent", "bridged"};

// PlannerData::clear() in OMPL 1.5.2 keeps its state-to-index map and its start and goal index lists: a cleared
// PlannerData still reports the old start/goal vertices, and addVertex() takes a new state allocated where an
// old one was for that old vertex and drops it (seen: 1000 vertices added after a clear() kept 829). A
// subclass may name the protected members; the member pointers then reach them on any PlannerData.
struct PlannerDataReset : ob::PlannerData {
  static void reset(ob::PlannerData& pd) {
    pd.clear();
    (pd.*(&PlannerDataReset::stateIndexMap_)).clear();
    (pd.*(&PlannerDataReset::startVertexIndices_)).clear();
    (pd.*(&PlannerDataReset::goalVertexIndices_)).clear();
  }
};

// Checks what both exports need and clears pd.
void prepare(const ob::SpaceInformationPtr& si, ob::PlannerData& pd, const std::string& who) {
  if (!si) throw Error(who + ": no SpaceInformation (null pointer)");
  const ob::StateSpacePtr& space = si->getStateSpace();
  const auto* rv = dynamic_cast<const ob::RealVectorStateSpace*>(space.get());
  if (rv == nullptr || rv->getDimension() != 2)
    throw Error(who + ": the state space must be RealVectorStateSpace(2), got '" + space->getName() +
                "' of dimension " + std::to_string(space->getDimension()));
  // decoupleFromPlanner() copies the states with pd's space, and our own copies are freed with si's.
  if (!pd.getSpaceInformation() || pd.getSpaceInformation()->getStateSpace() != space)
    throw Error(who + ": the PlannerData is built on another state space than the SpaceInformation given");
  PlannerDataReset::reset(pd);
}

// Vertices are added with states we allocate; pd copies them (decoupleFromPlanner) and ours are freed. On an
// exception pd is cleared before ours go, so it never points at freed states.
class StateBatch {
 public:
  explicit StateBatch(const ob::SpaceInformationPtr& si) : si_(si) {}
  StateBatch(const StateBatch&) = delete;
  StateBatch& operator=(const StateBatch&) = delete;
  ~StateBatch() {
    for (ob::State* s : states_) si_->freeState(s);
  }
  const ob::State* at(const Vec2& p_O) {
    ob::State* s = si_->allocState();
    states_.push_back(s);
    setPosition(s, p_O);
    return s;
  }

 private:
  ob::SpaceInformationPtr si_;
  std::vector<ob::State*> states_;
};

void addEdgePair(ob::PlannerData& pd, unsigned a, unsigned b, const HiTMapEdge& edge) {
  const ob::Cost weight(edge.length());
  if (!pd.edgeExists(a, b)) pd.addEdge(a, b, edge, weight);
  if (a != b && !pd.edgeExists(b, a)) pd.addEdge(b, a, edge, weight);
}

template <typename Fill>
void fillPlannerData(const ob::SpaceInformationPtr& si, ob::PlannerData& pd, Fill fill) {
  StateBatch states(si);
  try {
    fill(states);
    pd.decoupleFromPlanner();
  } catch (...) {
    PlannerDataReset::reset(pd);
    throw;
  }
}

void checkMargin(double margin_m, const char* who) {
  if (!(margin_m > 0.0) || !std::isfinite(margin_m))
    throw Error(std::string(who) + ": margin_m must be positive and finite, got " + std::to_string(margin_m));
}

Bounds2 boxAround(const std::vector<Vec2>& points, double margin_m) {
  Bounds2 b;
  if (points.empty()) return {-margin_m, margin_m, -margin_m, margin_m};
  b.min_x = b.max_x = points.front().x();
  b.min_y = b.max_y = points.front().y();
  for (const Vec2& p : points) {
    b.min_x = std::min(b.min_x, p.x());
    b.max_x = std::max(b.max_x, p.x());
    b.min_y = std::min(b.min_y, p.y());
    b.max_y = std::max(b.max_y, p.y());
  }
  return {b.min_x - margin_m, b.max_x + margin_m, b.min_y - margin_m, b.max_y + margin_m};
}

// What the writers need of one vertex / edge, HiTMap's or plain.
struct VertexRecord {
  double x = 0.0, y = 0.0;
  int tag = 0;
  int submap = topology::VertexRef::kLive;
  long index = 0;
  bool frontier = false;
  std::string kind;
};
struct EdgeRecord {
  std::string kind;
  double length = 0.0, weight = 0.0;
};

VertexRecord vertexRecord(const ob::PlannerData& pd, unsigned i, const std::string& who) {
  const ob::PlannerDataVertex& v = pd.getVertex(i);
  VertexRecord r;
  std::vector<double> reals;
  pd.getSpaceInformation()->getStateSpace()->copyToReals(reals, v.getState());
  if (reals.size() < 2)
    throw Error(who + ": vertex " + std::to_string(i) + " has a state of " + std::to_string(reals.size()) +
                " reals, need x and y");
  r.x = reals[0];
  r.y = reals[1];
  r.tag = v.getTag();
  r.kind = vertexKindName(v);
  if (const auto* h = dynamic_cast<const HiTMapVertex*>(&v)) {
    r.submap = h->submap();
    r.index = static_cast<long>(h->index());
    r.frontier = h->isFrontier();
  } else {
    r.index = static_cast<long>(i);
  }
  return r;
}

EdgeRecord edgeRecord(const ob::PlannerData& pd, unsigned a, unsigned b) {
  const ob::PlannerDataEdge& e = pd.getEdge(a, b);
  EdgeRecord r;
  r.kind = edgeKindName(e);
  if (const auto* h = dynamic_cast<const HiTMapEdge*>(&e))
    r.length = h->length();
  else
    r.length = pd.getSpaceInformation()->distance(pd.getVertex(a).getState(), pd.getVertex(b).getState());
  ob::Cost w;
  pd.getEdgeWeight(a, b, &w);
  r.weight = w.value();
  return r;
}

void checkWritable(const ob::PlannerData& pd, const std::string& who) {
  if (!pd.getSpaceInformation()) throw Error(who + ": the PlannerData has no SpaceInformation");
}

// Serialises into a string first: io::writeFileAtomically then never sees a half-written file on an error.
void writeFile(const std::string& path, const std::function<void(std::ostream&)>& write) {
  std::ostringstream content;
  try {
    write(content);
  } catch (const Error& e) {
    throw Error(fileError(path, e.what()));
  }
  io::writeFileAtomically(path, content.str());
}

// PlannerDataVertex::state_ is protected (PlannerDataStorage, a friend, sets it when loading); the same
// member-pointer route as PlannerDataReset.
struct VertexStateAccess : ob::PlannerDataVertex {
  static void set(ob::PlannerDataVertex& v, const ob::State* state) { v.*(&VertexStateAccess::state_) = state; }
};

// Reaches PlannerDataStorage's protected parts: 1.5.2's store()/load() catch archive errors and only log them,
// and its loadVertices()/loadEdges() leak what they hold when the archive ends early (LeakSanitizer found the
// half-read edge). These do the same steps in OMPL's own format - the tests check that stock load() reads what
// storeChecked() writes and the reverse - and let errors through, freeing what they allocated.
class CheckedStorage : public ob::PlannerDataStorage {
 public:
  static constexpr std::uint_fast32_t kMarker = 0x5044414D;  // "PDAM", OMPL's PlannerDataStorage.cpp

  explicit CheckedStorage(const std::string& path) : path_(path) {}

  void storeChecked(const ob::PlannerData& pd, std::ostream& out) {
    boost::archive::binary_oarchive oa(out);
    Header h;
    h.marker = kMarker;
    h.vertex_count = pd.numVertices();
    h.edge_count = pd.numEdges();
    pd.getSpaceInformation()->getStateSpace()->computeSignature(h.signature);
    oa << h;
    storeVertices(pd, oa);
    storeEdges(pd, oa);
  }

  void loadChecked(std::istream& in, ob::PlannerData& pd) {
    boost::archive::binary_iarchive ia(in);
    Header h;
    ia >> h;
    if (h.marker != kMarker) throw Error(fileError(path_, "not an OMPL PlannerData archive (marker missing)"));
    std::vector<int> signature;
    pd.getSpaceInformation()->getStateSpace()->computeSignature(signature);
    if (h.signature != signature)
      throw Error(fileError(path_, "state space signature " + text(h.signature) +
                                       " does not match the PlannerData's " + text(signature)));
    loadVertices(pd, static_cast<unsigned>(h.vertex_count), ia);
    loadEdges(pd, static_cast<unsigned>(h.edge_count), ia);
    if (pd.numVertices() != h.vertex_count || pd.numEdges() != h.edge_count)
      throw Error(fileError(path_, "read " + std::to_string(pd.numVertices()) + " vertices and " +
                                       std::to_string(pd.numEdges()) + " edges, the header says " +
                                       std::to_string(h.vertex_count) + " and " + std::to_string(h.edge_count)));
  }

 protected:
  void loadVertices(ob::PlannerData& pd, unsigned count, boost::archive::binary_iarchive& ia) override {
    const ob::StateSpacePtr& space = pd.getSpaceInformation()->getStateSpace();
    const unsigned length = space->getSerializationLength();
    std::vector<ob::State*> states;  // ours until pd copies them (decoupleFromPlanner)
    try {
      for (unsigned i = 0; i < count; ++i) {
        PlannerDataVertexData d;
        d.v_ = nullptr;
        try {
          ia >> d;
        } catch (...) {
          delete d.v_;  // loaded, then the rest of the record failed
          throw;
        }
        std::unique_ptr<ob::PlannerDataVertex> v(const_cast<ob::PlannerDataVertex*>(d.v_));
        if (!v || d.state_.size() != length)
          throw Error(fileError(path_, "vertex " + std::to_string(i) + " holds a state of " +
                                           std::to_string(d.state_.size()) + " bytes, the space's are " +
                                           std::to_string(length)));
        states.push_back(space->allocState());
        space->deserialize(states.back(), d.state_.data());
        VertexStateAccess::set(*v, states.back());
        if (d.type_ == PlannerDataVertexData::START)
          pd.addStartVertex(*v);
        else if (d.type_ == PlannerDataVertexData::GOAL)
          pd.addGoalVertex(*v);
        else
          pd.addVertex(*v);
      }
      pd.decoupleFromPlanner();
    } catch (...) {
      PlannerDataReset::reset(pd);  // before our states go: pd must not point at them
      for (ob::State* st : states) space->freeState(st);
      throw;
    }
    for (ob::State* st : states) space->freeState(st);
  }

  void loadEdges(ob::PlannerData& pd, unsigned count, boost::archive::binary_iarchive& ia) override {
    for (unsigned i = 0; i < count; ++i) {
      PlannerDataEdgeData d;
      d.e_ = nullptr;
      try {
        ia >> d;
      } catch (...) {
        delete d.e_;
        throw;
      }
      const std::unique_ptr<const ob::PlannerDataEdge> e(d.e_);
      if (!e || !pd.addEdge(d.endpoints_.first, d.endpoints_.second, *e, ob::Cost(d.weight_)))
        throw Error(fileError(path_, "edge " + std::to_string(i) + " (" + std::to_string(d.endpoints_.first) + " -> " +
                                         std::to_string(d.endpoints_.second) + ") cannot be added"));
    }
  }

 private:
  static std::string text(const std::vector<int>& s) {
    std::string out = "[";
    for (std::size_t i = 0; i < s.size(); ++i) out += (i ? " " : "") + std::to_string(s[i]);
    return out + "]";
  }

  std::string path_;
};

// The shortest text that reads back as the same double.
std::string exactText(double v) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

const char* vertexColour(const VertexRecord& r) {
  if (r.kind == "anchor") return "blue";
  if (r.frontier) return "red";
  return r.submap == topology::VertexRef::kLive ? "black" : "gray50";
}

const char* edgeColour(const std::string& kind) {
  if (kind == "live") return "black";
  if (kind == "submap") return "gray60";
  if (kind == "cross") return "darkgreen";
  if (kind == "pending") return "orange";
  if (kind == "stitch") return "gold";
  if (kind == "sequential") return "blue";
  if (kind == "loop") return "red";
  if (kind == "adjacent") return "purple";
  if (kind == "bridged") return "violet";
  return "black";
}

}  // namespace

HiTMapVertex::HiTMapVertex(const ob::State* state, GraphVertexKind kind, std::int32_t submap, std::uint32_t index,
                           bool frontier)
    : ob::PlannerDataVertex(state, submap),
      kind_(static_cast<std::uint8_t>(kind)),
      submap_(submap),
      index_(index),
      frontier_(frontier) {}

HiTMapEdge::HiTMapEdge(topology::LocalAreaEdgeKind kind, double length_m)
    : layer_(static_cast<std::uint8_t>(GraphEdgeLayer::Roadmap)), kind_(static_cast<std::uint8_t>(kind)),
      length_m_(length_m) {}

HiTMapEdge::HiTMapEdge(topology::SubmapEdgeKind kind, double length_m)
    : layer_(static_cast<std::uint8_t>(GraphEdgeLayer::Topology)), kind_(static_cast<std::uint8_t>(kind)),
      length_m_(length_m) {}

topology::LocalAreaEdgeKind HiTMapEdge::localAreaKind() const {
  if (layer() != GraphEdgeLayer::Roadmap)
    throw Error("HiTMapEdge: a topology edge (" + std::string(kindName()) + ") has no LocalAreaEdgeKind");
  return static_cast<topology::LocalAreaEdgeKind>(kind_);
}

topology::SubmapEdgeKind HiTMapEdge::submapKind() const {
  if (layer() != GraphEdgeLayer::Topology)
    throw Error("HiTMapEdge: a roadmap edge (" + std::string(kindName()) + ") has no SubmapEdgeKind");
  return static_cast<topology::SubmapEdgeKind>(kind_);
}

const char* HiTMapVertex::kindName() const {
  switch (kind()) {
    case GraphVertexKind::Roadmap: return "roadmap";
    case GraphVertexKind::Anchor: return "anchor";
  }
  return "unknown";  // a value no enumerator has (a damaged archive)
}

const char* HiTMapEdge::kindName() const {
  if (layer() == GraphEdgeLayer::Roadmap) return kind_ < kLocalAreaKinds ? kLocalAreaNames[kind_] : "unknown";
  if (layer() == GraphEdgeLayer::Topology) return kind_ < kSubmapKinds ? kSubmapNames[kind_] : "unknown";
  return "unknown";
}

const char* vertexKindName(const ob::PlannerDataVertex& v) {
  const auto* h = dynamic_cast<const HiTMapVertex*>(&v);
  return h != nullptr ? h->kindName() : "plain";
}

const char* edgeKindName(const ob::PlannerDataEdge& e) {
  const auto* h = dynamic_cast<const HiTMapEdge*>(&e);
  return h != nullptr ? h->kindName() : "plain";
}

void exportLocalArea(const topology::LocalArea& area, const ob::SpaceInformationPtr& si, ob::PlannerData& pd) {
  prepare(si, pd, "exportLocalArea");
  fillPlannerData(si, pd, [&](StateBatch& states) {
    for (const topology::LocalAreaNode& n : area.nodes())
      pd.addVertex(HiTMapVertex(states.at(n.position_O), GraphVertexKind::Roadmap, n.ref.submap, n.ref.index,
                                n.frontier));
    for (const topology::LocalAreaEdge& e : area.edges())
      addEdgePair(pd, e.a, e.b, HiTMapEdge(e.kind, static_cast<double>(e.length_m)));
  });
}

void exportTopology(const topology::Topology& topology, const ob::SpaceInformationPtr& si, ob::PlannerData& pd) {
  prepare(si, pd, "exportTopology");
  const int count = static_cast<int>(topology.submapCount());
  std::vector<Vec2> anchors;
  anchors.reserve(count);
  for (int id = 0; id < count; ++id) anchors.push_back(topology.anchorInOdometry(id).translation());
  fillPlannerData(si, pd, [&](StateBatch& states) {
    for (int id = 0; id < count; ++id) {
      const auto s = topology.submap(id);
      bool frontier = false;
      for (std::uint32_t i = 0; i < s->vertexCount() && !frontier; ++i) frontier = topology.isFrontier(id, i);
      pd.addVertex(HiTMapVertex(states.at(anchors[id]), GraphVertexKind::Anchor, id, 0, frontier));
    }
    for (const topology::SubmapEdge& e : topology.edges())
      addEdgePair(pd, static_cast<unsigned>(e.a), static_cast<unsigned>(e.b),
                  HiTMapEdge(e.kind, (anchors[e.a] - anchors[e.b]).norm()));
  });
}

Bounds2 graphBounds(const topology::LocalArea& area, double margin_m) {
  checkMargin(margin_m, "graphBounds");
  std::vector<Vec2> points;
  points.reserve(area.nodes().size());
  for (const topology::LocalAreaNode& n : area.nodes()) points.push_back(n.position_O);
  return boxAround(points, margin_m);
}

Bounds2 graphBounds(const topology::Topology& topology, double margin_m) {
  checkMargin(margin_m, "graphBounds");
  std::vector<Vec2> points;
  for (int id = 0; id < static_cast<int>(topology.submapCount()); ++id)
    points.push_back(topology.anchorInOdometry(id).translation());
  return boxAround(points, margin_m);
}

ob::SpaceInformationPtr makeGraphSpaceInformation(const Bounds2& bounds) {
  const bool finite = std::isfinite(bounds.min_x) && std::isfinite(bounds.max_x) && std::isfinite(bounds.min_y) &&
                      std::isfinite(bounds.max_y);
  if (!finite || !(bounds.max_x > bounds.min_x) || !(bounds.max_y > bounds.min_y))
    throw Error("makeGraphSpaceInformation: bounds must be finite and non-empty, got x [" +
                std::to_string(bounds.min_x) + ", " + std::to_string(bounds.max_x) + "], y [" +
                std::to_string(bounds.min_y) + ", " + std::to_string(bounds.max_y) + "]");
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds b(2);
  b.setLow(0, bounds.min_x);
  b.setHigh(0, bounds.max_x);
  b.setLow(1, bounds.min_y);
  b.setHigh(1, bounds.max_y);
  space->setBounds(b);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  // Set explicitly: setup() would install the same checker with a warning that no collision checking is done.
  si->setStateValidityChecker(std::make_shared<ob::AllValidStateValidityChecker>(si));
  si->setup();
  return si;
}

void writeGraphML(const ob::PlannerData& pd, std::ostream& out) {
  const std::string who = "writeGraphML";
  checkWritable(pd, who);
  // Doubles go in as text: boost's dynamic_property_map prints a double with the stream's default 6 digits
  // (11.949999999999999 becomes 11.95), so they are formatted here, shortest exact form, and their keys then get
  // the attr.type "double" they have.
  struct Vertex {
    std::string x, y;
    int tag = 0, submap = 0;
    long index = 0;
    bool frontier = false;
    std::string kind;
  };
  struct Edge {
    std::string kind, length, weight;
  };
  // bidirectionalS, not directedS: its edge list is stored, so edges() avoids the iterator GCC 12 flags as
  // maybe-uninitialized under -Werror; still written as a directed graph.
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS, Vertex, Edge>;
  Graph g(pd.numVertices());
  for (unsigned i = 0; i < pd.numVertices(); ++i) {
    const VertexRecord r = vertexRecord(pd, i, who);
    g[i] = {exactText(r.x), exactText(r.y), r.tag, r.submap, r.index, r.frontier, r.kind};
  }
  std::vector<unsigned> targets;
  for (unsigned i = 0; i < pd.numVertices(); ++i) {
    pd.getEdges(i, targets);
    for (unsigned j : targets) {
      const EdgeRecord r = edgeRecord(pd, i, j);
      boost::add_edge(i, j, Edge{r.kind, exactText(r.length), exactText(r.weight)}, g);
    }
  }
  boost::dynamic_properties dp;
  dp.property("x", boost::get(&Vertex::x, g));
  dp.property("y", boost::get(&Vertex::y, g));
  dp.property("tag", boost::get(&Vertex::tag, g));
  dp.property("submap", boost::get(&Vertex::submap, g));
  dp.property("index", boost::get(&Vertex::index, g));
  dp.property("frontier", boost::get(&Vertex::frontier, g));
  dp.property("vertex_kind", boost::get(&Vertex::kind, g));
  dp.property("edge_kind", boost::get(&Edge::kind, g));
  dp.property("length", boost::get(&Edge::length, g));
  dp.property("weight", boost::get(&Edge::weight, g));
  std::ostringstream xml;
  boost::write_graphml(xml, g, dp, true);
  std::string text = xml.str();
  for (const char* name : {"x", "y", "length", "weight"}) {
    const std::string declared = std::string(" attr.name=\"") + name + "\" attr.type=\"string\"";
    const std::size_t at = text.find(declared);
    if (at == std::string::npos) throw Error(who + ": boost::write_graphml wrote no key for " + name);
    text.replace(at, declared.size(), std::string(" attr.name=\"") + name + "\" attr.type=\"double\"");
  }
  out << text;
}

void writeGraphviz(const ob::PlannerData& pd, std::ostream& out) {
  const std::string who = "writeGraphviz";
  checkWritable(pd, who);
  char buf[512];
  out << "digraph hitmap {\n"
      << "  graph [layout=neato, outputorder=edgesfirst, splines=false];\n"
      << "  node [shape=point, width=0.04, label=\"\"];\n"
      << "  edge [arrowsize=0.3, penwidth=0.6];\n";
  for (unsigned i = 0; i < pd.numVertices(); ++i) {
    const VertexRecord r = vertexRecord(pd, i, who);
    if (r.kind == "anchor")
      std::snprintf(buf, sizeof buf,
                    "  %u [pos=\"%.4f,%.4f!\", shape=circle, width=0.25, fixedsize=true, fontsize=9, label=\"%d\", "
                    "color=\"%s\", fontcolor=\"%s\", tooltip=\"anchor submap %d%s\"];\n",
                    i, r.x, r.y, r.submap, vertexColour(r), vertexColour(r), r.submap, r.frontier ? " frontier" : "");
    else
      std::snprintf(buf, sizeof buf, "  %u [pos=\"%.4f,%.4f!\", color=\"%s\", tooltip=\"%s submap %d index %ld%s\"];\n",
                    i, r.x, r.y, vertexColour(r), r.kind.c_str(), r.submap, r.index, r.frontier ? " frontier" : "");
    out << buf;
  }
  std::vector<unsigned> targets;
  for (unsigned i = 0; i < pd.numVertices(); ++i) {
    pd.getEdges(i, targets);
    for (unsigned j : targets) {
      const EdgeRecord e = edgeRecord(pd, i, j);
      bool both = false;
      if (pd.edgeExists(j, i)) {
        const EdgeRecord back = edgeRecord(pd, j, i);
        both = back.kind == e.kind && back.weight == e.weight;
      }
      if (both && j < i) continue;  // written from j
      std::snprintf(buf, sizeof buf, "  %u -> %u [%scolor=\"%s\", tooltip=\"%s %.3f m\"];\n", i, j,
                    both ? "dir=none, " : "", edgeColour(e.kind), e.kind.c_str(), e.length);
      out << buf;
    }
  }
  out << "}\n";
}

void writeGraphMLFile(const ob::PlannerData& pd, const std::string& path) {
  writeFile(path, [&](std::ostream& out) { writeGraphML(pd, out); });
}

void writeGraphvizFile(const ob::PlannerData& pd, const std::string& path) {
  writeFile(path, [&](std::ostream& out) { writeGraphviz(pd, out); });
}

void storePlannerData(const ob::PlannerData& pd, const std::string& path) {
  if (!pd.getSpaceInformation()) throw Error(fileError(path, "the PlannerData has no SpaceInformation"));
  writeFile(path, [&](std::ostream& out) {
    try {
      CheckedStorage(path).storeChecked(pd, out);
    } catch (const boost::archive::archive_exception& e) {
      throw Error(std::string("cannot store the PlannerData: ") + e.what());
    }
  });
}

void loadPlannerData(const std::string& path, ob::PlannerData& pd) {
  if (!pd.getSpaceInformation()) throw Error(fileError(path, "the PlannerData has no SpaceInformation"));
  PlannerDataReset::reset(pd);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fileError(path, "cannot open for reading"));
  // A boost binary archive opens with its signature string; without this check a text file reads as a
  // garbage length and fails as bad_alloc.
  char head[40] = {};
  in.read(head, sizeof head);
  if (std::string(head, static_cast<std::size_t>(in.gcount())).find("serialization::archive") == std::string::npos)
    throw Error(fileError(path, "not a PlannerData archive (no boost binary archive signature)"));
  in.clear();
  in.seekg(0);
  try {
    CheckedStorage(path).loadChecked(in, pd);
  } catch (const Error&) {
    PlannerDataReset::reset(pd);
    throw;
  } catch (const std::exception& e) {
    // A damaged archive (boost's archive_exception, or bad_alloc for a garbage length); what was read is dropped.
    PlannerDataReset::reset(pd);
    throw Error(fileError(path, std::string("cannot read the PlannerData archive: ") + e.what()));
  }
}

}  // namespace hitmap::state_spaces
