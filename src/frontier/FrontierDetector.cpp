#include "hitmap/frontier/FrontierDetector.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hitmap/common/Error.h"

namespace hitmap::frontier {

namespace {

using map::CellClass;
using map::WindowGrid;

// The wave's queue holds cells as (iy << 16 | ix), so no division by the window size per popped cell; the
// cluster targets use int64 sums of up to size^3 and 128-bit squares of them (see update()). 8192 cells is 819 m
// at 0.1 m (a baseline's global costmap over the 200 m `large` scene needs about 2000).
constexpr int kMaxWindowCells = 8192;
__extension__ using Int128 = __int128;  // GCC and Clang; __extension__ keeps -Wpedantic quiet
constexpr std::uint8_t kSeen = 0x80;  // scratch bit of the clustering, cleared before update() returns

constexpr std::uint8_t kUnknown = static_cast<std::uint8_t>(CellClass::Unknown);
constexpr std::uint8_t kTraversable = static_cast<std::uint8_t>(CellClass::Traversable);

std::uint32_t pack(int ix, int iy) { return (static_cast<std::uint32_t>(iy) << 16) | static_cast<std::uint32_t>(ix); }
int packedX(std::uint32_t p) { return static_cast<int>(p & 0xFFFFu); }
int packedY(std::uint32_t p) { return static_cast<int>(p >> 16); }

const FrontierDetector::Params& validated(const FrontierDetector::Params& p) {
  if (p.min_cluster_cells < 1)
    throw Error("FrontierDetector: min_cluster_cells must be >= 1, got " + std::to_string(p.min_cluster_cells));
  if (!(std::isfinite(p.start_search_radius_m) && p.start_search_radius_m >= 0.0))
    throw Error("FrontierDetector: start_search_radius_m must be finite and >= 0, got " +
                std::to_string(p.start_search_radius_m));
  return p;
}

// At most this many clusters of >= m cells fit in an s x s window. Grow each cluster C by a 2 x 2 block (C
// plus its copies shifted by (1, 0), (0, 1), (1, 1)): clusters are not 8-adjacent, so the grown sets are
// disjoint, and all lie in (s + 1)^2 cells. Growing along rows adds >= 1 cell per row of C, then along
// columns >= 1 per column and one more, so a grown cluster has >= k + rows + cols + 1 cells, with
// rows * cols >= k: at least m + min_r (r + ceil(m / r)) + 1 for k >= m (8 for m = 3).
std::size_t maxClusters(int s, int m) {
  std::size_t perimeter = static_cast<std::size_t>(m) + 1;
  for (int r = 1; r <= m; ++r) perimeter = std::min<std::size_t>(perimeter, r + (m + r - 1) / r);
  const std::size_t area = static_cast<std::size_t>(s + 1) * static_cast<std::size_t>(s + 1);
  return area / (static_cast<std::size_t>(m) + perimeter + 1);
}

}  // namespace

std::size_t FrontierResult::memoryBytes() const {
  return sizeof(*this) + flags.capacity() * sizeof(std::uint8_t) + clusters.capacity() * sizeof(FrontierCluster) +
         cluster_cells.capacity() * sizeof(std::uint32_t);
}

FrontierDetector::FrontierDetector(const Params& params) : params_(validated(params)) {}

std::size_t FrontierDetector::memoryBytes() const { return sizeof(*this) + queue_.capacity() * sizeof(std::uint32_t) + unknown_.capacity(); }

FrontierStart FrontierDetector::findStart(const WindowGrid& grid, const std::uint8_t* cls, const std::uint8_t* free,
                                          int robot_ix, int robot_iy, std::uint32_t& start_cell) const {
  const auto isFree = [cls, free](std::size_t i) { return cls[i] == kTraversable && free[i] != 0; };
  const std::size_t robot = grid.index(robot_ix, robot_iy);
  if (isFree(robot)) {
    start_cell = static_cast<std::uint32_t>(robot);
    return FrontierStart::RobotCell;
  }
  // Rows, then columns, ascending: the first of equally near cells found is the one of smallest index.
  const double r_cells = params_.start_search_radius_m / grid.resolution_m;
  const double limit2 = r_cells * r_cells + 1e-9;
  const int reach = static_cast<int>(std::min<double>(std::floor(r_cells + 1e-9), grid.size));
  long best_d2 = -1;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const int ix = robot_ix + dx;
      const int iy = robot_iy + dy;
      const long d2 = static_cast<long>(dx) * dx + static_cast<long>(dy) * dy;
      if (!grid.isInside(ix, iy) || d2 > limit2 || !isFree(grid.index(ix, iy))) continue;
      if (best_d2 < 0 || d2 < best_d2) {
        best_d2 = d2;
        start_cell = static_cast<std::uint32_t>(grid.index(ix, iy));
      }
    }
  }
  return best_d2 < 0 ? FrontierStart::None : FrontierStart::NearestFree;
}

