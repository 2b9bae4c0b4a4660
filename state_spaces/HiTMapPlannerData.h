#pragma once

#include <ompl/base/PlannerData.h>
#include <ompl/base/SpaceInformation.h>

#include <boost/serialization/base_object.hpp>
#include <boost/serialization/export.hpp>

#include <cstdint>
#include <ostream>
#include <string>

#include "hitmap/common/Types.h"
#include "hitmap/topology/LocalArea.h"
#include "hitmap/topology/Topology.h"

namespace hitmap::state_spaces {

// PlannerData export of HiTMap's two graphs (DESIGN 5.6): the local-area roadmap and the global topology, as
// ompl::base::PlannerData over RealVectorStateSpace(2) with positions in the odometry frame O, and writers
// that keep every HiTMap attribute (OMPL's own printGraphML/printGraphviz drop them).

enum class GraphVertexKind : std::uint8_t {
  Roadmap = 0,  // a roadmap vertex of the local area (live or frozen into a submap)
  Anchor = 1,   // a submap of the topology, at its anchor
};

// A PlannerData vertex with HiTMap's tags. Roadmap vertices: submap id (-1 live) and index (the live uid, or
// the vertex's index in its submap), frontier flag. Anchors: submap id, index 0, frontier = the submap still
// holds a frontier vertex. The base tag is the submap id too, for tools that only see tags.
class HiTMapVertex : public ompl::base::PlannerDataVertex {
 public:
  HiTMapVertex(const ompl::base::State* state, GraphVertexKind kind, std::int32_t submap, std::uint32_t index,
               bool frontier);

  GraphVertexKind kind() const { return static_cast<GraphVertexKind>(kind_); }
  std::int32_t submap() const { return submap_; }
  std::uint32_t index() const { return index_; }
  bool isFrontier() const { return frontier_; }
  bool isLive() const { return kind() == GraphVertexKind::Roadmap && submap_ == topology::VertexRef::kLive; }
  const char* kindName() const;  // "roadmap" / "anchor"

  ompl::base::PlannerDataVertex* clone() const override { return new HiTMapVertex(*this); }

 protected:
  HiTMapVertex() = default;  // for boost::serialization (PlannerDataStorage::load)

 private:
  friend class boost::serialization::access;
  template <class Archive>
  void serialize(Archive& ar, const unsigned int /*version*/) {
    ar& boost::serialization::base_object<ompl::base::PlannerDataVertex>(*this);
    ar& kind_;
    ar& submap_;
    ar& index_;
    ar& frontier_;
  }

  std::uint8_t kind_ = 0;  // GraphVertexKind; a plain integer so the archive format does not depend on the enum
  std::int32_t submap_ = topology::VertexRef::kLive;
  std::uint32_t index_ = 0;
  bool frontier_ = false;
};

// Which graph an edge belongs to, and so which enum its kind is.
enum class GraphEdgeLayer : std::uint8_t {
  Roadmap = 0,   // topology::LocalAreaEdgeKind
  Topology = 1,  // topology::SubmapEdgeKind
};

// A PlannerData edge with its HiTMap kind and length (metres; the PlannerData weight is the same number).
class HiTMapEdge : public ompl::base::PlannerDataEdge {
 public:
  HiTMapEdge(topology::LocalAreaEdgeKind kind, double length_m);
  HiTMapEdge(topology::SubmapEdgeKind kind, double length_m);

  GraphEdgeLayer layer() const { return static_cast<GraphEdgeLayer>(layer_); }
  // The kind in its layer's enum; throws hitmap::Error when asked for the other layer's.
  topology::LocalAreaEdgeKind localAreaKind() const;
  topology::SubmapEdgeKind submapKind() const;
  double length() const { return length_m_; }
  const char* kindName() const;  // "live", "submap", "cross", "pending" / "sequential", "loop", "adjacent", "bridged"

  ompl::base::PlannerDataEdge* clone() const override { return new HiTMapEdge(*this); }

 protected:
  HiTMapEdge() = default;  // for boost::serialization (PlannerDataStorage::load)

 private:
  friend class boost::serialization::access;
  template <class Archive>
  void serialize(Archive& ar, const unsigned int /*version*/) {
    ar& boost::serialization::base_object<ompl::base::PlannerDataEdge>(*this);
    ar& layer_;
    ar& kind_;
    ar& length_m_;
  }

