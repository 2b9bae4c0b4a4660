#include "hitmap/world/HeightFieldBuilder.h"

#include <algorithm>
#include <deque>
#include <cmath>
#include <cstdint>
#include <limits>

#include "hitmap/common/Error.h"

namespace hitmap::world {

namespace {

struct Sample {
  std::uint32_t cell;
  double z;
  bool operator<(const Sample& other) const { return cell != other.cell ? cell < other.cell : z < other.z; }
};

std::string number(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

// Cells needed from `origin` so that the inclusive max `point_max` and the exclusive max `box_max` are inside.
int cellsNeeded(double origin, double point_max, double box_max, double res) {
  double n = 1.0;
  if (point_max >= origin) n = std::max(n, std::floor((point_max - origin) / res) + 1.0);
  // A box edge that lands on a cell edge up to rounding must not add an empty cell.
  if (box_max > origin) n = std::max(n, std::ceil((box_max - origin) / res - 1e-9));
  if (n > std::numeric_limits<int>::max()) return std::numeric_limits<int>::max();
  return static_cast<int>(n);
}

// 64 Mi samples (1 GiB): far above any real map, it stops a pathological box list from exhausting memory.
constexpr double kMaxSamples = 64.0 * 1024 * 1024;

// Sliding minimum over a line of values with a window of +-r (NaN = no data, ignored).
void slidingMin(std::vector<float>& line, int r) {
  const std::vector<float> in = line;
  const int n = static_cast<int>(in.size());
  std::deque<int> window;  // indices of increasing values
  int next = 0;
  for (int i = 0; i < n; ++i) {
    for (; next < n && next <= i + r; ++next) {
      if (std::isnan(in[next])) continue;
      while (!window.empty() && in[window.back()] >= in[next]) window.pop_back();
      window.push_back(next);
    }
    while (!window.empty() && window.front() < i - r) window.pop_front();
    line[i] = window.empty() ? std::numeric_limits<float>::quiet_NaN() : in[window.front()];
  }
}

}  // namespace

std::size_t HeightFieldBuilder::voidOverheadOnlyCells(World& world) const {
  // The lowest ground within the window around every cell (separable min filter, rows then columns).
  const int r = std::max(1, static_cast<int>(std::lround(params_.overhead_window_m / params_.resolution_m)));
  const int sx = world.sizeX(), sy = world.sizeY();
  std::vector<float> low(static_cast<std::size_t>(sx) * sy), line;
  for (int iy = 0; iy < sy; ++iy) {
    line.resize(sx);
    for (int ix = 0; ix < sx; ++ix) line[ix] = world.ground(ix, iy);
    slidingMin(line, r);
    std::copy(line.begin(), line.end(), low.begin() + static_cast<std::ptrdiff_t>(world.index(0, iy)));
  }
  for (int ix = 0; ix < sx; ++ix) {
    line.resize(sy);
    for (int iy = 0; iy < sy; ++iy) line[iy] = low[world.index(ix, iy)];
    slidingMin(line, r);
    for (int iy = 0; iy < sy; ++iy) low[world.index(ix, iy)] = line[iy];
  }
  std::size_t voided = 0;
  for (int iy = 0; iy < sy; ++iy)
    for (int ix = 0; ix < sx; ++ix)
      if (!world.isVoid(ix, iy) && world.ground(ix, iy) > low[world.index(ix, iy)] + params_.ceiling_m) {
        world.setVoid(ix, iy);
        ++voided;
      }
  return voided;
}

HeightFieldBuilder::Params HeightFieldBuilder::paramsFromOptions(const Options& options, const std::string& path,
                                                                 int default_min_points) {
  Params p;
  p.resolution_m = options.getDouble("resolution", p.resolution_m);
  p.ceiling_m = options.getDouble("ceiling", p.ceiling_m);
  p.min_points = options.getInt("min_points", default_min_points);
  p.ground_band_m = options.getDouble("ground_band", p.ground_band_m);
  p.fill_holes = options.getInt("fill_holes", p.fill_holes);
  p.overhead_window_m = options.getDouble("overhead_window", p.overhead_window_m);
  p.max_cells = options.getDouble("max_cells", p.max_cells);
  if (!(p.max_cells >= 1.0) || !std::isfinite(p.max_cells))
    throw Error(fileError(path, "option 'max_cells' must be a number of cells >= 1, got " + number(p.max_cells)));
  if (!(p.overhead_window_m >= 0.0))
    throw Error(fileError(path, "option 'overhead_window' must be >= 0 metres (0 = off), got " +
                                    number(p.overhead_window_m)));
  if (!(p.resolution_m > 0.0))
    throw Error(fileError(path, "option 'resolution' must be a positive number of metres, got " + number(p.resolution_m)));
  if (!(p.ceiling_m > 0.0))
    throw Error(fileError(path, "option 'ceiling' must be a positive number of metres, got " + number(p.ceiling_m)));
  if (p.min_points < 1)
    throw Error(fileError(path, "option 'min_points' must be at least 1, got " + std::to_string(p.min_points)));
  if (!(p.ground_band_m >= 0.0))
    throw Error(fileError(path, "option 'ground_band' must be >= 0 metres, got " + number(p.ground_band_m)));
  if (p.fill_holes < 0 || p.fill_holes > 8)
    throw Error(fileError(path, "option 'fill_holes' must be 0 (off) to 8 neighbours, got " +
                                    std::to_string(p.fill_holes)));
  return p;
}

HeightFieldBuilder::HeightFieldBuilder(const Params& params) : params_(params) {
  if (!(params_.resolution_m > 0.0) || !std::isfinite(params_.resolution_m))
    throw Error("HeightFieldBuilder: resolution must be a positive number of metres");
  if (!(params_.ceiling_m > 0.0) || params_.min_points < 1 || !(params_.ground_band_m >= 0.0) ||
      params_.fill_holes < 0 || params_.fill_holes > 8 || !(params_.max_cells >= 1.0))
    throw Error("HeightFieldBuilder: parameters out of range (ceiling > 0, min_points >= 1, ground_band >= 0, "
                "fill_holes 0..8, max_cells >= 1)");
}

bool HeightFieldBuilder::addPoint(double x, double y, double z) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return false;
  points_.emplace_back(x, y, z);
  return true;
}

void HeightFieldBuilder::addBox(const Vec3& min_corner, const Vec3& max_corner, double step_m) {
  if (!min_corner.allFinite() || !max_corner.allFinite() || !(step_m > 0.0) || !std::isfinite(step_m))
    throw Error("HeightFieldBuilder: box corners must be finite and its step positive");
  if (!(max_corner.array() > min_corner.array()).all())
    throw Error("HeightFieldBuilder: box max corner must lie above its min corner on every axis");
  boxes_.push_back({min_corner, max_corner, step_m});
}

World HeightFieldBuilder::build(const std::string& name, const std::string& source) {
  stats_ = Stats();
  if (empty()) throw Error(fileError(source, "no points to build a world from"));
  const double res = params_.resolution_m;

  const double inf = std::numeric_limits<double>::infinity();
  double min_x = inf, min_y = inf, pmax_x = -inf, pmax_y = -inf, bmax_x = -inf, bmax_y = -inf;
  for (const Vec3& p : points_) {
    min_x = std::min(min_x, p.x());
    min_y = std::min(min_y, p.y());
    pmax_x = std::max(pmax_x, p.x());
    pmax_y = std::max(pmax_y, p.y());
  }
  for (const Box& b : boxes_) {
    min_x = std::min(min_x, b.min.x());
    min_y = std::min(min_y, b.min.y());
    bmax_x = std::max(bmax_x, b.max.x());
    bmax_y = std::max(bmax_y, b.max.y());
  }
  const int size_x = cellsNeeded(min_x, pmax_x, bmax_x, res);
  const int size_y = cellsNeeded(min_y, pmax_y, bmax_y, res);
  if (static_cast<double>(size_x) * size_y > params_.max_cells)
    throw Error(fileError(source, "the data spans " + number(size_x * res) + " x " + number(size_y * res) + " m: " +
                                      number(static_cast<double>(size_x) * size_y) + " cells of " + number(res) +
                                      " m, more than max_cells (" + number(params_.max_cells) +
                                      "); a stray point far from the rest? Use a coarser resolution or ?max_cells=N"));
  // The constructor refuses grids that are too large before anything big is allocated here.
  World world(name, source, min_x, min_y, size_x, size_y, res);

  auto clampIndex = [](double f, int size) { return static_cast<int>(std::clamp(f, 0.0, size - 1.0)); };

  std::vector<Sample> samples;
  samples.reserve(points_.size() + boxes_.size());
  for (const Vec3& p : points_) {
    const int ix = clampIndex(std::floor((p.x() - min_x) / res), size_x);
    const int iy = clampIndex(std::floor((p.y() - min_y) / res), size_y);
    samples.push_back({static_cast<std::uint32_t>(world.index(ix, iy)), p.z()});
  }
  std::vector<std::uint32_t> cells;
  std::vector<double> zs;
  for (const Box& b : boxes_) {
    // Lattice counts: sample k sits at min + (k + 0.5) * step, strictly inside [min, max).
    const auto count = [&](int axis) {
      return std::max(1.0, std::ceil((b.max[axis] - b.min[axis]) / b.step - 0.5));
    };
    const double nx = count(0), ny = count(1), nz = count(2);
    // Cells whose centre lies in the footprint [min, max).
    const int ix0 = std::max(0, static_cast<int>(std::ceil((b.min.x() - min_x) / res - 0.5)));
    const int ix1 = std::min(size_x - 1, static_cast<int>(std::ceil((b.max.x() - min_x) / res - 0.5)) - 1);
    const int iy0 = std::max(0, static_cast<int>(std::ceil((b.min.y() - min_y) / res - 0.5)));
    const int iy1 = std::min(size_y - 1, static_cast<int>(std::ceil((b.max.y() - min_y) / res - 0.5)) - 1);
    const double footprint = std::max(0, ix1 - ix0 + 1) * static_cast<double>(std::max(0, iy1 - iy0 + 1));
    if (static_cast<double>(samples.size()) + (nx * ny + footprint) * nz > kMaxSamples)
      throw Error(fileError(source, "too many samples (a box of " + number(b.step) +
                                        " m voxels covers too much); use a coarser resolution"));
    cells.clear();
    // Cells holding the lattice samples (the finest voxels' centres).
    for (int kx = 0; kx < nx; ++kx) {
      const int ix = clampIndex(std::floor((b.min.x() + (kx + 0.5) * b.step - min_x) / res), size_x);
      for (int ky = 0; ky < ny; ++ky) {
        const int iy = clampIndex(std::floor((b.min.y() + (ky + 0.5) * b.step - min_y) / res), size_y);
        cells.push_back(static_cast<std::uint32_t>(world.index(ix, iy)));
      }
    }
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) cells.push_back(static_cast<std::uint32_t>(world.index(ix, iy)));
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());

