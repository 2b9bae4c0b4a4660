// Gazebo SDF worlds through libsdformat 12 (DESIGN 5.1, 7): box, cylinder, sphere (and capsule,
// ellipsoid) collisions rasterised into the height field; everything else reported by name.

#include <sdf/sdf.hh>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "hitmap/common/Error.h"
#include "hitmap/world/SdfFootprint.h"
#include "hitmap/world/WorldLoader.h"

namespace hitmap::world {

namespace {

namespace fs = std::filesystem;

constexpr double kDefaultResolutionM = 0.05;
constexpr double kDefaultCeilingM = 2.0;
constexpr int kMaxFrameDepth = 64;
// Cell centres within this fraction of a cell of a footprint edge count as under it, and extents that
// overshoot a grid line by less are snapped onto it: SDF's decimal angles (1.5708 for pi/2) put the
// edges of a 5 m wall a few micrometres off, and 0.15 m walls on a 0.05 m grid have edges on centres.
constexpr double kGridTolerance = 1e-3;

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", v);
  return buf;
}

// One line of libsdformat text: ANSI colours removed, whitespace runs collapsed, ends trimmed.
std::string oneLine(const std::string& text) {
  std::string out;
  bool space = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\x1b' && i + 1 < text.size() && text[i + 1] == '[') {
      while (i < text.size() && text[i] != 'm') ++i;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(text[i]))) {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += text[i];
  }
  return out;
}

// Routes libsdformat's console (sdferr/sdfwarn) into a buffer while alive, so normal loads print nothing
// and an error's detail (tinyxml2's message, with its line) can go into our own message.
class ConsoleCapture {
 public:
  ConsoleCapture() : previous_(sdf::Console::Instance()->GetMsgStream().GetStream()) {
    sdf::Console::Instance()->GetMsgStream().SetStream(&buffer_);
  }
  ~ConsoleCapture() { sdf::Console::Instance()->GetMsgStream().SetStream(previous_); }
  ConsoleCapture(const ConsoleCapture&) = delete;
  ConsoleCapture& operator=(const ConsoleCapture&) = delete;

  // The first "Error [file.cc:N] message" line, without its prefix ("" if none).
  std::string firstError() const {
    std::istringstream in(buffer_.str());
    std::string line;
    while (std::getline(in, line)) {
      line = oneLine(line);
      if (line.rfind("Error [", 0) != 0) continue;
      const std::size_t end = line.find("] ");
      return end == std::string::npos ? line : line.substr(end + 2);
    }
    return "";
  }

 private:
  std::ostream* previous_;
  std::ostringstream buffer_;
};

// Something the loader could not represent or chose to skip, named so a user can act on it.
struct Finding {
  std::string text;    // what, which item, where, and what is wrong
  std::string action;  // what was done about it
  bool lost = false;   // geometry that exists but is not in the World: strict=true refuses it
  std::string warning() const { return text + ": " + action; }
};

std::string location(const sdf::ElementPtr& element) {
  if (!element || element->FilePath().empty()) return "";
  const auto line = element->LineNumber();
  return " at " + element->FilePath() + (line ? ":" + std::to_string(*line) : "");
}

Iso3 toIso3(const ignition::math::Pose3d& pose) {
  Iso3 T = Iso3::Identity();
  const auto& q = pose.Rot();
  T.linear() = Eigen::Quaterniond(q.W(), q.X(), q.Y(), q.Z()).normalized().toRotationMatrix();
  T.translation() = Vec3(pose.Pos().X(), pose.Pos().Y(), pose.Pos().Z());
  return T;
}

// --- Pose frames, composed from RawPose() (SemanticPose().Resolve fails on Gazebo's worlds, DESIGN 7) ----

Iso3 frameInModel(const sdf::Model& model, const std::string& frame, const std::string& path, int depth);

// A model placed by a placement frame: RawPose() is where that frame goes, so undo the frame's offset.
Iso3 placementCorrection(const sdf::Model& model, const std::string& path, int depth) {
  if (model.PlacementFrameName().empty()) return Iso3::Identity();
  return frameInModel(model, model.PlacementFrameName(), path, depth + 1).inverse();
}

