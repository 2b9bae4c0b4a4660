// Gazebo SDF worlds (loadSdfWorld). A coarse resolution keeps legitimately large worlds small; strict so that
// model:// includes and meshes are refused instead of searched for on the machine.
#include "FuzzSupport.h"
#include "hitmap/world/WorldLoader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = hitmap::fuzz::writeFile("input.world", data, size);
  return hitmap::fuzz::expectErrorOnly([&] {
    hitmap::Options options(path);
    options.set("resolution", "0.25");
    options.set("strict", "true");
    hitmap::world::loadSdfWorld(path, options);
  });
}
