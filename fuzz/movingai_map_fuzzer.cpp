// Moving AI grid maps (loadMovingAiWorld), at the default one world cell per map cell.
#include "FuzzSupport.h"
#include "hitmap/world/WorldLoader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = hitmap::fuzz::writeFile("input.map", data, size);
  return hitmap::fuzz::expectErrorOnly([&] {
    hitmap::Options options(path);
    hitmap::world::loadMovingAiWorld(path, options);
  });
}
