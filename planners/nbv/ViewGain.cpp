#include "hitmap/planners/nbv/ViewGain.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hitmap/common/Error.h"

namespace hitmap::planners {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Unknown area (m^2) along one ray of angular width dtheta.
double rayGain(const map::OccupancyGrid& m, const Vec2& p, double theta, double dtheta, const ViewGainParams& vp) {
  const map::WindowGrid& g = m.grid;
  const double c = std::cos(theta), s = std::sin(theta);
  const double inv = 1.0 / g.resolution_m;
  double area = 0.0;
  for (double r = vp.min_range_m + 0.5 * vp.step_m; r < vp.range_m; r += vp.step_m) {
    const double fx = std::floor((p.x() + r * c - g.origin_O.x()) * inv);
    const double fy = std::floor((p.y() + r * s - g.origin_O.y()) * inv);
    bool unknown = true;
    if (fx >= 0.0 && fy >= 0.0 && fx < g.size && fy < g.size) {
      const map::CellClass k = m.classes[g.index(static_cast<int>(fx), static_cast<int>(fy))];
      if (k == map::CellClass::NonTraversable) break;
      unknown = k == map::CellClass::Unknown;
    }
    if (unknown) area += r * vp.step_m * dtheta;
  }
  return area;
}

}  // namespace

void checkViewGainParams(const ViewGainParams& p, const char* who) {
  auto bad = [who](const char* what) { throw Error(std::string(who) + ": " + what); };
  if (!std::isfinite(p.range_m) || p.range_m <= 0.0) bad("range_m must be finite and > 0");
  if (!std::isfinite(p.min_range_m) || p.min_range_m < 0.0 || p.min_range_m >= p.range_m)
    bad("min_range_m must be finite, >= 0 and < range_m");
  if (!std::isfinite(p.hfov_rad) || p.hfov_rad <= 0.0 || p.hfov_rad > 2.0 * kPi) bad("hfov must be in (0, 360] deg");
  if (!std::isfinite(p.ray_step_rad) || p.ray_step_rad <= 0.0 || p.ray_step_rad > 0.5) bad("ray_step must be in (0, 0.5] rad");
  if (!std::isfinite(p.step_m) || p.step_m <= 0.0) bad("step_m must be finite and > 0");
}

double viewGain(const map::OccupancyGrid& m, const Vec2& p, double yaw, const ViewGainParams& vp) {
  const int rays = std::max(1, static_cast<int>(std::ceil(vp.hfov_rad / vp.ray_step_rad)));
  const double dtheta = vp.hfov_rad / rays;
  double area = 0.0;
  for (int k = 0; k < rays; ++k) area += rayGain(m, p, yaw - 0.5 * vp.hfov_rad + (k + 0.5) * dtheta, dtheta, vp);
  return area / (m.grid.resolution_m * m.grid.resolution_m);
}

void azimuthGains(const map::OccupancyGrid& m, const Vec2& p, int bins, const ViewGainParams& vp,
                  std::vector<double>& out) {
  if (bins < 1) throw Error("azimuthGains: bins must be >= 1");
  out.assign(static_cast<std::size_t>(bins), 0.0);
  const double width = 2.0 * kPi / bins;
  const int per = std::max(1, static_cast<int>(std::ceil(width / vp.ray_step_rad)));
  const double dtheta = width / per;
  const double cell_area = m.grid.resolution_m * m.grid.resolution_m;
  for (int b = 0; b < bins; ++b) {
    double area = 0.0;
    for (int k = 0; k < per; ++k) area += rayGain(m, p, b * width + (k + 0.5) * dtheta, dtheta, vp);
    out[static_cast<std::size_t>(b)] = area / cell_area;
  }
}

BestYaw bestYawWindow(const std::vector<double>& g, int window) {
  BestYaw best;
  const int n = static_cast<int>(g.size());
  if (n == 0) return best;
  window = std::max(1, std::min(window, n));
  double sum = 0.0;
  for (int k = 0; k < window; ++k) sum += g[static_cast<std::size_t>(k)];
  int best_start = 0;
  best.gain = sum;
  for (int s = 1; s < n; ++s) {
    sum += g[static_cast<std::size_t>((s + window - 1) % n)] - g[static_cast<std::size_t>(s - 1)];
    if (sum > best.gain + 1e-9) {
      best.gain = sum;
      best_start = s;
    }
  }
  const double width = 2.0 * kPi / n;
  best.yaw_rad = std::remainder((best_start + 0.5 * window) * width, 2.0 * kPi);
  return best;
}

}  // namespace hitmap::planners