    zs.clear();
    for (int kz = 0; kz < nz; ++kz) zs.push_back(b.min.z() + (kz + 0.5) * b.step);
    for (std::uint32_t c : cells)
      for (double z : zs) samples.push_back({c, z});
  }
  std::sort(samples.begin(), samples.end());
  stats_.samples = samples.size();

  // Every cell starts void; cells with data are painted below.
  for (int iy = 0; iy < size_y; ++iy)
    for (int ix = 0; ix < size_x; ++ix) world.setVoid(ix, iy);

  const std::size_t min_points = static_cast<std::size_t>(params_.min_points);
  for (std::size_t begin = 0; begin < samples.size();) {
    std::size_t end = begin;
    while (end < samples.size() && samples[end].cell == samples[begin].cell) ++end;
    ++stats_.cells_with_data;

    // Lowest sample whose band [z, z + band] holds min_points samples (two pointers over sorted z).
    std::size_t ground_i = end;
    for (std::size_t i = begin, j = begin; i < end; ++i) {
      j = std::max(j, i);
      while (j < end && samples[j].z <= samples[i].z + params_.ground_band_m) ++j;
      if (j - i >= min_points) {
        ground_i = i;
        break;
      }
    }
    if (ground_i < end) {
      // The surface is the top of its band: a robot stands on a thick (voxelised) or noisy floor, not in it.
      std::size_t band_end = ground_i;
      while (band_end + 1 < end && samples[band_end + 1].z <= samples[ground_i].z + params_.ground_band_m) ++band_end;
      const double ground = samples[band_end].z;
      const double cut = ground + params_.ceiling_m;
      std::size_t top_i = band_end;
      while (top_i + 1 < end && samples[top_i + 1].z < cut) ++top_i;
      const std::size_t ix = samples[begin].cell % static_cast<std::uint32_t>(size_x);
      const std::size_t iy = samples[begin].cell / static_cast<std::uint32_t>(size_x);
      world.setCell(static_cast<int>(ix), static_cast<int>(iy), static_cast<float>(ground),
                    static_cast<float>(samples[top_i].z));
      stats_.samples_below_ground += ground_i - begin;
      stats_.samples_above_ceiling += end - top_i - 1;
    } else {
      stats_.samples_below_ground += end - begin;  // all sparse: the cell stays void
    }
    begin = end;
  }

  if (params_.overhead_window_m > 0.0) stats_.cells_overhead = voidOverheadOnlyCells(world);

  if (params_.fill_holes > 0) {
    struct Fill {
      int ix, iy;
      float ground, top;
    };
    std::vector<Fill> fills;
    for (int iy = 0; iy < size_y; ++iy) {
      for (int ix = 0; ix < size_x; ++ix) {
        if (!world.isVoid(ix, iy)) continue;
        int known = 0;
        float ground = std::numeric_limits<float>::infinity();
        float top = -std::numeric_limits<float>::infinity();
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if ((dx == 0 && dy == 0) || !world.isInside(ix + dx, iy + dy) || world.isVoid(ix + dx, iy + dy)) continue;
            ++known;
            ground = std::min(ground, world.ground(ix + dx, iy + dy));
            top = std::max(top, world.top(ix + dx, iy + dy));
          }
        }
        if (known >= params_.fill_holes) fills.push_back({ix, iy, ground, top});
      }
    }
    for (const Fill& f : fills) world.setCell(f.ix, f.iy, f.ground, f.top);
    stats_.cells_filled = fills.size();
  }
  stats_.cells_void = world.voidCellCount();
  return world;
}

}  // namespace hitmap::world
