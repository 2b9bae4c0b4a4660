#include "hitmap/map/SeenMask.h"

#include <cmath>
#include <iterator>
#include <string>

#include "hitmap/common/Error.h"

namespace hitmap::map {

namespace {

// The window's cell (0, 0) in global cell coordinates.
void originCell(const WindowGrid& g, std::int64_t& gx0, std::int64_t& gy0) {
  gx0 = static_cast<std::int64_t>(std::llround(g.origin_O.x() / g.resolution_m));
  gy0 = static_cast<std::int64_t>(std::llround(g.origin_O.y() / g.resolution_m));
}

}  // namespace

void SeenMask::checkResolution(const WindowGrid& g) {
  if (!(g.resolution_m > 0.0) || !std::isfinite(g.resolution_m))
    throw Error("SeenMask: the window's resolution must be finite and > 0");
  if (resolution_m_ == 0.0) resolution_m_ = g.resolution_m;
  if (g.resolution_m != resolution_m_)
    throw Error("SeenMask: the window's resolution changed from " + std::to_string(resolution_m_) + " to " +
                std::to_string(g.resolution_m) + " m; clear() first");
}

void SeenMask::mark(const WindowGrid& g, const std::vector<CellClass>& classes) {
  if (classes.size() != g.cellCount())
    throw Error("SeenMask: " + std::to_string(classes.size()) + " classes for a window of " +
                std::to_string(g.cellCount()) + " cells");
  checkResolution(g);
  ++marks_;
  std::int64_t gx0 = 0, gy0 = 0;
  originCell(g, gx0, gy0);
  for (int iy = 0; iy < g.size; ++iy) {
    const std::int64_t gy = gy0 + iy;
    Tile* tile = nullptr;
    std::int64_t tile_x = 0;
    for (int ix = 0; ix < g.size; ++ix) {
      if (classes[g.index(ix, iy)] == CellClass::Unknown) continue;
      const std::int64_t gx = gx0 + ix;
      const std::int64_t tx = gx >> kTileBits;
      if (tile == nullptr || tx != tile_x) {
        Tile& t = tiles_[key(tx, gy >> kTileBits)];
        if (t.rows.empty()) t.rows.assign(kTile, 0);
        t.last_mark = marks_;
        tile = &t;
        tile_x = tx;
      }
      tile->rows[static_cast<std::size_t>(gy & (kTile - 1))] |= std::uint64_t{1} << (gx & (kTile - 1));
    }
  }
  if (forget_after_marks_ == 0) return;
  for (auto it = tiles_.begin(); it != tiles_.end();)
    it = marks_ - it->second.last_mark >= forget_after_marks_ ? tiles_.erase(it) : std::next(it);
}

bool SeenMask::seen(std::int64_t gx, std::int64_t gy) const {
  const auto it = tiles_.find(key(gx >> kTileBits, gy >> kTileBits));
  return it != tiles_.end() &&
         ((it->second.rows[static_cast<std::size_t>(gy & (kTile - 1))] >> (gx & (kTile - 1))) & 1u);
}

void SeenMask::unroll(const WindowGrid& g, std::vector<std::uint8_t>& out) const {
  out.assign(g.cellCount(), 0);
  if (tiles_.empty() || !(g.resolution_m > 0.0)) return;
  std::int64_t gx0 = 0, gy0 = 0;
  originCell(g, gx0, gy0);
  for (int iy = 0; iy < g.size; ++iy) {
    const std::int64_t gy = gy0 + iy;
    const std::vector<std::uint64_t>* tile = nullptr;
    std::int64_t tile_x = 0;
    bool looked_up = false;
    for (int ix = 0; ix < g.size; ++ix) {
      const std::int64_t gx = gx0 + ix;
      const std::int64_t tx = gx >> kTileBits;
      if (!looked_up || tx != tile_x) {
        const auto it = tiles_.find(key(tx, gy >> kTileBits));
        tile = it == tiles_.end() ? nullptr : &it->second.rows;
        tile_x = tx;
        looked_up = true;
      }
      if (tile && (((*tile)[static_cast<std::size_t>(gy & (kTile - 1))] >> (gx & (kTile - 1))) & 1u))
        out[g.index(ix, iy)] = 1;
    }
  }
}

void SeenMask::clear() {
  tiles_.clear();
  resolution_m_ = 0.0;
  marks_ = 0;
}

std::size_t SeenMask::memoryBytes() const {
  // A tile's words plus the hash node (key, vector header and stamp, next pointer, bucket).
  return tiles_.size() * (kTile * sizeof(std::uint64_t) + sizeof(std::int64_t) + sizeof(Tile) + 2 * sizeof(void*));
}

}  // namespace hitmap::map