// T_M_F: the pose of frame `frame` (a link, nested model, frame or joint, "a::b" scoped) in model M.
Iso3 frameInModel(const sdf::Model& model, const std::string& frame, const std::string& path, int depth) {
  if (depth > kMaxFrameDepth)
    throw Error(fileError(path, "model '" + model.Name() + "': pose frames form a cycle through '" + frame + "'"));
  if (frame.empty() || frame == "__model__") return Iso3::Identity();
  const auto rel = [&](const std::string& relative_to) { return frameInModel(model, relative_to, path, depth + 1); };
  const std::size_t sep = frame.find("::");
  if (sep != std::string::npos) {
    if (const sdf::Model* nested = model.ModelByName(frame.substr(0, sep)))
      return rel(nested->Name()) * frameInModel(*nested, frame.substr(sep + 2), path, depth + 1);
  }
  if (const sdf::Link* link = model.LinkByName(frame)) return rel(link->PoseRelativeTo()) * toIso3(link->RawPose());
  if (const sdf::Model* nested = model.ModelByName(frame))
    return rel(nested->PoseRelativeTo()) * toIso3(nested->RawPose()) * placementCorrection(*nested, path, depth);
  if (const sdf::Frame* f = model.FrameByName(frame))
    return rel(f->PoseRelativeTo().empty() ? f->AttachedTo() : f->PoseRelativeTo()) * toIso3(f->RawPose());
  if (const sdf::Joint* joint = model.JointByName(frame))
    return rel(joint->PoseRelativeTo().empty() ? joint->ChildLinkName() : joint->PoseRelativeTo()) *
           toIso3(joint->RawPose());
  throw Error(fileError(path, "model '" + model.Name() + "': pose frame '" + frame + "' does not exist"));
}

// T_W_F for a frame of the world scope (a model, a world frame, "model::link").
Iso3 frameInWorld(const sdf::World& world, const std::string& frame, const std::string& path, int depth) {
  if (depth > kMaxFrameDepth)
    throw Error(fileError(path, "world '" + world.Name() + "': pose frames form a cycle through '" + frame + "'"));
  if (frame.empty() || frame == "world") return Iso3::Identity();
  const auto rel = [&](const std::string& relative_to) { return frameInWorld(world, relative_to, path, depth + 1); };
  const std::size_t sep = frame.find("::");
  if (sep != std::string::npos) {
    if (const sdf::Model* model = world.ModelByName(frame.substr(0, sep)))
      return rel(model->Name()) * frameInModel(*model, frame.substr(sep + 2), path, depth + 1);
  }
  if (const sdf::Model* model = world.ModelByName(frame))
    return rel(model->PoseRelativeTo()) * toIso3(model->RawPose()) * placementCorrection(*model, path, depth);
  if (const sdf::Frame* f = world.FrameByName(frame))
    return rel(f->PoseRelativeTo().empty() ? f->AttachedTo() : f->PoseRelativeTo()) * toIso3(f->RawPose());
  throw Error(fileError(path, "world '" + world.Name() + "': pose frame '" + frame + "' does not exist"));
}

// --- Saved <state> (libsdformat 12 does not apply it) ------------------------------------------------------

// Gazebo saves world poses of every model (nested ones too) and link; they replace the composed ones.
struct SavedState {
  std::map<std::string, Iso3> model_W;  // scoped model name -> T_W_M
  std::map<std::string, Iso3> link_W;   // scoped link name -> T_W_L
  std::set<std::string> deleted;        // top-level models the state removed
  mutable std::set<std::string> used;

  const Iso3* model(const std::string& scoped) const { return find(model_W, scoped); }
  const Iso3* link(const std::string& scoped) const { return find(link_W, scoped); }

 private:
  const Iso3* find(const std::map<std::string, Iso3>& poses, const std::string& scoped) const {
    const auto it = poses.find(scoped);
    if (it == poses.end()) return nullptr;
    used.insert(scoped);
    return &it->second;
  }
};

std::vector<sdf::ElementPtr> children(const sdf::ElementPtr& parent, const std::string& name) {
  std::vector<sdf::ElementPtr> out;
  if (!parent || !parent->HasElement(name)) return out;
  for (sdf::ElementPtr e = parent->GetElement(name); e; e = e->GetNextElement(name)) out.push_back(e);
  return out;
}

