#include "hitmap/io/TopDownCanvas.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/io/AtomicFile.h"

namespace hitmap::io {

TopDownCanvas::TopDownCanvas(const Bounds2& area, double pixels_per_m, int max_side_px, int margin_px,
                             int min_side_px)
    : area_(area), ppm_(pixels_per_m), margin_(margin_px) {
  const double longest = std::max(area.sizeX(), area.sizeY());
  if (!(longest > 0.0)) throw Error("TopDownCanvas: empty area");
  if (!(ppm_ > 0.0) || min_side_px > max_side_px) throw Error("TopDownCanvas: bad pixel scale");
  if (longest * ppm_ < min_side_px) ppm_ = min_side_px / longest;
  if (longest * ppm_ > max_side_px) ppm_ = max_side_px / longest;
  const int w = static_cast<int>(std::ceil(area.sizeX() * ppm_)) + 2 * margin_;
  const int h = static_cast<int>(std::ceil(area.sizeY() * ppm_)) + 2 * margin_;
  image_ = cv::Mat(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
}

cv::Point TopDownCanvas::toPixel(double x, double y) const {
  return {margin_ + static_cast<int>(std::lround((x - area_.min_x) * ppm_)),
          margin_ + static_cast<int>(std::lround((area_.max_y - y) * ppm_))};
}

void TopDownCanvas::fillRect(double x0, double y0, double x1, double y1, const cv::Scalar& bgr) {
  const cv::Point a = toPixel(x0, y1), b = toPixel(x1, y0);
  cv::rectangle(image_, cv::Rect(a, b), bgr, cv::FILLED);
}

void TopDownCanvas::drawBoundsFrame(const cv::Scalar& bgr) {
  cv::rectangle(image_, toPixel(area_.min_x, area_.max_y), toPixel(area_.max_x, area_.min_y), bgr, 1);
}

void TopDownCanvas::drawMarker(const Vec2& p, const cv::Scalar& bgr, const std::string& label) {
  const cv::Point c = toPixel(p);
  cv::circle(image_, c, 6, bgr, cv::FILLED, cv::LINE_AA);
  cv::circle(image_, c, 6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  if (!label.empty())
    cv::putText(image_, label, c + cv::Point(8, -8), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
}

void TopDownCanvas::drawScaleBar() {
  // The largest of 1, 2, 5 x 10^k metres that fits in a quarter of the picture's width.
  const double max_len_m = 0.25 * area_.sizeX();
  double len = std::pow(10.0, std::floor(std::log10(std::max(max_len_m, 1e-3))));
  for (double f : {5.0, 2.0, 1.0})
    if (f * len <= max_len_m) {
      len *= f;
      break;
    }
  const int px = static_cast<int>(std::lround(len * ppm_));
  const cv::Point a(margin_, image_.rows - margin_ / 2), b(margin_ + px, image_.rows - margin_ / 2);
  cv::line(image_, a, b, cv::Scalar(0, 0, 0), 3);
  cv::line(image_, a + cv::Point(0, -5), a + cv::Point(0, 5), cv::Scalar(0, 0, 0), 2);
  cv::line(image_, b + cv::Point(0, -5), b + cv::Point(0, 5), cv::Scalar(0, 0, 0), 2);
  char text[32];
  std::snprintf(text, sizeof(text), len >= 1.0 ? "%.0f m" : "%.2f m", len);
  cv::putText(image_, text, b + cv::Point(8, 5), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
}

void TopDownCanvas::drawTitle(const std::string& line1, const std::string& line2) {
  const double width = image_.cols - 2.0 * margin_ / 4;
  auto put = [&](const std::string& text, int baseline_y) {
    double scale = 0.45;
    int base = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
    if (size.width > width) scale *= width / size.width;
    cv::putText(image_, text, cv::Point(margin_ / 4, baseline_y), cv::FONT_HERSHEY_SIMPLEX, scale,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  };
  put(line1, line2.empty() ? margin_ / 2 + 5 : margin_ / 2 - 3);
  if (!line2.empty()) put(line2, margin_ / 2 + 13);
}

void TopDownCanvas::writePng(const std::string& path) const {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image_, bytes)) throw Error(fileError(path, "PNG encoding failed"));
  writeFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

cv::Scalar heightColour(double t) {
  // Piecewise-linear viridis-like ramp, returned as BGR.
  static const double stops[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  double rgb[3];
  for (int k = 0; k < 3; ++k) rgb[k] = stops[i][k] + f * (stops[i + 1][k] - stops[i][k]);
  return cv::Scalar(rgb[2], rgb[1], rgb[0]);
}

}  // namespace hitmap::io
