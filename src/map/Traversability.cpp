#include "hitmap/map/Traversability.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>

#include "hitmap/common/Error.h"

namespace hitmap::map {

namespace {

constexpr int kMaxRadiusCells = 10;
constexpr int kMaxWindowCells = 1 << 14;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// atan(t) for t >= 0 to within 1e-5 rad (Abramowitz & Stegun 4.4.49 on [0, 1], reflected above 1). libm's
// atanf was a third of the whole update.
inline double atanUnit(double x) {
  const double x2 = x * x;
  return x * (0.9998660 + x2 * (-0.3302995 + x2 * (0.1801410 + x2 * (-0.0851330 + x2 * 0.0208351))));
}
inline double atanNonNegative(double t) { return t <= 1.0 ? atanUnit(t) : 0.5 * M_PI - atanUnit(1.0 / t); }

// Sums over a cell's window of 1, u, v, u^2, v^2, uv, z, uz, vz, (u, v) the offset from the centre in cells.
struct Moments {
  double n = 0, su = 0, sv = 0, suu = 0, svv = 0, suv = 0, sz = 0, suz = 0, svz = 0;
};

struct CellFeatures {
  bool sparse = false;  // too few valid cells, or collinear ones: the surface cannot be judged
  double slope = 0, rough = 0, step = 0, score = 0;
};

[[noreturn]] void refuse(const std::string& what) { throw Error("Traversability: " + what); }

void requireFinite(const char* name, double v, bool positive) {
  if (!std::isfinite(v) || (positive ? v <= 0.0 : v < 0.0))
    refuse(std::string(name) + (positive ? " must be finite and > 0" : " must be finite and >= 0") + ", got " +
           formatNumber(v));
}

}  // namespace

Traversability::Traversability(const Params& p) : params_(p) {
  if (p.window_radius_cells < 1 || p.window_radius_cells > kMaxRadiusCells)
    refuse("window_radius_cells must be in [1, " + std::to_string(kMaxRadiusCells) + "], got " +
           std::to_string(p.window_radius_cells));
  const int window = (2 * p.window_radius_cells + 1) * (2 * p.window_radius_cells + 1);
  // Three cells fix a plane; more than the window holds can never be met.
  if (p.min_valid < 3 || p.min_valid > window)
    refuse("min_valid must be in [3, " + std::to_string(window) + "] (a plane needs 3 cells, the window holds " +
           std::to_string(window) + "), got " + std::to_string(p.min_valid));
  requireFinite("slope_weight", p.slope_weight, false);
  requireFinite("roughness_weight", p.roughness_weight, false);
  if (p.slope_weight + p.roughness_weight <= 0.0)
    refuse("slope_weight + roughness_weight must be > 0 (the score would be constant), got " +
           formatNumber(p.slope_weight) + " + " + formatNumber(p.roughness_weight));
  requireFinite("slope_crit_rad", p.slope_crit_rad, true);
  if (p.slope_crit_rad > M_PI / 2) refuse("slope_crit_rad must be <= pi/2, got " + formatNumber(p.slope_crit_rad));
  requireFinite("roughness_crit_m", p.roughness_crit_m, true);
  if (!std::isfinite(p.score_threshold) || p.score_threshold > p.slope_weight + p.roughness_weight)
    refuse("score_threshold must be finite and <= slope_weight + roughness_weight (the best score, " +
           formatNumber(p.slope_weight + p.roughness_weight) + "), got " + formatNumber(p.score_threshold));
  requireFinite("step_max_m", p.step_max_m, true);
  if (std::isnan(p.fit_exclude_above_m) || p.fit_exclude_above_m < 0.0)
    refuse("fit_exclude_above_m must be >= 0 (0: automatic, infinity: plain fit only), got " +
           formatNumber(p.fit_exclude_above_m));
  if (std::isnan(p.max_variance_m2) || p.max_variance_m2 <= 0.0)
    refuse("max_variance_m2 must be > 0 (infinity: no gate), got " + formatNumber(p.max_variance_m2));
}

void Traversability::resize(std::size_t cells, int size) {
  slope_rad_.resize(cells);
  roughness_m_.resize(cells);
  step_m_.resize(cells);
  score_.resize(cells);
  classes_.resize(cells);
  valid_.resize(cells);
  row_sums_.resize(5 * static_cast<std::size_t>(size) * (2 * params_.window_radius_cells + 2));
  col_sums_.resize(9 * static_cast<std::size_t>(size));
  padded_.resize(static_cast<std::size_t>(size + 2) * (size + 2));
  row_max_.resize(cells);
  window_max_.resize(cells);
}

void Traversability::update(const WindowGrid& grid, const std::vector<float>& heights_m,
                            const std::vector<float>& variances_m2) {
  update(grid, heights_m, variances_m2, {});
}

void Traversability::update(const WindowGrid& grid, const std::vector<float>& heights_m,
                            const std::vector<float>& variances_m2, const std::vector<std::uint8_t>& vertical) {
  if (grid.size <= 0 || grid.size > kMaxWindowCells)
    refuse("window size must be in [1, " + std::to_string(kMaxWindowCells) + "] cells, got " +
           std::to_string(grid.size));
  if (!std::isfinite(grid.resolution_m) || grid.resolution_m <= 0.0)
    refuse("window resolution_m must be finite and positive, got " + formatNumber(grid.resolution_m));
  const std::size_t cells = grid.cellCount();
  if (heights_m.size() != cells)
    refuse("heights has " + std::to_string(heights_m.size()) + " cells, the window " + std::to_string(cells));
  if (!vertical.empty() && vertical.size() != cells)
    refuse("vertical has " + std::to_string(vertical.size()) + " cells, the window " + std::to_string(cells) +
           " (or give none)");
  if (!variances_m2.empty() && variances_m2.size() != cells)
    refuse("variances has " + std::to_string(variances_m2.size()) + " cells, the window " +
           std::to_string(cells) + " (or give none)");
  grid_ = grid;
  resize(cells, grid.size);
  counts_ = Counts();

  const int n_side = grid.size;
  const int k = params_.window_radius_cells;
  const double max_var = params_.max_variance_m2;
  const bool gate = !variances_m2.empty();
  // Validity, and the heights with a one-cell NaN border (NaN where not valid), read by every pass below.
  const std::ptrdiff_t stride = n_side + 2;
  std::fill(padded_.begin(), padded_.end(), kNaN);
  for (int iy = 0; iy < n_side; ++iy)
    for (int ix = 0; ix < n_side; ++ix) {
      const std::size_t i = grid.index(ix, iy);
      const float h = heights_m[i];
      bool ok = std::isfinite(h);
      if (ok && gate) {
        const float v = variances_m2[i];
        ok = std::isfinite(v) && v >= 0.0f && v <= max_var;
      }
      valid_[i] = ok ? 1 : 0;
      if (ok) padded_[static_cast<std::size_t>(iy + 1) * stride + ix + 1] = h;
    }

  // Row pass, on demand: sums over x in [ix - k, ix + k] (clipped) of (1, x, x^2, z, x z) over the valid cells
  // of row r, with x the absolute column index; running sums keep it O(1) per cell whatever k. Kept in a ring
  // of 2k + 2 rows, all that the column pass holds at once.
  const int ring = 2 * k + 2;
  auto rowSums = [&](int r) { return &row_sums_[5 * static_cast<std::size_t>(r % ring) * n_side]; };
  auto computeRow = [&](int r) {
    const unsigned char* m = &valid_[static_cast<std::size_t>(r) * n_side];
    const float* z = &padded_[static_cast<std::size_t>(r + 1) * stride + 1];
    double c = 0, sx = 0, sxx = 0, sz = 0, sxz = 0;
    auto add = [&](int j, double sign) {
      if (!m[j]) return;
      const double x = j, zj = z[j];
      c += sign;
      sx += sign * x;
      sxx += sign * x * x;
      sz += sign * zj;
      sxz += sign * x * zj;
    };
    for (int j = 0; j < std::min(k, n_side); ++j) add(j, 1.0);
    double* out = rowSums(r);
    for (int ix = 0; ix < n_side; ++ix) {
      if (ix + k < n_side) add(ix + k, 1.0);
      if (ix - k - 1 >= 0) add(ix - k - 1, -1.0);
      out[5 * ix + 0] = c;
      out[5 * ix + 1] = sx;
      out[5 * ix + 2] = sxx;
      out[5 * ix + 3] = sz;
      out[5 * ix + 4] = sxz;
    }
  };

  // Column pass: running sums over rows [iy - k, iy + k] of the nine moments
  // (n, Sx, Sy, Sxx, Syy, Sxy, Sz, Sxz, Syz), then the plane fit per cell.
  std::fill(col_sums_.begin(), col_sums_.end(), 0.0);
  auto addRow = [&](int r, double sign) {
    if (sign > 0.0) computeRow(r);  // a row leaves the window 2k + 1 rows after it entered: still in the ring
    const double* rs = rowSums(r);
    const double y = r, yy = y * y;
    double* cs = col_sums_.data();
    for (int ix = 0; ix < n_side; ++ix, rs += 5, cs += 9) {
      const double c = sign * rs[0], sx = sign * rs[1], sz = sign * rs[3];
      cs[0] += c;
      cs[1] += sx;
      cs[2] += y * c;
      cs[3] += sign * rs[2];
      cs[4] += yy * c;
      cs[5] += y * sx;
      cs[6] += sz;
      cs[7] += sign * rs[4];
      cs[8] += y * sz;
    }
  };
  for (int r = 0; r < std::min(k, n_side); ++r) addRow(r, 1.0);

  const double res = grid.resolution_m;
  const double inv_res = 1.0 / res;
  const double min_valid = params_.min_valid;
  const double w_s = params_.slope_weight, w_r = params_.roughness_weight;
  const double inv_slope_crit = 1.0 / params_.slope_crit_rad, inv_rough_crit = 1.0 / params_.roughness_crit_m;
  const double threshold = params_.score_threshold, step_max = params_.step_max_m;
  const double exclude_above = params_.fit_exclude_above_m > 0.0
                                    ? params_.fit_exclude_above_m
                                    : std::max(params_.step_max_m, 0.5 * grid.resolution_m);

  // Plane fit, roughness, step and score of one cell from its window's moments about the centre (in whole
  // cells; n times the centred covariances give an exact integer determinant, 0 iff the cells are collinear).
  auto judge = [&](const Moments& m, const float* up, std::ptrdiff_t row_stride) {
    CellFeatures f;
    const double n = m.n;
    const double cuu = n * m.suu - m.su * m.su, cvv = n * m.svv - m.sv * m.sv, cuv = n * m.suv - m.su * m.sv;
    const double det = cuu * cvv - cuv * cuv;
    if (n < min_valid || det < 0.5) {
      f.sparse = true;
      return f;
    }
    const double cuz = n * m.suz - m.su * m.sz, cvz = n * m.svz - m.sv * m.sz;
    const double inv_det = 1.0 / det;
    const double a = (cvv * cuz - cuv * cvz) * inv_det;  // height change per cell along x
    const double b = (cuu * cvz - cuv * cuz) * inv_det;  // ... along y
    f.slope = atanNonNegative(std::sqrt(a * a + b * b) * inv_res);
    const double hc = *up;
    // The fitted plane at the centre: the window mean where the valid cells are symmetric about it.
    f.rough = std::abs(hc - (m.sz - a * m.su - b * m.sv) / n);
    // Neighbours from the NaN-padded copy: unknown and outside cells compare false, no branches.
    double step = 0.0;
    for (int dy = -1; dy <= 1; ++dy) {
      const float* r = up + dy * row_stride;
      for (int dx = -1; dx <= 1; ++dx) {
        const double d = std::abs(r[dx] - hc - (a * dx + b * dy));
        step = d > step ? d : step;  // the centre adds 0
      }
    }
    f.step = step;
    f.score = w_s * (1.0 - f.slope * inv_slope_crit) + w_r * (1.0 - f.rough * inv_rough_crit);
    return f;
  };

  // The highest valid height in each cell's window (-inf: none), in two separable passes, so that only cells
  // with something tall nearby pay for the second fit below.
  const bool robust = exclude_above < std::numeric_limits<double>::infinity();
  if (robust) {
    constexpr float kLow = -std::numeric_limits<float>::infinity();
    for (int iy = 0; iy < n_side; ++iy) {
      const float* z = &padded_[static_cast<std::size_t>(iy + 1) * stride + 1];
      float* out = &row_max_[static_cast<std::size_t>(iy) * n_side];
      for (int ix = 0; ix < n_side; ++ix) {
        float m = kLow;
        for (int x = std::max(0, ix - k); x <= std::min(n_side - 1, ix + k); ++x) m = z[x] > m ? z[x] : m;  // NaN: skipped
        out[ix] = m;
      }
    }
    for (int iy = 0; iy < n_side; ++iy) {
      float* out = &window_max_[static_cast<std::size_t>(iy) * n_side];
      for (int ix = 0; ix < n_side; ++ix) out[ix] = kLow;
      for (int y = std::max(0, iy - k); y <= std::min(n_side - 1, iy + k); ++y) {
        const float* in = &row_max_[static_cast<std::size_t>(y) * n_side];
        for (int ix = 0; ix < n_side; ++ix) out[ix] = in[ix] > out[ix] ? in[ix] : out[ix];
      }
    }
  }

  for (int iy = 0; iy < n_side; ++iy) {
    if (iy + k < n_side) addRow(iy + k, 1.0);
    if (iy - k - 1 >= 0) addRow(iy - k - 1, -1.0);
    const double cy = iy;
    const std::size_t row = static_cast<std::size_t>(iy) * n_side;
    for (int ix = 0; ix < n_side; ++ix) {
      const std::size_t i = row + ix;
      if (!valid_[i]) {
        slope_rad_[i] = roughness_m_[i] = step_m_[i] = score_[i] = kNaN;
        classes_[i] = CellClass::Unknown;
        ++counts_.unknown;
        continue;
      }
      const double* s = &col_sums_[9 * static_cast<std::size_t>(ix)];
      const double n = s[0];
      // Moments about the centre cell in whole cells: the mask ones are exact integers in double.
      const double cx = ix;
      const double su = s[1] - n * cx, sv = s[2] - n * cy;
      const double suu = s[3] - 2.0 * cx * s[1] + n * cx * cx;
      const double svv = s[4] - 2.0 * cy * s[2] + n * cy * cy;
      const double suv = s[5] - cx * s[2] - cy * s[1] + n * cx * cy;
      const double sz = s[6];
      const double suz = s[7] - cx * sz, svz = s[8] - cy * sz;
      // n times the centred covariances; det is an exact integer, 0 iff the valid cells are collinear.
      const float* up = &padded_[static_cast<std::size_t>(iy + 1) * stride + ix + 1];
      const double hc = *up;
      CellFeatures f = judge({n, su, sv, suu, svv, suv, sz, suz, svz}, up, stride);
      if (f.sparse) {
        slope_rad_[i] = roughness_m_[i] = step_m_[i] = score_[i] = kNaN;
        classes_[i] = CellClass::Unknown;
        ++counts_.unknown;
        ++counts_.sparse;
        continue;
      }
      // Something tall stands in the cell's window (a wall, a box): judge the cell's own surface with the
      // cells far above it left out. Left-out cells are obstacles the step test catches at their foot, and
      // inflation keeps the robot off them. Without this, the floor beside a wall is charged the wall's
      // slope (refused far from it), and a low wall seen face-on - fused as a short ramp, the face's points
      // averaged below its top - has its step absorbed by the plane the wall itself tilts (passed).
      if (robust && window_max_[i] > hc + exclude_above) {
        Moments m;
        bool excluded = false;
        for (int dy = -k; dy <= k; ++dy) {
          if (iy + dy < 0 || iy + dy >= n_side) continue;
          const float* r = up + dy * stride;
          for (int dx = -k; dx <= k; ++dx) {
            if (ix + dx < 0 || ix + dx >= n_side) continue;
            const double z = r[dx];
            if (!(z == z)) continue;  // NaN: not valid
            if (z > hc + exclude_above) {
              excluded = true;
              continue;
            }
            m.n += 1.0;
            m.su += dx;
            m.sv += dy;
            m.suu += dx * dx;
            m.svv += dy * dy;
            m.suv += dx * dy;
            m.sz += z;
            m.suz += dx * z;
            m.svz += dy * z;
          }
        }
        if (excluded) {
          const CellFeatures refit = judge(m, up, stride);
          if (!refit.sparse) {
            f = refit;
            ++counts_.refit;
          }
        }
      }
      slope_rad_[i] = static_cast<float>(f.slope);
      roughness_m_[i] = static_cast<float>(f.rough);
      step_m_[i] = static_cast<float>(f.step);
      score_[i] = static_cast<float>(f.score);
      if (!vertical.empty() && vertical[i]) {
        classes_[i] = CellClass::NonTraversable;
        ++counts_.non_traversable;
        ++counts_.vertical;
      } else if (f.score >= threshold && f.step <= step_max) {
        classes_[i] = CellClass::Traversable;
        ++counts_.traversable;
      } else {
        classes_[i] = CellClass::NonTraversable;
        ++counts_.non_traversable;
        if (f.score >= threshold) ++counts_.step_refused;
      }
    }
  }
}

std::size_t Traversability::memoryBytes() const {
  const std::size_t floats =
      slope_rad_.capacity() + roughness_m_.capacity() + step_m_.capacity() + score_.capacity() + padded_.capacity();
  const std::size_t doubles = row_sums_.capacity() + col_sums_.capacity();
  return sizeof(*this) + floats * sizeof(float) + doubles * sizeof(double) + classes_.capacity() * sizeof(CellClass) +
         valid_.capacity() + (row_max_.capacity() + window_max_.capacity()) * sizeof(float);
}

}  // namespace hitmap::map
