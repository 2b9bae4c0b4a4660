#include "hitmap/world/WorldRenderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace hitmap::world {

void drawWorld(const World& world, io::TopDownCanvas& canvas) {
  const Bounds2 b = world.bounds();
  double g_lo = std::numeric_limits<double>::infinity(), g_hi = -g_lo, h_hi = 0.0;
  for (int iy = 0; iy < world.sizeY(); ++iy)
    for (int ix = 0; ix < world.sizeX(); ++ix) {
      if (world.isVoid(ix, iy)) continue;
      g_lo = std::min<double>(g_lo, world.ground(ix, iy));
      g_hi = std::max<double>(g_hi, world.ground(ix, iy));
      h_hi = std::max<double>(h_hi, world.top(ix, iy) - world.ground(ix, iy));
    }
  const double g_span = g_hi > g_lo ? g_hi - g_lo : 1.0;

  // One pass over image pixels (not cells), so huge worlds render in bounded time.
  cv::Mat& img = canvas.image();
  const double ppm = canvas.pixelsPerMetre();
  const cv::Point p0 = canvas.toPixel(b.min_x, b.max_y);
  const cv::Point p1 = canvas.toPixel(b.max_x, b.min_y);
  for (int py = std::max(0, p0.y); py < std::min(img.rows, p1.y); ++py) {
    const double y = b.max_y - (py - p0.y + 0.5) / ppm;
    for (int px = std::max(0, p0.x); px < std::min(img.cols, p1.x); ++px) {
      const double x = b.min_x + (px - p0.x + 0.5) / ppm;
      int ix, iy;
      if (!world.cellOf(x, y, ix, iy)) continue;
      cv::Vec3b& out = img.at<cv::Vec3b>(py, px);
      if (world.isVoid(ix, iy)) {
        out = ((px + py) / 4) % 2 ? cv::Vec3b(200, 200, 200) : cv::Vec3b(170, 170, 170);
        continue;
      }
      const double rise = world.top(ix, iy) - world.ground(ix, iy);
      if (rise > world.stepMax()) {
        const int shade = static_cast<int>(std::lround(90.0 - 80.0 * std::min(1.0, rise / std::max(h_hi, 1e-6))));
        out = cv::Vec3b(shade, shade / 2 + 10, shade / 3 + 20);  // dark red-brown: taller is darker
      } else {
        const cv::Scalar c = io::heightColour(0.25 + 0.75 * (world.ground(ix, iy) - g_lo) / g_span);
        // Open floor: a light tint of the height colour, so obstacles stand out.
        out = cv::Vec3b(cv::saturate_cast<uchar>(155 + 0.4 * c[0]), cv::saturate_cast<uchar>(155 + 0.4 * c[1]),
                        cv::saturate_cast<uchar>(155 + 0.4 * c[2]));
      }
    }
  }
  canvas.drawBoundsFrame(cv::Scalar(0, 0, 0));
  if (!world.queries().empty()) {
    canvas.drawMarker(world.queries().front().start, cv::Scalar(40, 170, 40), "start");
    canvas.drawMarker(world.queries().front().goal, cv::Scalar(40, 40, 220), "goal");
  }
  canvas.drawScaleBar();
  char details[256];
  std::snprintf(details, sizeof(details), "%.1f x %.1f m, %.3g m cells, ground %.2f..%.2f m, obstacles up to %.2f m",
                b.sizeX(), b.sizeY(), world.resolution(), g_lo, g_hi, h_hi);
  canvas.drawTitle(world.name(), details);
}

void renderWorldPng(const World& world, const std::string& png_path, double pixels_per_m) {
  io::TopDownCanvas canvas(world.bounds(), pixels_per_m);
  drawWorld(world, canvas);
  canvas.writePng(png_path);
}

}  // namespace hitmap::world
