#include "hitmap/topology/PoseGraph.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"

namespace hitmap::topology {

namespace {

// Wraps into [-pi, pi) for doubles and Ceres jets alike (floor of a jet has zero derivative).
template <typename T>
T wrapAngleT(const T& a) {
  using std::floor;
  const T two_pi(2.0 * M_PI);
  return a - two_pi * floor((a + T(M_PI)) / two_pi);
}

// An anchor (x, y, yaw) as a 3D manifold: x and y are Euclidean, yaw lives on the circle.
struct PoseManifoldOps {
  template <typename T>
  bool Plus(const T* x, const T* delta, T* x_plus_delta) const {
    x_plus_delta[0] = x[0] + delta[0];
    x_plus_delta[1] = x[1] + delta[1];
    x_plus_delta[2] = wrapAngleT(x[2] + delta[2]);
    return true;
  }
  template <typename T>
  bool Minus(const T* y, const T* x, T* y_minus_x) const {
    y_minus_x[0] = y[0] - x[0];
    y_minus_x[1] = y[1] - x[1];
    y_minus_x[2] = wrapAngleT(y[2] - x[2]);
    return true;
  }
};

// Measured T_a_b against the estimate T_O_a^-1 * T_O_b, in frame a, whitened (Ceres' slam/pose_graph_2d
// residual), with its Jacobians written out: it is evaluated for every edge at every iteration.
class RelativePoseCost : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  RelativePoseCost(const Pose2& T_a_b, double sigma_xy, double sigma_yaw)
      : x_(T_a_b.x), y_(T_a_b.y), yaw_(T_a_b.yaw), inv_xy_(1.0 / sigma_xy), inv_yaw_(1.0 / sigma_yaw) {}

  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const double* a = p[0];
    const double* b = p[1];
    const double c = std::cos(a[2]), s = std::sin(a[2]);
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double lx = c * dx + s * dy, ly = -s * dx + c * dy;  // b in a's frame
    r[0] = (lx - x_) * inv_xy_;
    r[1] = (ly - y_) * inv_xy_;
    r[2] = wrapAngleT(b[2] - a[2] - yaw_) * inv_yaw_;
    if (J == nullptr) return true;
    if (J[0] != nullptr) {  // d r / d a, row-major 3 x 3
      double* j = J[0];
      j[0] = -c * inv_xy_, j[1] = -s * inv_xy_, j[2] = ly * inv_xy_;
      j[3] = s * inv_xy_, j[4] = -c * inv_xy_, j[5] = -lx * inv_xy_;
      j[6] = 0.0, j[7] = 0.0, j[8] = -inv_yaw_;
    }
    if (J[1] != nullptr) {  // d r / d b
      double* j = J[1];
      j[0] = c * inv_xy_, j[1] = s * inv_xy_, j[2] = 0.0;
      j[3] = -s * inv_xy_, j[4] = c * inv_xy_, j[5] = 0.0;
      j[6] = 0.0, j[7] = 0.0, j[8] = inv_yaw_;
    }
    return true;
  }

 private:
  double x_, y_, yaw_, inv_xy_, inv_yaw_;
};

// wrapAngle() for angles outside [-pi, pi) only: a yaw already in range is kept bit for bit.
double normalizedYaw(double yaw) { return yaw >= -M_PI && yaw < M_PI ? yaw : wrapAngle(yaw); }

void requirePositive(double value, const std::string& key) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw Error("PoseGraph: " + key + " must be finite and > 0, got " + formatNumber(value));
}

void requireFinite(const Pose2& pose, const std::string& what) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw))
    throw Error(what + " is not finite (" + formatNumber(pose.x) + ", " + formatNumber(pose.y) + ", " + formatNumber(pose.yaw) + ")");
}

// Ceres' loss scales are in residual units; its Huber/Cauchy take `a` with rho(s) bending at s = a^2.
ceres::LossFunction* makeLoss(PoseGraph::RobustLoss loss, double scale) {
  switch (loss) {
    case PoseGraph::RobustLoss::kHuber:
      return new ceres::HuberLoss(scale);
    case PoseGraph::RobustLoss::kCauchy:
      return new ceres::CauchyLoss(scale);
    case PoseGraph::RobustLoss::kNone:
      break;
  }
  return nullptr;
}

}  // namespace

