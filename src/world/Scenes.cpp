#include <string>
#include <utility>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/world/WorldLoader.h"
#include "hitmap/world/scenes/BugTrapScene.h"
#include "hitmap/world/scenes/CampusScene.h"
#include "hitmap/world/scenes/ForestScene.h"
#include "hitmap/world/scenes/LargeScene.h"
#include "hitmap/world/scenes/LowWallScene.h"
#include "hitmap/world/scenes/RoomsScene.h"
#include "hitmap/world/scenes/SlopesScene.h"

namespace hitmap::world {

namespace {

using SceneGenerator = World (*)(const Options&);

template <typename Params, World (*make)(const Params&)>
World generate(const Options& options) {
  return make(Params::fromOptions(options));
}

// The one name -> generator registry. Each generator reads the options it knows; loadWorld() refuses the
// keys nobody read. Every scene takes seed (default 0) and resolution (m, default 0.05; large 0.1), and:
//   bugtrap  wall_height, gap_width, door_width                      15 x 20 m
//   lowwall  wall_height (0.09), wall_length                          (wall_length + 4) x 12 m
//   rooms    cols, bands, room_size, corridor_width, door_width,
//            interior_door_prob, wall_height                          24 x 20 m by default
//   campus   building_height                                          60 x 70 m
//   forest   size_m (30), density (trees per 100 m^2), clearance, min_radius, max_radius
//   slopes   plateau_height, rough_stddev, step_max                   30 x 20 m
//   large    size_m (200)
// The generators and their Params (with defaults and units) are in scenes/<Name>Scene.h.
const std::vector<std::pair<std::string, SceneGenerator>>& registry() {
  using namespace scenes;
  static const std::vector<std::pair<std::string, SceneGenerator>> kScenes = {
      {"bugtrap", &generate<BugTrapSceneParams, &makeBugTrapScene>},
      {"lowwall", &generate<LowWallSceneParams, &makeLowWallScene>},
      {"rooms", &generate<RoomsSceneParams, &makeRoomsScene>},
      {"campus", &generate<CampusSceneParams, &makeCampusScene>},
      {"forest", &generate<ForestSceneParams, &makeForestScene>},
      {"slopes", &generate<SlopesSceneParams, &makeSlopesScene>},
      {"large", &generate<LargeSceneParams, &makeLargeScene>},
  };
  return kScenes;
}

}  // namespace

World makeScene(const std::string& name, const Options& options) {
  for (const auto& [scene, generator] : registry())
    if (scene == name) return generator(options);
  std::string valid;
  for (const auto& entry : registry()) valid += (valid.empty() ? "" : ", ") + entry.first;
  throw Error(fileError("scene:" + name, "unknown scene '" + name + "' (valid scenes: " + valid + ")"));
}

std::vector<std::string> sceneNames() {
  std::vector<std::string> names;
  for (const auto& entry : registry()) names.push_back(entry.first);
  return names;
}

}  // namespace hitmap::world
