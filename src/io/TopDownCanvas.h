#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "hitmap/common/Types.h"

namespace hitmap::io {

// A top-down picture of a metric area: x to the right, y up (image row 0 is the north edge).
// Used for world renders and, later, for the map pictures of runs. Pixels are BGR.
class TopDownCanvas {
 public:
  // pixels_per_m is raised or lowered if needed so that the longer side of the area spans between
  // min_side_px and max_side_px pixels (small worlds stay readable, huge ones stay bounded).
  TopDownCanvas(const Bounds2& area, double pixels_per_m, int max_side_px = 4000, int margin_px = 40,
                int min_side_px = 600);

  cv::Mat& image() { return image_; }
  const cv::Mat& image() const { return image_; }
  double pixelsPerMetre() const { return ppm_; }
  cv::Point toPixel(double x, double y) const;
  cv::Point toPixel(const Vec2& p) const { return toPixel(p.x(), p.y()); }

  // Fills the rectangle [x0, x1] x [y0, y1] (metres).
  void fillRect(double x0, double y0, double x1, double y1, const cv::Scalar& bgr);
  void drawBoundsFrame(const cv::Scalar& bgr);
  void drawMarker(const Vec2& p, const cv::Scalar& bgr, const std::string& label);
  // A scale bar of a round length in the lower-left margin, labelled in metres.
  void drawScaleBar();
  // Up to two lines of text in the top margin; a long line is shrunk to fit the picture's width.
  void drawTitle(const std::string& line1, const std::string& line2 = "");
  // Writes the PNG atomically; throws hitmap::Error naming the path on failure.
  void writePng(const std::string& path) const;

 private:
  Bounds2 area_;
  double ppm_;
  int margin_;
  cv::Mat image_;
};

// Colour for a value in [0, 1] on a perceptual ramp (dark blue to yellow), for height shading.
cv::Scalar heightColour(double t);

}  // namespace hitmap::io
