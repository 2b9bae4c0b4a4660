#include "hitmap/navigation/EpisodeRenderer.h"

#include <opencv2/imgproc.hpp>

#include "hitmap/world/WorldRenderer.h"

namespace hitmap::navigation {

namespace {

// Blends a colour into the pixels of one cell square (alpha in [0, 1]).
void tintCell(io::TopDownCanvas& canvas, const Vec2& lo, double res, const cv::Scalar& bgr, double alpha) {
  cv::Mat& img = canvas.image();
  const cv::Point a = canvas.toPixel(lo.x(), lo.y() + res);
  const cv::Point b = canvas.toPixel(lo.x() + res, lo.y());
  const cv::Rect r = cv::Rect(a, b) & cv::Rect(0, 0, img.cols, img.rows);
  if (r.empty()) return;
  cv::Mat roi = img(r);
  cv::Mat colour(roi.size(), roi.type(), bgr);
  cv::addWeighted(roi, 1.0 - alpha, colour, alpha, 0.0, roi);
}

}  // namespace

void drawOccupancy(const map::OccupancyGrid& m, io::TopDownCanvas& canvas) {
  const double res = m.grid.resolution_m;
  for (int iy = 0; iy < m.grid.size; ++iy)
    for (int ix = 0; ix < m.grid.size; ++ix) {
      const std::size_t i = m.grid.index(ix, iy);
      const Vec2 lo = m.grid.origin_O + Vec2(ix * res, iy * res);
      switch (m.classes[i]) {
        case map::CellClass::Unknown: break;
        case map::CellClass::NonTraversable: tintCell(canvas, lo, res, cv::Scalar(30, 30, 150), 0.75); break;
        case map::CellClass::Traversable:
          tintCell(canvas, lo, res, m.free[i] ? cv::Scalar(150, 230, 150) : cv::Scalar(80, 160, 230), 0.45);
          break;
      }
    }
}

void drawPathAndEnds(const EpisodeDrawing& d, io::TopDownCanvas& canvas) {
  cv::Mat& img = canvas.image();
  for (std::size_t i = 1; i < d.trajectory_W.size(); ++i)
    cv::line(img, canvas.toPixel(d.trajectory_W[i - 1].translation()), canvas.toPixel(d.trajectory_W[i].translation()),
             cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  for (std::size_t i = 1; i < d.plan_O.size(); ++i)
    cv::line(img, canvas.toPixel(d.plan_O[i - 1]), canvas.toPixel(d.plan_O[i]), cv::Scalar(200, 0, 200), 2, cv::LINE_AA);
  canvas.drawMarker(d.start_W, cv::Scalar(40, 170, 40), "start");
  canvas.drawMarker(d.goal_W, cv::Scalar(40, 40, 220), "goal");
  if (!d.trajectory_W.empty()) {
    const Pose2& p = d.trajectory_W.back();
    const cv::Point c = canvas.toPixel(p.translation());
    cv::circle(img, c, 5, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA);
    cv::line(img, c, canvas.toPixel(p.translation() + 0.4 * Vec2(std::cos(p.yaw), std::sin(p.yaw))), cv::Scalar(0, 0, 0), 2,
             cv::LINE_AA);
  }
  canvas.drawScaleBar();
  canvas.drawTitle(d.title, d.subtitle);
}

void drawEpisode(const world::World& world, HiTMap& map, const EpisodeDrawing& d, io::TopDownCanvas& canvas) {
  world::drawWorld(world, canvas);
  drawOccupancy(map.occupancy(), canvas);
  cv::Mat& img = canvas.image();

  // The global topology: every frozen submap's roadmap, and the submap edges between anchors.
  const topology::Topology& topo = map.topology();
  const cv::Scalar submap_edge(120, 120, 120), submap_vertex(90, 90, 90);
  for (std::size_t s = 0; s < topo.submapCount(); ++s) {
    const auto sub = topo.submap(static_cast<int>(s));
    if (!sub) continue;
    const int id = static_cast<int>(s);
    for (const auto& [a, b] : sub->edges())
      cv::line(img, canvas.toPixel(topo.positionInOdometry(id, a)), canvas.toPixel(topo.positionInOdometry(id, b)),
               submap_edge, 1, cv::LINE_AA);
    for (std::uint32_t v = 0; v < sub->vertexCount(); ++v)
      cv::circle(img, canvas.toPixel(topo.positionInOdometry(id, v)), 2, submap_vertex, cv::FILLED, cv::LINE_AA);
  }
  for (const topology::SubmapEdge& e : topo.edges()) {
    const cv::Scalar c = e.kind == topology::SubmapEdgeKind::Loop ? cv::Scalar(0, 140, 255) : cv::Scalar(60, 60, 60);
    cv::line(img, canvas.toPixel(topo.anchorInOdometry(e.a).translation()),
             canvas.toPixel(topo.anchorInOdometry(e.b).translation()), c, 2, cv::LINE_AA);
  }
  for (std::size_t s = 0; s < topo.submapCount(); ++s)
    cv::circle(img, canvas.toPixel(topo.anchorInOdometry(static_cast<int>(s)).translation()), 5, cv::Scalar(60, 60, 60), 2,
               cv::LINE_AA);

  // The live roadmap and the local area's frontier nodes.
  const auto vertices = map.roadmap().vertices();
  for (const auto& e : map.roadmap().edges()) {
    const auto* a = map.roadmap().findVertex(e.a);
    const auto* b = map.roadmap().findVertex(e.b);
    if (a && b) cv::line(img, canvas.toPixel(a->position_O), canvas.toPixel(b->position_O), cv::Scalar(0, 110, 0), 1, cv::LINE_AA);
  }
  for (const auto& v : vertices) cv::circle(img, canvas.toPixel(v.position_O), 2, cv::Scalar(0, 110, 0), cv::FILLED, cv::LINE_AA);
  for (const auto& n : map.localArea().nodes())
    if (n.frontier) cv::circle(img, canvas.toPixel(n.position_O), 4, cv::Scalar(220, 120, 0), cv::FILLED, cv::LINE_AA);

  drawPathAndEnds(d, canvas);
}

void writeEpisodePng(const world::World& world, HiTMap& map, const EpisodeDrawing& d, const std::string& path,
                     double pixels_per_m) {
  io::TopDownCanvas canvas(world.bounds(), pixels_per_m);
  drawEpisode(world, map, d, canvas);
  canvas.writePng(path);
}

}  // namespace hitmap::navigation