// A state <pose>, if present and in the world frame.
bool statePose(const sdf::ElementPtr& element, const std::string& what, Iso3& T_W, std::vector<Finding>& findings) {
  if (!element->HasElement("pose")) return false;
  const sdf::ElementPtr pose = element->GetElement("pose");
  const std::string relative_to = pose->Get<std::string>("relative_to");
  if (!relative_to.empty() && relative_to != "world") {
    findings.push_back({"state pose of " + what + location(pose) + " is relative to '" + relative_to +
                            "', not the world",
                        "ignored, the pose from the model is used", true});
    return false;
  }
  T_W = toIso3(pose->Get<ignition::math::Pose3d>());
  return true;
}

void readModelState(const sdf::ElementPtr& element, const std::string& prefix, SavedState& state,
                    std::vector<Finding>& findings) {
  const std::string scoped = prefix + element->Get<std::string>("name");
  Iso3 T_W = Iso3::Identity();
  if (statePose(element, "model '" + scoped + "'", T_W, findings)) state.model_W[scoped] = T_W;
  if (element->HasElement("scale")) {
    const auto scale = element->Get<ignition::math::Vector3d>("scale");
    if (scale != ignition::math::Vector3d::One)
      findings.push_back({"state scale " + fmt(scale.X()) + " " + fmt(scale.Y()) + " " + fmt(scale.Z()) +
                              " of model '" + scoped + "'" + location(element->GetElement("scale")),
                          "not applied, the model keeps its own size", true});
  }
  for (const auto& link : children(element, "link")) {
    const std::string link_name = scoped + "::" + link->Get<std::string>("name");
    if (statePose(link, "link '" + link_name + "'", T_W, findings)) state.link_W[link_name] = T_W;
  }
  for (const auto& nested : children(element, "model")) readModelState(nested, scoped + "::", state, findings);
}

SavedState readState(const sdf::ElementPtr& world_element, std::vector<Finding>& findings) {
  SavedState state;
  for (const auto& block : children(world_element, "state")) {
    for (const auto& model : children(block, "model")) readModelState(model, "", state, findings);
    for (const auto& deletions : children(block, "deletions"))
      for (const auto& name : children(deletions, "name")) state.deleted.insert(name->Get<std::string>());
    for (const auto& insertions : children(block, "insertions")) {
      const std::size_t n = children(insertions, "model").size();
      if (n > 0)
        findings.push_back({"state" + location(insertions) + " inserts " + std::to_string(n) +
                                " model(s), which this loader does not read",
                            "ignored", true});
    }
  }
  return state;
}

// --- Collision shapes ------------------------------------------------------------------------------------

struct Shape {
  SdfFootprint footprint;
  std::string label;
};

// Walks models, links and collisions, composing poses and turning each collision into a Shape or a Finding.
class ShapeCollector {
 public:
  ShapeCollector(std::string path, double ceiling_m, const SavedState& state)
      : path_(std::move(path)), ceiling_m_(ceiling_m), state_(state) {}

  void addModel(const sdf::Model& model, const Iso3& T_W_M, const std::string& scoped) {
    for (uint64_t i = 0; i < model.LinkCount(); ++i) {
      const sdf::Link& link = *model.LinkByIndex(i);
      const Iso3* saved = state_.link(scoped + "::" + link.Name());
      const Iso3 T_W_L = saved ? *saved : T_W_M * frameInModel(model, link.Name(), path_, 0);
      for (uint64_t c = 0; c < link.CollisionCount(); ++c) {
        const sdf::Collision& collision = *link.CollisionByIndex(c);
        const Iso3 T_W_C = collision.PoseRelativeTo().empty()
                               ? T_W_L * toIso3(collision.RawPose())
                               : T_W_M * frameInModel(model, collision.PoseRelativeTo(), path_, 0) *
                                     toIso3(collision.RawPose());
        addCollision(collision, T_W_C,
                     "model '" + scoped + "', link '" + link.Name() + "', collision '" + collision.Name() + "'");
      }
    }
    for (uint64_t i = 0; i < model.ModelCount(); ++i) {
      const sdf::Model& nested = *model.ModelByIndex(i);
      const std::string nested_scoped = scoped + "::" + nested.Name();
      const Iso3* saved = state_.model(nested_scoped);
      addModel(nested, saved ? *saved : T_W_M * frameInModel(model, nested.Name(), path_, 0), nested_scoped);
    }
  }

