#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "hitmap/map/WindowGrid.h"

namespace hitmap::map {

// Which cells of the odometry frame the local map has ever known (one bit per cell, in 64 x 64-cell tiles made
// as the robot reaches new ground).
//
// Why: the rolling window forgets what it leaves. Driving away and back, the cells that scroll in again are
// Unknown, and those the sensor does not look at again stay so: to the wave-front detector they are frontiers,
// and an exploration planner shuttles between two places whose forgotten cells keep calling it back. With this
// mask, only cells never known make frontiers. Cost: 1 bit per cell the window ever covered with knowledge
// (0.1 m cells: 12.5 KB per 1000 m^2), beside the roadmap it keeps.
//
// Cells are integer coordinates round(origin / resolution) + window index, so a window at a fixed resolution
// aligned to its cells (as LocalElevationMap's is) maps cell to bit exactly. Not thread-safe.
//
// Forgetting (forget_after_marks > 0): a tile that no mark() has touched for that many calls goes. The mask is in
// the odometry frame, and in a long drifted run the same places come back at other odometry coordinates lap after
// lap, so without it the mask grows with the driving, not with the area (the soak: 62 -> 92 kB over 20000 frames
// while the true area grew 2%). A forgotten cell makes frontiers again if the window forgets it too, as without the
// mask; runs shorter than forget_after_marks frames never forget.
class SeenMask {
 public:
  // 0: never forget.
  explicit SeenMask(std::uint32_t forget_after_marks = 0) : forget_after_marks_(forget_after_marks) {}

  // Marks the window's cells whose class is not Unknown, then forgets the tiles not touched for
  // forget_after_marks calls. Throws hitmap::Error on a size mismatch or a resolution different from the first
  // call's.
  void mark(const WindowGrid& grid, const std::vector<CellClass>& classes);
  // out[i] = 1 where the window's cell i has been marked (window order; resized to the window).
  void unroll(const WindowGrid& grid, std::vector<std::uint8_t>& out) const;
  bool seen(std::int64_t gx, std::int64_t gy) const;

  void clear();
  std::size_t tileCount() const { return tiles_.size(); }
  std::size_t memoryBytes() const;

 private:
  static constexpr int kTileBits = 6;  // 64 cells
  static constexpr int kTile = 1 << kTileBits;
  struct Tile {
    std::vector<std::uint64_t> rows;  // kTile rows of one 64-bit word
    std::uint64_t last_mark = 0;      // the mark() call that last touched it
  };
  // The shift is done unsigned: a negative tile index shifted left is undefined behaviour (UBSan found it).
  static std::int64_t key(std::int64_t tx, std::int64_t ty) {
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(tx) << 32) ^ (ty & 0xffffffff);
  }
  void checkResolution(const WindowGrid& grid);

  std::unordered_map<std::int64_t, Tile> tiles_;
  double resolution_m_ = 0.0;
  std::uint32_t forget_after_marks_ = 0;
  std::uint64_t marks_ = 0;
};

}  // namespace hitmap::map
