#include "hitmap/map/Inflation.h"

#include <algorithm>
#include <cmath>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "hitmap/common/Error.h"

namespace hitmap::map {

namespace {

// Squared distances in cells stay below 10 size^2 (see update()), so int32 holds them up to this size.
constexpr int kMaxWindowCells = 14000;

const Inflation::Params& validated(const Inflation::Params& p) {
  if (!(std::isfinite(p.robot_radius_m) && p.robot_radius_m >= 0.0))
    throw Error("Inflation: robot_radius_m must be finite and >= 0, got " + std::to_string(p.robot_radius_m));
  return p;
}

}  // namespace

Inflation::Inflation(const Params& params) : params_(validated(params)) {}

void Inflation::update(const WindowGrid& grid, const std::vector<CellClass>& classes) {
  if (grid.size <= 0 || grid.size > kMaxWindowCells)
    throw Error("Inflation: window size must be in [1, " + std::to_string(kMaxWindowCells) + "] cells, got " +
                std::to_string(grid.size));
  if (!(std::isfinite(grid.resolution_m) && grid.resolution_m > 0.0))
    throw Error("Inflation: window resolution_m must be finite and positive, got " + std::to_string(grid.resolution_m));
  if (grid.size * grid.resolution_m < 2.0 * params_.robot_radius_m)
    throw Error("Inflation: the window (" + std::to_string(grid.size * grid.resolution_m) +
                " m wide) is narrower than the robot (robot_radius_m " + std::to_string(params_.robot_radius_m) + ")");
  const std::size_t n = grid.cellCount();
  if (classes.size() != n)
    throw Error("Inflation: classes has " + std::to_string(classes.size()) + " cells, the window " + std::to_string(n) +
                " (" + std::to_string(grid.size) + " x " + std::to_string(grid.size) + ")");

  const int s = grid.size;
  if (grid_.size != s) {  // the only time buffers are (re)sized
    clearance_m_.assign(n, kNoObstacle);
    free_.assign(n, 0);
    column_d_.assign(n, 0);
    env_site_.assign(s, 0);
    env_start_.assign(s, 0);
    row_d2_.assign(s, 0);
  }
  grid_ = grid;
  const double r_cells = params_.robot_radius_m / grid.resolution_m;
  blocked_d2_ = static_cast<std::int32_t>(std::floor(r_cells * r_cells + 1e-9));

  // Exact squared Euclidean distance transform (Meijster, Roerdink and Hesselink 2000), in whole cells.
  // Pass 1, per column: g = distance to the nearest obstacle in the same column, or at least `none` (2 s)
  // when the column has none; rows are walked in order so every inner loop runs along memory.
  const std::int32_t none = 2 * s;
  const std::uint8_t nontraversable = static_cast<std::uint8_t>(CellClass::NonTraversable);
  const std::uint8_t unknown =
      params_.unknown_is_obstacle ? static_cast<std::uint8_t>(CellClass::Unknown) : nontraversable;
  const auto* cls = reinterpret_cast<const std::uint8_t*>(classes.data());
  std::int32_t* g = column_d_.data();
  for (int x = 0; x < s; ++x) g[x] = (cls[x] == nontraversable || cls[x] == unknown) ? 0 : none;
  bool any_obstacle = false;
  for (std::size_t i = 0; i < n && !any_obstacle; ++i) any_obstacle = cls[i] == nontraversable || cls[i] == unknown;
  for (int y = 1; y < s; ++y) {
    const std::uint8_t* c = cls + static_cast<std::size_t>(y) * s;
    std::int32_t* row = g + static_cast<std::size_t>(y) * s;
    const std::int32_t* below = row - s;
    for (int x = 0; x < s; ++x) row[x] = (c[x] == nontraversable || c[x] == unknown) ? 0 : below[x] + 1;
  }
  for (int y = s - 2; y >= 0; --y) {
    std::int32_t* row = g + static_cast<std::size_t>(y) * s;
    const std::int32_t* above = row + s;
    for (int x = 0; x < s; ++x) row[x] = std::min(row[x], above[x] + 1);
  }
  // g <= 3 s, so g^2 + dx^2 < 10 s^2: no overflow below kMaxWindowCells.
  for (std::size_t i = 0; i < n; ++i) g[i] *= g[i];

  // Pass 2, per row: the lower envelope of the parabolas (x - u)^2 + g(u)^2; a cell's squared distance is
  // the envelope at its column. Without any obstacle every value is >= none^2 = 4 s^2 (real ones are < 2 s^2):
  // the clearance is then overwritten with kNoObstacle, so the last loop needs no branch and vectorises.
  const float res = static_cast<float>(grid.resolution_m);
  const std::uint8_t traversable = static_cast<std::uint8_t>(CellClass::Traversable);
  std::int32_t* site = env_site_.data();
  std::int32_t* start = env_start_.data();
  std::size_t free_count = 0;
  for (int y = 0; y < s; ++y) {
    const std::size_t base = static_cast<std::size_t>(y) * s;
    const std::int32_t* g2 = g + base;
    const auto f = [g2](std::int32_t x, std::int32_t u) { return (x - u) * (x - u) + g2[u]; };
    int q = 0;
    site[0] = 0;
    start[0] = 0;
    for (std::int32_t u = 1; u < s; ++u) {
      while (q >= 0 && f(start[q], site[q]) > f(start[q], u)) --q;
      if (q < 0) {
        q = 0;
        site[0] = u;
      } else {
        // First column from which parabola u lies below parabola site[q] (the numerator is >= 0 here).
        const std::int32_t i = site[q];
        // Double division is faster than int32's and floors exactly here: a non-integer quotient of integers
        // below 2^31 with a divisor below 2^15 is at least 2^-15 from an integer, far above double's rounding.
        const std::int32_t w =
            1 + static_cast<std::int32_t>(static_cast<double>(u * u - i * i + g2[u] - g2[i]) / (2 * (u - i)));
        if (w < s) {
          ++q;
          site[q] = u;
          start[q] = w;
        }
      }
    }
    std::int32_t* d2 = row_d2_.data();
    for (std::int32_t x = s - 1; x >= 0; --x) {
      d2[x] = f(x, site[q]);
      if (x == start[q]) --q;
    }
    // Separate from the envelope walk, so that this loop vectorises.
    const std::uint8_t* c = cls + base;
    float* clearance = clearance_m_.data() + base;
    std::uint8_t* free_row = free_.data() + base;
    std::size_t row_free = 0;
    std::int32_t x = 0;
#if defined(__SSE2__)
    // std::sqrt keeps errno, so GCC does not vectorise it; the SSE square root rounds the same way (IEEE).
    const __m128 res4 = _mm_set1_ps(res);
    for (; x + 4 <= s; x += 4) {
      const __m128 v = _mm_cvtepi32_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(d2 + x)));
      _mm_storeu_ps(clearance + x, _mm_mul_ps(_mm_sqrt_ps(v), res4));
    }
#endif
    for (; x < s; ++x) clearance[x] = std::sqrt(static_cast<float>(d2[x])) * res;
    const std::int32_t blocked = blocked_d2_;
    for (x = 0; x < s; ++x) {
      const std::uint8_t is_free = (c[x] == traversable) & (d2[x] > blocked);
      free_row[x] = is_free;
      row_free += is_free;
    }
    free_count += row_free;
  }
  if (!any_obstacle) std::fill(clearance_m_.begin(), clearance_m_.end(), kNoObstacle);
  free_count_ = free_count;
}

std::size_t Inflation::memoryBytes() const {
  return sizeof(*this) + clearance_m_.capacity() * sizeof(float) + free_.capacity() * sizeof(std::uint8_t) +
         (column_d_.capacity() + env_site_.capacity() + env_start_.capacity() + row_d2_.capacity()) *
             sizeof(std::int32_t);
}

}  // namespace hitmap::map
