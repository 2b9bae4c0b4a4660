// map_server images (loadMapServerWorld): the fuzzed bytes are the image of a fixed YAML. The file is named
// .pgm, but the loader sniffs the content, so PNG and other formats OpenCV reads are reached too.
#include "FuzzSupport.h"
#include "hitmap/world/WorldLoader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string yaml = hitmap::fuzz::writeFile(
      "map.yaml",
      "image: image.pgm\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n");
  hitmap::fuzz::writeFile("image.pgm", data, size);
  return hitmap::fuzz::expectErrorOnly([&] {
    hitmap::Options options(yaml);
    hitmap::world::loadMapServerWorld(yaml, options);
  });
}
