// map_server YAML (loadMapServerWorld) with a fixed 4 x 3 PGM beside it, named map.pgm (the seeds refer to it).
#include "FuzzSupport.h"
#include "hitmap/world/WorldLoader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string image =
      hitmap::fuzz::writeFile("map.pgm", std::string("P5\n4 3\n255\n") + std::string("\xff\x00\xcd\x80\xff\xff\x00\x00\xcd\xcd\x80\xff", 12));
  (void)image;
  const std::string path = hitmap::fuzz::writeFile("input.yaml", data, size);
  return hitmap::fuzz::expectErrorOnly([&] {
    hitmap::Options options(path);
    hitmap::world::loadMapServerWorld(path, options);
  });
}