  std::uint8_t layer_ = 0, kind_ = 0;
  double length_m_ = 0.0;
};

// The kind names written to GraphML and Graphviz: kindName() of HiTMap's vertices and edges, "plain" for others.
const char* vertexKindName(const ompl::base::PlannerDataVertex& v);
const char* edgeKindName(const ompl::base::PlannerDataEdge& e);

// --- export --------------------------------------------------------------------------------------------------
// Both replace the content of pd (vertices, edges, start/goal marks; not pd.properties), also undoing what OMPL
// 1.5.2's PlannerData::clear() leaves behind (see the .cpp). pd must be built on si (or on a SpaceInformation with the same state space
// object), a RealVectorStateSpace(2); states are copied into pd (decoupleFromPlanner), so pd owns them.
// Every graph edge becomes two directed PlannerData edges (a->b and b->a), as OMPL's undirected roadmaps (PRM)
// store them, each with the same HiTMapEdge and weight = length. States are not checked against si's bounds:
// the local map's SpaceInformation covers only the live window, so use the helpers below when bounds matter.
// Throws hitmap::Error (naming the function) on a wrong state space.

// One vertex per LocalArea node, in node order (vertex i = node i), at the node's position in O; one edge pair
// per LocalArea edge (a repeated node pair is added once).
void exportLocalArea(const topology::LocalArea& area, const ompl::base::SpaceInformationPtr& si,
                     ompl::base::PlannerData& pd);
// One vertex per submap, in id order, at anchorInOdometry(id); one edge pair per SubmapEdge, length = the
// distance between the two anchors.
void exportTopology(const topology::Topology& topology, const ompl::base::SpaceInformationPtr& si,
                    ompl::base::PlannerData& pd);

// The nodes' / anchors' bounding box grown by margin_m on every side (margin_m > 0, so even one point gives a
// usable box). Throws hitmap::Error for a margin that is not positive and finite.
Bounds2 graphBounds(const topology::LocalArea& area, double margin_m);
Bounds2 graphBounds(const topology::Topology& topology, double margin_m);
// A set-up SpaceInformation on RealVectorStateSpace(2) over bounds, every state valid: the space the exported
// graphs live in when they must lie inside its bounds (the topology spans the whole explored area).
// Throws hitmap::Error for empty or non-finite bounds.
ompl::base::SpaceInformationPtr makeGraphSpaceInformation(const Bounds2& bounds);

// --- writers ---------------------------------------------------------------------------------------------------
// GraphML through boost::write_graphml, directed as PlannerData is (both directions of an undirected edge).
// Node n<i> is vertex i with x, y (the state's first two reals), tag, submap, index, frontier, vertex_kind; each
// edge has edge_kind, length (the HiTMapEdge's; the states' distance for plain edges) and weight (the
// PlannerData cost). Plain vertices get submap -1, index i, frontier false. Doubles in their shortest exact
// form, so boost::read_graphml (needs libboost_graph) or any XML reader gets the same numbers back.
void writeGraphML(const ompl::base::PlannerData& pd, std::ostream& out);
// Graphviz with fixed positions (pos in inches, 1 inch per metre, pinned: `neato -n` is not needed, the graph
// sets layout=neato) and colours per kind: roadmap vertices black, frozen ones grey, frontier ones red,
// anchors blue circles labelled with the submap id; edges by kind. A pair a->b, b->a of the same kind is one
// undirected line (dir=none).
void writeGraphviz(const ompl::base::PlannerData& pd, std::ostream& out);

// The same into files, through io::writeFileAtomically. Throw hitmap::Error naming the path.
void writeGraphMLFile(const ompl::base::PlannerData& pd, const std::string& path);
void writeGraphvizFile(const ompl::base::PlannerData& pd, const std::string& path);

// PlannerDataStorage (boost binary archive) with errors: OMPL 1.5.2's store/load return void and only log
// failures, so these throw hitmap::Error naming the path instead (unreadable file, not a PlannerData archive,
// state space signature mismatch, truncated archive, a vertex or edge class boost cannot restore). The
// HiTMap vertex and edge classes are registered with boost (BOOST_CLASS_EXPORT) in this module, and load back
// as HiTMapVertex / HiTMapEdge with every field (also through OMPL's own PlannerDataStorage, as long as this
// file's object is linked in: the registration lives there). The file is byte for byte what
// PlannerDataStorage::store writes. load replaces pd's content; pd's state space must match the stored one.
void storePlannerData(const ompl::base::PlannerData& pd, const std::string& path);
void loadPlannerData(const std::string& path, ompl::base::PlannerData& pd);

}  // namespace hitmap::state_spaces

// Export keys for PlannerDataStorage, which reads and writes vertices and edges through base-class pointers.
BOOST_CLASS_EXPORT_KEY2(hitmap::state_spaces::HiTMapVertex, "hitmap::state_spaces::HiTMapVertex")
BOOST_CLASS_EXPORT_KEY2(hitmap::state_spaces::HiTMapEdge, "hitmap::state_spaces::HiTMapEdge")
