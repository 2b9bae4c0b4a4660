// PCD point clouds (loadPcdWorld; ascii, binary and binary_compressed bodies) at a coarse 0.5 m resolution.
#include "FuzzSupport.h"
#include "hitmap/world/WorldLoader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = hitmap::fuzz::writeFile("input.pcd", data, size);
  return hitmap::fuzz::expectErrorOnly([&] {
    hitmap::Options options(path);
    options.set("resolution", "0.5");
    hitmap::world::loadPcdWorld(path, options);
  });
}