PoseGraph::PoseGraph() : PoseGraph(Params()) {}

PoseGraph::PoseGraph(const Params& params) : params_(params) {
  requirePositive(params.odometry_sigma_xy_m, "odometry_sigma_xy_m");
  requirePositive(params.odometry_sigma_yaw_rad, "odometry_sigma_yaw_rad");
  requirePositive(params.loop_sigma_xy_m, "loop_sigma_xy_m");
  requirePositive(params.loop_sigma_yaw_rad, "loop_sigma_yaw_rad");
  requirePositive(params.loop_loss_scale, "loop_loss_scale");
  if (params.loss_annealing_stages < 1)
    throw Error("PoseGraph: loss_annealing_stages must be >= 1, got " + std::to_string(params.loss_annealing_stages));
  if (!(params.loss_annealing_factor > 1.0) || !std::isfinite(params.loss_annealing_factor))
    throw Error("PoseGraph: loss_annealing_factor must be finite and > 1, got " + formatNumber(params.loss_annealing_factor));
  if (params.max_iterations < 1)
    throw Error("PoseGraph: max_iterations must be >= 1, got " + std::to_string(params.max_iterations));
  requirePositive(params.function_tolerance, "function_tolerance");
  requirePositive(params.gradient_tolerance, "gradient_tolerance");
  requirePositive(params.parameter_tolerance, "parameter_tolerance");
}

int PoseGraph::addAnchor(const Pose2& T_O_M_initial) {
  requireFinite(T_O_M_initial, "PoseGraph::addAnchor: T_O_M_initial");
  anchors_.emplace_back(T_O_M_initial.x, T_O_M_initial.y, normalizedYaw(T_O_M_initial.yaw));
  removed_.push_back(false);
  return static_cast<int>(anchors_.size()) - 1;
}

int PoseGraph::addAnchorAfter(int from, const Pose2& T_from_new, double sigma_scale) {
  checkId(from, "from", "addAnchorAfter");
  requireFinite(T_from_new, "PoseGraph::addAnchorAfter: T_from_new");
  requirePositive(sigma_scale, "addAnchorAfter: sigma_scale");
  const int id = addAnchor(anchors_[static_cast<std::size_t>(from)] * T_from_new);
  addEdge(EdgeKind::kOdometry, from, id, T_from_new, sigma_scale, "addAnchorAfter");
  return id;
}

void PoseGraph::addOdometry(int from, int to, const Pose2& T_from_to, double sigma_scale) {
  addEdge(EdgeKind::kOdometry, from, to, T_from_to, sigma_scale, "addOdometry");
}

void PoseGraph::addLoop(int from, int to, const Pose2& T_from_to, double sigma_scale) {
  addEdge(EdgeKind::kLoop, from, to, T_from_to, sigma_scale, "addLoop");
  ++loop_count_;
}

void PoseGraph::addEdge(EdgeKind kind, int from, int to, const Pose2& T_from_to, double sigma_scale,
                        const char* function) {
  checkId(from, "from", function);
  checkId(to, "to", function);
  for (const int end : {from, to})
    if (removed_[static_cast<std::size_t>(end)])
      throw Error(std::string("PoseGraph::") + function + ": anchor " + std::to_string(end) + " was removed");
  if (from == to)
    throw Error(std::string("PoseGraph::") + function + ": from and to are the same anchor (" + std::to_string(from) +
                ")");
  requireFinite(T_from_to, std::string("PoseGraph::") + function + ": T_from_to");
  requirePositive(sigma_scale, std::string(function) + ": sigma_scale");
  Edge edge;
  edge.kind = kind;
  edge.from = from;
  edge.to = to;
  edge.T_from_to = Pose2(T_from_to.x, T_from_to.y, normalizedYaw(T_from_to.yaw));
  edge.sigma_scale = sigma_scale;
  edges_.push_back(edge);
}

void PoseGraph::checkId(int id, const char* what, const char* function) const {
  if (id < 0 || static_cast<std::size_t>(id) >= anchors_.size())
    throw Error(std::string("PoseGraph::") + function + ": " + what + " anchor id " + std::to_string(id) +
                " does not exist (" + std::to_string(anchors_.size()) + " anchors)");
}

