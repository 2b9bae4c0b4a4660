// Moving AI scenario files (loadMovingAiScenarios) against a fixed 8 x 6 map of 0.5 m cells.
#include "FuzzSupport.h"
#include "hitmap/world/WorldLoader.h"

namespace {
const hitmap::world::World& fixedMap() {
  static const hitmap::world::World world = [] {
    const std::string path = hitmap::fuzz::writeFile("fixed.map",
                                                     "type octile\nheight 6\nwidth 8\nmap\n"
                                                     "........\n.@@@@...\n....@...\n.T..@...\n....@..W\n........\n");
    hitmap::Options options(path);
    options.set("cell_size", "0.5");
    options.set("resolution", "0.25");
    return hitmap::world::loadMovingAiWorld(path, options);
  }();
  return world;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const hitmap::world::World& world = fixedMap();
  const std::string path = hitmap::fuzz::writeFile("input.map.scen", data, size);
  return hitmap::fuzz::expectErrorOnly([&] { hitmap::world::loadMovingAiScenarios(path, world, 0.5); });
}