  std::vector<Shape>& shapes() { return shapes_; }
  std::vector<Finding>& findings() { return findings_; }

 private:
  void addCollision(const sdf::Collision& collision, const Iso3& T_W_C, const std::string& label) {
    const sdf::Geometry& geometry = *collision.Geom();
    const std::string where = location(collision.Element());
    const auto skip = [&](const std::string& what, const std::string& problem) {
      findings_.push_back({what + " in " + label + where + " " + problem, "skipped", true});
    };
    const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    std::optional<SdfFootprint> footprint;
    std::string kind;
    switch (geometry.Type()) {
      case sdf::GeometryType::BOX: {
        const auto s = geometry.BoxShape()->Size();
        kind = "box";
        if (positive(s.X()) && positive(s.Y()) && positive(s.Z()))
          footprint = SdfFootprint::box(Vec3(s.X(), s.Y(), s.Z()), T_W_C);
        break;
      }
      case sdf::GeometryType::CYLINDER: {
        const auto* s = geometry.CylinderShape();
        kind = "cylinder";
        if (positive(s->Radius()) && positive(s->Length()))
          footprint = SdfFootprint::cylinder(s->Radius(), s->Length(), T_W_C);
        break;
      }
      case sdf::GeometryType::SPHERE:
        kind = "sphere";
        if (positive(geometry.SphereShape()->Radius()))
          footprint = SdfFootprint::sphere(geometry.SphereShape()->Radius(), T_W_C);
        break;
      case sdf::GeometryType::CAPSULE: {
        const auto* s = geometry.CapsuleShape();
        kind = "capsule";
        if (positive(s->Radius()) && std::isfinite(s->Length()) && s->Length() >= 0.0)
          footprint = SdfFootprint::capsule(s->Radius(), s->Length(), T_W_C);
        break;
      }
      case sdf::GeometryType::ELLIPSOID: {
        const auto r = geometry.EllipsoidShape()->Radii();
        kind = "ellipsoid";
        if (positive(r.X()) && positive(r.Y()) && positive(r.Z()))
          footprint = SdfFootprint::ellipsoid(Vec3(r.X(), r.Y(), r.Z()), T_W_C);
        break;
      }
      case sdf::GeometryType::PLANE: {
        // The ground. Only say something when it is not where the World puts the ground.
        const auto n = geometry.PlaneShape()->Normal();
        const Vec3 normal_W = T_W_C.linear() * Vec3(n.X(), n.Y(), n.Z()).normalized();
        if (std::abs(normal_W.z()) < 1.0 - 1e-6 || std::abs(T_W_C.translation().z()) > 1e-6)
          findings_.push_back({"plane in " + label + where + " is not the horizontal plane z = 0",
                               "treated as the ground at z = 0", false});
        return;
      }
      case sdf::GeometryType::MESH:
        skip("mesh '" + geometry.MeshShape()->Uri() + "'", "cannot be rasterised");
        return;
      case sdf::GeometryType::HEIGHTMAP:
        skip("heightmap '" + geometry.HeightmapShape()->Uri() + "'", "cannot be rasterised");
        return;
      case sdf::GeometryType::EMPTY:
        if (geometry.Element() && geometry.Element()->HasElement("empty")) return;  // deliberately empty
        skip("geometry", "is empty or of a kind libsdformat 12 does not know");
        return;
      default:
        skip("geometry of type " + std::to_string(static_cast<int>(geometry.Type())), "is not supported");
        return;
    }
    if (!footprint) {
      skip(kind, "has a size that is not positive");
      return;
    }
    if (footprint->bottomZ() >= ceiling_m_) {
      findings_.push_back({kind + " in " + label + where + " lies entirely above the ceiling (bottom " +
                               fmt(footprint->bottomZ()) + " m >= " + fmt(ceiling_m_) + " m)",
                           "skipped, a ground robot passes under it", false});
      return;
    }
    if (footprint->topZ() <= 0.0) {
      findings_.push_back({kind + " in " + label + where + " lies entirely below the ground (top " +
                               fmt(footprint->topZ()) + " m <= 0)",
                           "skipped", false});
      return;
    }
    shapes_.push_back({*footprint, label});
  }

