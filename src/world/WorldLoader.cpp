#include "hitmap/world/WorldLoader.h"

#include <algorithm>
#include <cctype>

#include "hitmap/common/Error.h"

namespace hitmap::world {

namespace {

std::string lowerExtension(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

void splitUri(const std::string& uri, std::string& path, Options& options) {
  const std::size_t q = uri.find('?');
  path = uri.substr(0, q);
  options = Options::parse(q == std::string::npos ? "" : uri.substr(q + 1), path);
}

World loadWorld(const std::string& uri) {
  std::string path;
  Options options;
  splitUri(uri, path, options);
  if (path.empty()) throw Error("world: empty world name");

  // step_max is read here for every source, so each loader sees only its own options.
  const double step_max = options.getDouble("step_max", World::kDefaultStepMaxM);
  if (!(step_max > 0.0)) throw Error(path + ": option 'step_max' must be positive");

  World world = [&] {
    if (path.rfind("scene:", 0) == 0) return makeScene(path.substr(6), options);
    const std::string ext = lowerExtension(path);
    if (ext == "world" || ext == "sdf") return loadSdfWorld(path, options);
    if (ext == "yaml" || ext == "yml") return loadMapServerWorld(path, options);
    if (ext == "map") return loadMovingAiWorld(path, options);
    if (ext == "pcd") return loadPcdWorld(path, options);
    if (ext == "bt") return loadOctomapWorld(path, options);
    throw Error(path + ": unknown world format '" + ext +
                "' (expected .world/.sdf, .yaml, .map, .pcd, .bt or scene:NAME)");
  }();
  options.requireAllUsed();
  world.setStepMax(step_max);
  return world;
}

}  // namespace hitmap::world
