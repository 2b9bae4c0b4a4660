// Builds a world with a wall 2 m ahead, casts one ray with the installed library and prints the range.
#include <cstdio>

#include "hitmap/world/World.h"

int main() {
  hitmap::world::World world("consumer", "consumer", -1.0, -3.0, 100, 120, 0.05);
  world.raiseRect(hitmap::Vec2(2.1, 0.0), hitmap::Vec2(0.2, 4.0), 0.0, 1.0f);
  const auto hit = world.castRay(hitmap::Vec3(0.0, 0.0, 0.3), hitmap::Vec3(1.0, 0.0, 0.0), 10.0);
  std::printf("hit %d range %.6f\n", hit.hit ? 1 : 0, hit.range_m);
  return hit.hit ? 0 : 1;
}