  std::string path_;
  double ceiling_m_;
  const SavedState& state_;
  std::vector<Shape> shapes_;
  std::vector<Finding> findings_;
};

// --- Files, model paths and libsdformat's errors -----------------------------------------------------------

// Name of the document's first element after the declaration, comments and DOCTYPE ("" if it does not
// start like XML). libsdformat would hand anything but <sdf> to its URDF parser, which prints to stderr.
std::string rootElement(const std::string& text, int& line) {
  std::size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (i < text.size()) {
    if (std::isspace(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    if (text[i] != '<') return "";
    std::string close;
    if (text.compare(i, 4, "<!--") == 0) close = "-->";
    else if (text.compare(i, 2, "<?") == 0) close = "?>";
    else if (text.compare(i, 2, "<!") == 0) close = ">";
    if (!close.empty()) {
      const std::size_t end = text.find(close, i + 2);
      if (end == std::string::npos) return "";
      i = end + close.size();
      continue;
    }
    std::size_t end = i + 1;
    while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '_' ||
                                 text[end] == '-' || text[end] == '.' || text[end] == ':'))
      ++end;
    line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(i), '\n'));
    return text.substr(i + 1, end - i - 1);
  }
  return "";
}

void checkIsSdfFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(fileError(path, "no such file"));
  if (!fs::is_regular_file(path, ec)) throw Error(fileError(path, "not a regular file"));
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw Error(fileError(path, "cannot be read"));
  int line = 1;
  const std::string root = rootElement(text.str(), line);
  if (text.str().find_first_not_of(" \t\r\n") == std::string::npos) throw Error(fileError(path, "empty file"));
  if (root.empty()) throw Error(fileError(path, "not an SDF file: it does not start with an XML element"));
  if (root != "sdf")
    throw Error(fileError(path, line, "not an SDF file: the root element is <" + root + ">, expected <sdf>"));
}

std::vector<std::string> splitPath(const std::string& list) {
  std::vector<std::string> dirs;
  std::size_t begin = 0;
  while (begin <= list.size()) {
    std::size_t end = list.find(':', begin);
    if (end == std::string::npos) end = list.size();
    if (end > begin) dirs.push_back(list.substr(begin, end - begin));
    begin = end + 1;
  }
  return dirs;
}

// model:// search order: option model_path, GAZEBO_MODEL_PATH, SDF_PATH, <world dir>/../models, <world dir>/models.
std::vector<std::string> modelDirs(const std::string& path, const std::string& model_path) {
  std::vector<std::string> dirs;
  std::error_code ec;
  for (const std::string& dir : splitPath(model_path)) {
    if (!fs::is_directory(dir, ec))
      throw Error(fileError(path, "option 'model_path': no such directory '" + dir + "'"));
    dirs.push_back(dir);
  }
  for (const char* var : {"GAZEBO_MODEL_PATH", "SDF_PATH"})
    if (const char* value = std::getenv(var))
      for (const std::string& dir : splitPath(value))
        if (fs::is_directory(dir, ec)) dirs.push_back(dir);
  fs::path world_dir = fs::path(path).parent_path();
  if (world_dir.empty()) world_dir = ".";
  for (const fs::path& dir : {world_dir / ".." / "models", world_dir / "models"})
    if (fs::is_directory(dir, ec)) dirs.push_back(dir.lexically_normal().string());
  return dirs;
}

// "Unable to find uri[X]" -> "X"
std::string uriOf(const std::string& message) {
  const std::size_t open = message.find("uri[");
  const std::size_t close = message.find(']', open);
  if (open == std::string::npos || close == std::string::npos) return message;
  return message.substr(open + 4, close - open - 4);
}