bool PoseGraph::isRemoved(int id) const {
  checkId(id, "the", "isRemoved");
  return removed_[static_cast<std::size_t>(id)];
}

void PoseGraph::removeAnchor(int id) {
  checkId(id, "the", "removeAnchor");
  if (removed_[static_cast<std::size_t>(id)]) return;
  removed_[static_cast<std::size_t>(id)] = true;
  // An edge goes once both its anchors are removed; one to an anchor left conditions that one on this one's
  // estimate. Kept edges keep their order, and annealing's mark (the edges it has judged) stays a prefix.
  std::size_t kept = 0, annealed = 0;
  loop_count_ = 0;
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    const Edge& edge = edges_[e];
    if (removed_[static_cast<std::size_t>(edge.from)] && removed_[static_cast<std::size_t>(edge.to)]) continue;
    annealed += e < annealed_edges_;
    loop_count_ += edge.kind == EdgeKind::kLoop;
    edges_[kept++] = edge;
  }
  edges_.resize(kept);
  annealed_edges_ = annealed;
}

const Pose2& PoseGraph::anchor(int id) const {
  checkId(id, "the", "anchor");
  return anchors_[static_cast<std::size_t>(id)];
}

void PoseGraph::setAnchor(int id, const Pose2& T_O_M) {
  checkId(id, "the", "setAnchor");
  requireFinite(T_O_M, "PoseGraph::setAnchor: T_O_M");
  anchors_[static_cast<std::size_t>(id)] = Pose2(T_O_M.x, T_O_M.y, normalizedYaw(T_O_M.yaw));
}

