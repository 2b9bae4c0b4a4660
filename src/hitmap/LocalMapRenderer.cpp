#include "hitmap/hitmap/LocalMapRenderer.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "hitmap/io/TopDownCanvas.h"

namespace hitmap {

namespace {

const cv::Scalar kUnknown(190, 190, 190);

// Paints every window cell with colourOf(window index), marks the robot and writes the PNG.
void paintLayer(const LocalMapper& mapper, const Pose2& T_O_B, const std::string& title,
                const std::function<cv::Scalar(std::size_t)>& colourOf, const std::string& path,
                const std::function<void(io::TopDownCanvas&)>& overlay = {}) {
  const map::WindowGrid g = mapper.elevation().grid();
  const double side = g.size * g.resolution_m;
  const Bounds2 area{g.origin_O.x(), g.origin_O.x() + side, g.origin_O.y(), g.origin_O.y() + side};
  io::TopDownCanvas canvas(area, 600.0 / side);
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      const double x0 = g.origin_O.x() + ix * g.resolution_m, y0 = g.origin_O.y() + iy * g.resolution_m;
      canvas.fillRect(x0, y0, x0 + g.resolution_m, y0 + g.resolution_m, colourOf(g.index(ix, iy)));
    }
  if (overlay) overlay(canvas);
  canvas.drawBoundsFrame(cv::Scalar(0, 0, 0));
  // The robot: a disc of its radius with a heading tick.
  const cv::Point c = canvas.toPixel(T_O_B.translation());
  const int r = std::max(3, static_cast<int>(std::lround(mapper.params().inflation.robot_radius_m *
                                                         canvas.pixelsPerMetre())));
  cv::circle(canvas.image(), c, r, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  const Vec2 tip = T_O_B * Vec2(mapper.params().inflation.robot_radius_m * 1.8, 0.0);
  cv::line(canvas.image(), c, canvas.toPixel(tip), cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  canvas.drawScaleBar();
  canvas.drawTitle(title, "window " + std::to_string(g.size) + " x " + std::to_string(g.size) + " cells of " +
                              std::to_string(g.resolution_m).substr(0, 4) + " m");
  canvas.writePng(path);
}

}  // namespace

void writeElevationPng(const LocalMapper& mapper, const Pose2& T_O_B, const std::string& path) {
  std::vector<float> h, v;
  mapper.elevation().unroll(h, v);
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (float x : h)
    if (!std::isnan(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  const double span = hi > lo ? hi - lo : 1.0;
  char title[128];
  std::snprintf(title, sizeof(title), "elevation (%.2f .. %.2f m)", std::isfinite(lo) ? lo : 0.0,
                std::isfinite(hi) ? hi : 0.0);
  paintLayer(mapper, T_O_B, title,
             [&](std::size_t i) { return std::isnan(h[i]) ? kUnknown : io::heightColour((h[i] - lo) / span); }, path);
}

void writeTraversabilityPng(const LocalMapper& mapper, const Pose2& T_O_B, const std::string& path) {
  const auto& classes = mapper.traversability().classes();
  paintLayer(mapper, T_O_B, "traversability (green: traversable, red: not, grey: unknown)",
             [&](std::size_t i) {
               switch (classes[i]) {
                 case map::CellClass::Traversable: return cv::Scalar(90, 200, 90);
                 case map::CellClass::NonTraversable: return cv::Scalar(60, 60, 210);
                 default: return kUnknown;
               }
             },
             path);
}

void writeInflationPng(const LocalMapper& mapper, const Pose2& T_O_B, const std::string& path) {
  const auto& classes = mapper.traversability().classes();
  const auto& free = mapper.inflation().freeMask();
  paintLayer(mapper, T_O_B, "inflation (light green: free, orange: within robot radius, dark red: obstacle)",
             [&](std::size_t i) {
               if (classes[i] == map::CellClass::NonTraversable) return cv::Scalar(30, 30, 140);
               if (classes[i] == map::CellClass::Unknown) return kUnknown;
               return free[i] ? cv::Scalar(170, 235, 170) : cv::Scalar(60, 160, 250);
             },
             path);
}

void writeFrontiersPng(const LocalMapper& mapper, const Pose2& T_O_B, const std::string& path) {
  const auto& classes = mapper.traversability().classes();
  const auto& f = mapper.frontiers();
  paintLayer(
      mapper, T_O_B,
      "frontiers: " + std::to_string(f.clusters.size()) + " clusters (blue: kept cells, dots: targets)",
      [&](std::size_t i) {
        if (f.isKept(i)) return cv::Scalar(220, 90, 30);
        if (f.isFrontier(i)) return cv::Scalar(240, 200, 150);
        if (f.isReached(i)) return cv::Scalar(235, 245, 235);
        if (classes[i] == map::CellClass::NonTraversable) return cv::Scalar(60, 60, 60);
        if (classes[i] == map::CellClass::Unknown) return kUnknown;
        return cv::Scalar(200, 215, 200);  // known, not reached (inflated or cut off)
      },
      path, [&](io::TopDownCanvas& canvas) {
        for (const auto& c : f.clusters)
          cv::circle(canvas.image(), canvas.toPixel(c.target_O), 5, cv::Scalar(120, 0, 120), cv::FILLED, cv::LINE_AA);
      });
}

}  // namespace hitmap