Finding unresolvedInclude(const sdf::Error& error) {
  const std::string uri = uriOf(error.Message());
  std::string where;
  if (error.FilePath())
    where = " at " + *error.FilePath() + (error.LineNumber() ? ":" + std::to_string(*error.LineNumber()) : "");
  const bool remote = uri.find("://") != std::string::npos && uri.rfind("model://", 0) != 0 &&
                      uri.rfind("file://", 0) != 0;
  if (remote) return {"remote include '" + uri + "'" + where + " is not fetched", "skipped", true};
  if (uri.rfind("model://", 0) == 0)
    return {"include '" + uri + "'" + where +
                " is not on the model path (model_path, GAZEBO_MODEL_PATH, SDF_PATH, <world dir>/../models, "
                "<world dir>/models)",
            "skipped", true};
  return {"include '" + uri + "'" + where + " could not be resolved (" + oneLine(error.Message()) + ")", "skipped",
          true};
}

// A real parse error: the file, the line if known, libsdformat's first message (tinyxml2's when the
// first one only says the file could not be read).
Error parseError(const std::string& path, const sdf::Error& error, const std::string& console_detail) {
  std::string message = oneLine(error.Message());
  std::optional<int> line;
  if (error.LineNumber() && (!error.FilePath() || *error.FilePath() == path)) line = error.LineNumber();
  const bool generic = error.Code() == sdf::ErrorCode::FILE_READ && message.rfind("Unable to read file:", 0) == 0;
  if (!console_detail.empty() && console_detail != message) {
    if (generic) {
      message = console_detail;
      const std::size_t at = message.find("Line number=");
      if (!line && message.find("[" + path + "]") != std::string::npos && at != std::string::npos)
        line = std::atoi(message.c_str() + at + 12);
    } else {
      message += " (" + console_detail + ")";
    }
  }
  if (error.FilePath() && *error.FilePath() != path) {
    message += " [in " + *error.FilePath() + (error.LineNumber() ? ":" + std::to_string(*error.LineNumber()) : "") +
               "]";
  }
  message = "libsdformat: " + message;
  return Error(line && *line > 0 ? fileError(path, *line, message) : fileError(path, message));
}

}  // namespace

