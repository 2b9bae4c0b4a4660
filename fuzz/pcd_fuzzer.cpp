// PCD point clouds (loadPcdWorld; ascii, binary and binary_compressed bodies) at a coarse 0.5 m resolution,
// worlds of at most 1e6 cells.
#include "FuzzSupport.h"
#include "hitmap/world/WorldLoader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = hitmap::fuzz::writeFile("input.pcd", data, size);
  return hitmap::fuzz::expectErrorOnly([&] {
    hitmap::Options options(path);
    options.set("resolution", "0.5");
    // Worlds of up to 1e6 cells: a stray far point makes a legal but slow grid (the default limit is 5e7 cells,
    // LoaderRegressionTest.PcdWithAStrayFarPointIsRefusedByItsExtent), which is a timeout, not a crash.
    options.set("max_cells", "1e6");
    hitmap::world::loadPcdWorld(path, options);
  });
}