void FrontierDetector::update(const WindowGrid& grid, const std::vector<CellClass>& classes,
                              const std::vector<std::uint8_t>& free_mask, int robot_ix, int robot_iy,
                              FrontierResult& out, const std::vector<std::uint8_t>* seen_before) {
  const int s = grid.size;
  if (s <= 0 || s > kMaxWindowCells)
    throw Error("FrontierDetector: window size must be in [1, " + std::to_string(kMaxWindowCells) + "] cells, got " +
                std::to_string(s));
  if (!(std::isfinite(grid.resolution_m) && grid.resolution_m > 0.0))
    throw Error("FrontierDetector: window resolution_m must be finite and positive, got " +
                std::to_string(grid.resolution_m));
  const std::size_t n = grid.cellCount();
  const std::string window = std::to_string(s) + " x " + std::to_string(s) + " window";
  if (classes.size() != n)
    throw Error("FrontierDetector: classes has " + std::to_string(classes.size()) + " cells, the " + window + " " +
                std::to_string(n));
  if (free_mask.size() != n)
    throw Error("FrontierDetector: the free mask has " + std::to_string(free_mask.size()) + " cells, the " + window +
                " " + std::to_string(n));
  if (seen_before != nullptr && seen_before->size() != n)
    throw Error("FrontierDetector: seen_before has " + std::to_string(seen_before->size()) + " cells, the " + window +
                " " + std::to_string(n));
  if (!grid.isInside(robot_ix, robot_iy))
    throw Error("FrontierDetector: robot cell (" + std::to_string(robot_ix) + ", " + std::to_string(robot_iy) +
                ") is outside the " + window);

  // Buffers are sized here only on the first call or when the window size changes.
  if (out.flags.size() != n) out.flags.assign(n, 0);
  if (out.cluster_cells.capacity() < n) out.cluster_cells.reserve(n);
  const std::size_t max_clusters = maxClusters(s, params_.min_cluster_cells);
  if (out.clusters.capacity() < max_clusters) out.clusters.reserve(max_clusters);
  if (queue_.size() < n) queue_.assign(n, 0);

  std::uint8_t* flags = out.flags.data();
  std::fill(flags, flags + n, std::uint8_t{0});
  out.clusters.clear();
  out.cluster_cells.clear();
  out.reached_count = out.frontier_count = out.kept_count = 0;
  out.start_cell = 0;

  const auto* cls = reinterpret_cast<const std::uint8_t*>(classes.data());
  const std::uint8_t* free = free_mask.data();
  unknown_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    unknown_[i] = cls[i] == kUnknown && (seen_before == nullptr || (*seen_before)[i] == 0) ? 1 : 0;
  const std::uint8_t* unknown = unknown_.data();
  std::uint32_t start = 0;
  out.start = findStart(grid, cls, free, robot_ix, robot_iy, start);
  if (out.start == FrontierStart::None) return;
  out.start_cell = start;

  // The wave: BFS through free cells, 4-connected; each reached cell is tested for an Unknown 8-neighbour.
  const bool edge_is_frontier = params_.window_edge_is_frontier;
  const std::ptrdiff_t row = s;
  std::uint32_t* queue = queue_.data();
  std::size_t head = 0;
  std::size_t tail = 0;
  queue[tail++] = pack(static_cast<int>(start % s), static_cast<int>(start / s));
  flags[start] = FrontierResult::kReached;
  std::size_t frontier_count = 0;
  while (head < tail) {
    const std::uint32_t p = queue[head++];
    const int ix = packedX(p);
    const int iy = packedY(p);
    const std::ptrdiff_t i = static_cast<std::ptrdiff_t>(iy) * row + ix;
    const bool interior = ix > 0 && iy > 0 && ix < s - 1 && iy < s - 1;
    bool frontier = false;
    if (interior) {
      const std::uint8_t* u = unknown + i;
      frontier = (u[-1] | u[1] | u[-row] | u[row] | u[-row - 1] | u[-row + 1] | u[row - 1] | u[row + 1]) != 0;
    } else {
      for (int dy = -1; dy <= 1 && !frontier; ++dy) {
        for (int dx = -1; dx <= 1 && !frontier; ++dx) {
          if (dx == 0 && dy == 0) continue;
          frontier = grid.isInside(ix + dx, iy + dy) ? unknown[i + dy * row + dx] != 0 : edge_is_frontier;
        }
      }
    }
    if (frontier) {
      flags[i] |= FrontierResult::kFrontier;
      ++frontier_count;
    }
    const auto visit = [&](int jx, int jy, std::ptrdiff_t j) {
      if (flags[j] == 0 && cls[j] == kTraversable && free[j] != 0) {
        flags[j] = FrontierResult::kReached;
        queue[tail++] = pack(jx, jy);
      }
    };
    if (ix > 0) visit(ix - 1, iy, i - 1);
    if (ix < s - 1) visit(ix + 1, iy, i + 1);
    if (iy > 0) visit(ix, iy - 1, i - row);
    if (iy < s - 1) visit(ix, iy + 1, i + row);
  }
  out.reached_count = tail;
  out.frontier_count = frontier_count;
  if (frontier_count == 0) return;

  // Clusters: 8-connected components of the frontier cells, seeded in ascending index order, so the clusters
  // come out sorted by their smallest cell. The queue is free again and holds one component at a time.
  const int m = params_.min_cluster_cells;
  const double res = grid.resolution_m;
  const auto us = static_cast<std::uint32_t>(s);
  std::size_t found = 0;
  for (std::size_t seed = 0; seed < n && found < frontier_count; ++seed) {
    if ((flags[seed] & (FrontierResult::kFrontier | kSeen)) != FrontierResult::kFrontier) continue;
    head = tail = 0;
    queue[tail++] = static_cast<std::uint32_t>(seed);
    flags[seed] |= kSeen;
    while (head < tail) {
      const std::uint32_t c = queue[head++];
      const int ix = static_cast<int>(c % us);
      const int iy = static_cast<int>(c / us);
      for (int dy = -1; dy <= 1; ++dy) {
        const int jy = iy + dy;
        if (jy < 0 || jy >= s) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int jx = ix + dx;
          if (jx < 0 || jx >= s) continue;
          const std::size_t j = static_cast<std::size_t>(jy) * s + jx;
          if ((flags[j] & (FrontierResult::kFrontier | kSeen)) == FrontierResult::kFrontier) {
            flags[j] |= kSeen;
            queue[tail++] = static_cast<std::uint32_t>(j);
          }
        }
      }
    }
    found += tail;
    if (tail < static_cast<std::size_t>(m)) continue;

    std::sort(queue, queue + tail);
    FrontierCluster cluster;
    cluster.id = static_cast<int>(out.clusters.size());
    cluster.first = static_cast<std::uint32_t>(out.cluster_cells.size());
    cluster.size = static_cast<std::uint32_t>(tail);
    // Exact integers: with T cells summing to (X, Y), |centre - centroid|^2 = ((T ix - X)^2 + (T iy - Y)^2) / T^2
    // in cells, so ties are real ties (|T ix - X| <= s^3 fits int64, its square Int128, up to kMaxWindowCells).
    std::int64_t sum_x = 0;
    std::int64_t sum_y = 0;
    for (std::size_t k = 0; k < tail; ++k) {
      const std::uint32_t c = queue[k];
      flags[c] |= FrontierResult::kKept;
      out.cluster_cells.push_back(c);
      sum_x += c % us;
      sum_y += c / us;
    }
    const auto t = static_cast<std::int64_t>(tail);
    Int128 best = -1;
    for (std::size_t k = 0; k < tail; ++k) {  // ascending, strict <: ties go to the smallest index
      const std::uint32_t c = queue[k];
      const Int128 ex = t * static_cast<std::int64_t>(c % us) - sum_x;
      const Int128 ey = t * static_cast<std::int64_t>(c / us) - sum_y;
      const Int128 d2 = ex * ex + ey * ey;
      if (best < 0 || d2 < best) {
        best = d2;
        cluster.target_cell = c;
      }
    }
    const double mean_x = static_cast<double>(sum_x) / tail;
    const double mean_y = static_cast<double>(sum_y) / tail;
    cluster.centroid_O = grid.origin_O + Vec2((mean_x + 0.5) * res, (mean_y + 0.5) * res);
    cluster.target_O =
        grid.cellCenter(static_cast<int>(cluster.target_cell % us), static_cast<int>(cluster.target_cell / us));
    out.clusters.push_back(cluster);
  }
  out.kept_count = out.cluster_cells.size();
  for (std::size_t i = 0; i < n; ++i) flags[i] &= static_cast<std::uint8_t>(~kSeen);
}

}  // namespace hitmap::frontier