World loadSdfWorld(const std::string& path, const Options& options) {
  const double resolution_m = options.getDouble("resolution", kDefaultResolutionM);
  const double margin_m = options.getDouble("margin", 0.0);
  const double ceiling_m = options.getDouble("ceiling", kDefaultCeilingM);
  const bool strict = options.getBool("strict", false);
  const std::string model_path = options.getString("model_path", "");
  if (!(resolution_m > 0.0))
    throw Error(fileError(path, "option 'resolution' must be a positive number of metres, got " + fmt(resolution_m)));
  if (!(margin_m >= 0.0)) throw Error(fileError(path, "option 'margin' must not be negative, got " + fmt(margin_m)));
  if (!(ceiling_m > 0.0)) throw Error(fileError(path, "option 'ceiling' must be positive, got " + fmt(ceiling_m)));

  checkIsSdfFile(path);
  sdf::ParserConfig config;
  for (const std::string& dir : modelDirs(path, model_path)) config.AddURIPath("model://", dir);
  // Nothing beyond the URI paths: without a callback libsdformat prints an error for every miss.
  config.SetFindCallback([](const std::string&) { return std::string(); });

  // libsdformat's console is one global stream, captured until the SDF objects are gone: loads in
  // parallel threads take turns.
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  ConsoleCapture console;
  sdf::Root root;
  std::vector<Finding> findings;
  const sdf::Errors errors = root.Load(path, config);
  for (const sdf::Error& error : errors)
    if (error.Code() == sdf::ErrorCode::URI_LOOKUP) findings.push_back(unresolvedInclude(error));
  for (const sdf::Error& error : errors)
    if (error.Code() != sdf::ErrorCode::URI_LOOKUP) throw parseError(path, error, console.firstError());

  std::string name;
  SavedState state;
  std::vector<Shape> shapes;
  if (root.WorldCount() > 0) {
    const sdf::World& world = *root.WorldByIndex(0);
    name = world.Name();
    if (root.WorldCount() > 1)
      findings.push_back({"file defines " + std::to_string(root.WorldCount()) + " worlds",
                          "loaded only the first, '" + name + "'", false});
    state = readState(world.Element(), findings);
    ShapeCollector collector(path, ceiling_m, state);
    for (uint64_t i = 0; i < world.ModelCount(); ++i) {
      const sdf::Model& model = *world.ModelByIndex(i);
      if (state.deleted.count(model.Name())) continue;
      const Iso3* saved = state.model(model.Name());
      collector.addModel(model, saved ? *saved : frameInWorld(world, model.Name(), path, 0), model.Name());
    }
    for (const auto& [scoped, pose] : state.model_W)
      if (!state.used.count(scoped))
        findings.push_back({"state names model '" + scoped + "', which is not in the world", "ignored", true});
    for (const auto& [scoped, pose] : state.link_W)
      if (!state.used.count(scoped) && state.used.count(scoped.substr(0, scoped.rfind("::"))))
        findings.push_back({"state names link '" + scoped + "', which is not in its model", "ignored", true});
    findings.insert(findings.end(), collector.findings().begin(), collector.findings().end());
    shapes = std::move(collector.shapes());
  } else if (const sdf::Model* model = root.Model()) {
    // A bare model file: the model is the world, placed by its own pose.
    name = model->Name();
    ShapeCollector collector(path, ceiling_m, state);
    collector.addModel(*model, toIso3(model->RawPose()) * placementCorrection(*model, path, 0), model->Name());
    findings.insert(findings.end(), collector.findings().begin(), collector.findings().end());
    shapes = std::move(collector.shapes());
  } else {
    throw Error(fileError(path, "contains neither a <world> nor a <model>"));
  }

  if (strict) {
    const auto lost = std::find_if(findings.begin(), findings.end(), [](const Finding& f) { return f.lost; });
    if (lost != findings.end()) {
      const auto more = std::count_if(findings.begin(), findings.end(), [](const Finding& f) { return f.lost; }) - 1;
      throw Error(fileError(path, lost->text + ": refused (option strict=true)" +
                                      (more > 0 ? "; " + std::to_string(more) + " more such item(s)" : "")));
    }
  }
  if (shapes.empty()) {
    std::string why = "no box, cylinder, sphere, capsule or ellipsoid collision geometry to rasterise";
    if (!findings.empty())
      why += " (" + std::to_string(findings.size()) + " item(s) skipped; first: " + findings[0].warning() + ")";
    throw Error(fileError(path, why));
  }

  // Bounds: what the shapes span, snapped outward to the grid (lines at multiples of the resolution).
  Bounds2 extent = shapes[0].footprint.extent();
  for (const Shape& s : shapes) {
    const Bounds2& e = s.footprint.extent();
    extent = {std::min(extent.min_x, e.min_x), std::max(extent.max_x, e.max_x), std::min(extent.min_y, e.min_y),
              std::max(extent.max_y, e.max_y)};
  }
  const double tol = kGridTolerance;
  const double ix0 = std::floor((extent.min_x - margin_m) / resolution_m + tol);
  const double iy0 = std::floor((extent.min_y - margin_m) / resolution_m + tol);
  const double ix1 = std::max(ix0 + 1.0, std::ceil((extent.max_x + margin_m) / resolution_m - tol));
  const double iy1 = std::max(iy0 + 1.0, std::ceil((extent.max_y + margin_m) / resolution_m - tol));
  if ((ix1 - ix0) * (iy1 - iy0) > 4.0e8)
    throw Error(fileError(path, "the geometry spans " + fmt(extent.max_x - extent.min_x) + " x " +
                                    fmt(extent.max_y - extent.min_y) + " m, too many cells at resolution " +
                                    fmt(resolution_m) + " m; use a coarser resolution"));

  World world(name, path, ix0 * resolution_m, iy0 * resolution_m, static_cast<int>(ix1 - ix0),
              static_cast<int>(iy1 - iy0), resolution_m);
  for (const Shape& s : shapes) s.footprint.rasterise(world, tol * resolution_m);
  for (const Finding& f : findings) world.warnings().push_back(f.warning());
  return world;
}

}  // namespace hitmap::world