PoseGraph::Summary PoseGraph::optimize() {
  Summary out;
  if (edges_.empty()) {
    out.converged = true;
    out.message = "no edges: nothing to optimise";
    return out;
  }
  const Timer timer;

  // The solver works on a flat copy (x, y, yaw per anchor); the result is written back at the end.
  std::vector<double> state(3 * anchors_.size());
  for (std::size_t i = 0; i < anchors_.size(); ++i) {
    state[3 * i] = anchors_[i].x;
    state[3 * i + 1] = anchors_[i].y;
    state[3 * i + 2] = anchors_[i].yaw;
  }

  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::AutoDiffManifold<PoseManifoldOps, 3, 3> manifold;
  // One wrapper shared by every loop edge, so that annealing changes the loss of all of them at once;
  // the problem owns it (and deletes it once, however many residuals share it).
  const bool robust = params_.loop_loss != RobustLoss::kNone && loop_count_ > 0;
  auto* loop_loss = robust ? new ceres::LossFunctionWrapper(makeLoss(params_.loop_loss, params_.loop_loss_scale),
                                                            ceres::TAKE_OWNERSHIP)
                           : nullptr;
  for (const Edge& edge : edges_) {
    const bool loop = edge.kind == EdgeKind::kLoop;
    const double sigma_xy = edge.sigma_scale * (loop ? params_.loop_sigma_xy_m : params_.odometry_sigma_xy_m);
    const double sigma_yaw = edge.sigma_scale * (loop ? params_.loop_sigma_yaw_rad : params_.odometry_sigma_yaw_rad);
    auto* cost = new RelativePoseCost(edge.T_from_to, sigma_xy, sigma_yaw);
    double* a = &state[3 * static_cast<std::size_t>(edge.from)];
    double* b = &state[3 * static_cast<std::size_t>(edge.to)];
    problem.AddResidualBlock(cost, loop ? loop_loss : nullptr, a, b);
  }
  for (std::size_t i = 0; i < anchors_.size(); ++i)
    if (problem.HasParameterBlock(&state[3 * i])) problem.SetManifold(&state[3 * i], &manifold);
  // Anchor 0 holds the frame; a removed anchor still in an edge holds the anchors it is joined to.
  for (std::size_t i = 0; i < anchors_.size(); ++i)
    if ((i == 0 || removed_[i]) && problem.HasParameterBlock(&state[3 * i]))
      problem.SetParameterBlockConstant(&state[3 * i]);

  problem.Evaluate(ceres::Problem::EvaluateOptions(), &out.initial_cost, nullptr, nullptr, nullptr);

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = params_.max_iterations;
  options.function_tolerance = params_.function_tolerance;
  options.gradient_tolerance = params_.gradient_tolerance;
  options.parameter_tolerance = params_.parameter_tolerance;
  options.num_threads = 1;  // deterministic, and the graph is small
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;

  // With no robust loss (or no loop edge) annealing changes nothing: one stage. Warm-started after a
  // correction, the old loops were judged then: annealing starts at the first scale that some new loop's
  // residual still exceeds (every stage after it is run), so a new loop that fits costs one stage, a far one
  // all of them.
  const int stages = robust ? params_.loss_annealing_stages : 1;
  int first_stage = 0;
  if (robust) {
    // The largest whitened residual norm, at the warm start, of the loops added since the last optimize():
    // the older ones went through annealing then.
    double worst = 0.0;
    for (std::size_t e = annealed_edges_; e < edges_.size(); ++e) {
      const Edge& edge = edges_[e];
      if (edge.kind != EdgeKind::kLoop) continue;
      const RelativePoseCost cost(edge.T_from_to, edge.sigma_scale * params_.loop_sigma_xy_m,
                                  edge.sigma_scale * params_.loop_sigma_yaw_rad);
      const double* blocks[2] = {&state[3 * static_cast<std::size_t>(edge.from)],
                                 &state[3 * static_cast<std::size_t>(edge.to)]};
      double res[3];
      cost.Evaluate(blocks, res, nullptr);
      worst = std::max(worst, std::sqrt(res[0] * res[0] + res[1] * res[1] + res[2] * res[2]));
    }
    first_stage = stages - 1;
    // A stage at scale c pulls residuals up to a few c (Cauchy's weight is still 1/10 at 3 c).
    while (first_stage > 0 &&
           worst > 3.0 * params_.loop_loss_scale * std::pow(params_.loss_annealing_factor, stages - 1 - first_stage))
      --first_stage;
  }
  out.converged = true;
  for (int stage = first_stage; stage < stages; ++stage) {
    if (robust) {
      const double scale = params_.loop_loss_scale * std::pow(params_.loss_annealing_factor, stages - 1 - stage);
      loop_loss->Reset(makeLoss(params_.loop_loss, scale), ceres::TAKE_OWNERSHIP);
    }
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    out.iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
    out.converged = out.converged && summary.termination_type == ceres::CONVERGENCE;
    out.message = summary.BriefReport();
    ++out.stages;
    if (summary.termination_type == ceres::FAILURE || summary.termination_type == ceres::USER_FAILURE) break;
  }
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &out.final_cost, nullptr, nullptr, nullptr);

  // A solver failure must not leave NaN anchors behind: keep the previous estimates then.
  for (const double v : state)
    if (!std::isfinite(v)) {
      out.converged = false;
      out.message = "non-finite solution, anchors left unchanged; " + out.message;
      out.solve_time_ms = timer.elapsedMs();
      return out;
    }
  annealed_edges_ = edges_.size();
  // Anchor 0 and the removed ones are held fixed and not written back at all.
  for (std::size_t i = 1; i < anchors_.size(); ++i)
    if (!removed_[i]) anchors_[i] = Pose2(state[3 * i], state[3 * i + 1], normalizedYaw(state[3 * i + 2]));
  out.solve_time_ms = timer.elapsedMs();
  return out;
}

std::size_t PoseGraph::memoryBytes() const {
  return sizeof(*this) + anchors_.capacity() * sizeof(Pose2) + removed_.capacity() / 8 +
         edges_.capacity() * sizeof(Edge);
}

PoseGraph::RobustLoss PoseGraph::parseRobustLoss(const std::string& name) {
  if (name == "none") return RobustLoss::kNone;
  if (name == "huber") return RobustLoss::kHuber;
  if (name == "cauchy") return RobustLoss::kCauchy;
  throw Error("PoseGraph: loop_loss must be none, huber or cauchy, got '" + name + "'");
}

std::string PoseGraph::robustLossName(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
    case RobustLoss::kNone:
      break;
  }
  return "none";
}

}  // namespace hitmap::topology
