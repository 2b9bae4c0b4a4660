#include "hitmap/sim/OdometryDrift.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"

using hitmap::Pose2;
using hitmap::sim::OdometryDrift;

namespace {

struct Spread {
  double mean_x = 0, sd_x = 0, mean_y = 0, sd_y = 0, mean_yaw = 0, sd_yaw = 0;
};

// Drives `metres` straight ahead in steps of `step_m` for `runs` seeds; statistics of the final error.
Spread straightRunErrors(const OdometryDrift::Params& params, double metres, double step_m, int runs,
                         std::uint64_t seed) {
  std::vector<double> ex, ey, eyaw;
  const int steps = static_cast<int>(std::lround(metres / step_m));
  for (int r = 0; r < runs; ++r) {
    OdometryDrift drift(params, hitmap::Rng::derive(seed, static_cast<std::uint64_t>(r)));
    for (int s = 0; s < steps; ++s) drift.update(Pose2(step_m, 0.0, 0.0));
    ex.push_back(drift.estimate().x - metres);
    ey.push_back(drift.estimate().y);
    eyaw.push_back(drift.estimate().yaw);
  }
  auto stats = [](const std::vector<double>& v, double& mean, double& sd) {
    double s = 0, s2 = 0;
    for (double x : v) s += x;
    mean = s / static_cast<double>(v.size());
    for (double x : v) s2 += (x - mean) * (x - mean);
    sd = std::sqrt(s2 / static_cast<double>(v.size() - 1));
  };
  Spread out;
  stats(ex, out.mean_x, out.sd_x);
  stats(ey, out.mean_y, out.sd_y);
  stats(eyaw, out.mean_yaw, out.sd_yaw);
  return out;
}

}  // namespace

TEST(OdometryDrift, ZeroNoiseEstimateIsTheTruth) {
  OdometryDrift drift({}, 5, Pose2(1.0, 2.0, 0.3));
  Pose2 truth(1.0, 2.0, 0.3);
  for (int i = 0; i < 500; ++i) {
    const Pose2 delta(0.02 + 0.001 * (i % 7), 0.001 * std::sin(i), 0.03 * std::cos(0.1 * i));
    truth = truth * delta;
    const Pose2& estimate = drift.update(delta);
    ASSERT_EQ(estimate.x, truth.x);
    ASSERT_EQ(estimate.y, truth.y);
    ASSERT_EQ(estimate.yaw, truth.yaw);
  }
  EXPECT_GT(drift.distance(), 10.0);
}

TEST(OdometryDrift, YawBiasTurnsTheHeadingByBiasTimesDistance) {
  OdometryDrift::Params params;
  params.yaw_bias_per_m = 0.01;
  OdometryDrift drift(params, 1);
  for (int i = 0; i < 400; ++i) drift.update(Pose2(0.05, 0.0, 0.0));  // 20 m straight
  EXPECT_NEAR(drift.distance(), 20.0, 1e-9);
  EXPECT_NEAR(drift.estimate().yaw, 0.01 * 20.0, 1e-9);
  // The estimated path is an arc of curvature = bias: it ends at (sin(k L) / k, (1 - cos(k L)) / k).
  // (Each step turns after moving, so the polygon differs from the arc by O(step * bias).)
  EXPECT_NEAR(drift.estimate().x, std::sin(0.2) / 0.01, 0.05 * 0.2);
  EXPECT_NEAR(drift.estimate().y, (1.0 - std::cos(0.2)) / 0.01, 0.05 * 0.2);
}

TEST(OdometryDrift, TranslationSpreadGrowsWithTheSquareRootOfDistance) {
  OdometryDrift::Params params;
  params.trans_noise_per_m = 0.02;
  const std::uint64_t seed = 100;
  SCOPED_TRACE("seed " + std::to_string(seed));
  for (const double step : {0.05, 0.5}) {  // independent of how the path is cut into steps
    SCOPED_TRACE("step " + std::to_string(step));
    const Spread s = straightRunErrors(params, 25.0, step, 1500, seed);
    const double expected = 0.02 * std::sqrt(25.0);
    EXPECT_NEAR(s.sd_x, expected, 0.15 * expected);
    EXPECT_NEAR(s.sd_y, expected, 0.15 * expected);
    EXPECT_NEAR(s.mean_x, 0.0, 4.0 * expected / std::sqrt(1500.0));
    EXPECT_NEAR(s.mean_y, 0.0, 4.0 * expected / std::sqrt(1500.0));
    EXPECT_EQ(s.sd_yaw, 0.0);
  }
}

TEST(OdometryDrift, HeadingSpreadGrowsWithTheSquareRootOfDistance) {
  OdometryDrift::Params params;
  params.rot_noise_per_m = 0.01;
  params.yaw_bias_per_m = -0.002;
  const std::uint64_t seed = 200;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const Spread s = straightRunErrors(params, 16.0, 0.1, 1500, seed);
  const double expected = 0.01 * std::sqrt(16.0);
  EXPECT_NEAR(s.sd_yaw, expected, 0.15 * expected);
  EXPECT_NEAR(s.mean_yaw, -0.002 * 16.0, 4.0 * expected / std::sqrt(1500.0));
}

TEST(OdometryDrift, SameSeedSameDrift) {
  OdometryDrift::Params params;
  params.trans_noise_per_m = 0.05;
  params.rot_noise_per_m = 0.02;
  OdometryDrift a(params, 7), b(params, 7), c(params, 8);
  for (int i = 0; i < 100; ++i) {
    a.update(Pose2(0.1, 0.0, 0.01));
    b.update(Pose2(0.1, 0.0, 0.01));
    c.update(Pose2(0.1, 0.0, 0.01));
  }
  EXPECT_EQ(a.estimate().x, b.estimate().x);
  EXPECT_EQ(a.estimate().yaw, b.estimate().yaw);
  EXPECT_NE(a.estimate().x, c.estimate().x);
  a.reset(Pose2(3.0, 4.0, 0.5));
  EXPECT_EQ(a.estimate().x, 3.0);
  EXPECT_EQ(a.distance(), 0.0);
}

TEST(OdometryDrift, RejectsBadParametersNamingThem) {
  auto messageOf = [](const OdometryDrift::Params& p) -> std::string {
    try {
      OdometryDrift d(p, 1);
    } catch (const hitmap::Error& e) {
      return e.what();
    }
    return "";
  };
  OdometryDrift::Params p;
  p.trans_noise_per_m = -0.1;
  EXPECT_NE(messageOf(p).find("OdometryDrift: trans_noise_per_m"), std::string::npos) << messageOf(p);
  p = {};
  p.rot_noise_per_m = NAN;
  EXPECT_NE(messageOf(p).find("OdometryDrift: rot_noise_per_m"), std::string::npos) << messageOf(p);
  p = {};
  p.yaw_bias_per_m = INFINITY;
  EXPECT_NE(messageOf(p).find("OdometryDrift: yaw_bias_per_m"), std::string::npos) << messageOf(p);
  p = {};
  p.yaw_bias_per_m = -0.01;  // a bias may turn either way
  EXPECT_EQ(messageOf(p), "");
  OdometryDrift d({}, 1);
  EXPECT_THROW(d.update(Pose2(NAN, 0.0, 0.0)), hitmap::Error);
}
