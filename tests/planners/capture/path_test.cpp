// The approach path: quintic boundary conditions, straight segments, final velocity.
#include <gtest/gtest.h>

#include "grapple/capture/path.hpp"

namespace grapple::capture {
namespace {

TEST(Quintic, BoundaryConditions) {
  const Quintic q = Quintic::make(1.0, 0.3, -0.2, 4.0, -0.5, 0.7, 2.5);
  double x, v, a;
  q.eval(0.0, x, v, a);
  EXPECT_NEAR(x, 1.0, 1e-12);
  EXPECT_NEAR(v, 0.3, 1e-12);
  EXPECT_NEAR(a, -0.2, 1e-12);
  q.eval(2.5, x, v, a);
  EXPECT_NEAR(x, 4.0, 1e-12);
  EXPECT_NEAR(v, -0.5, 1e-12);
  EXPECT_NEAR(a, 0.7, 1e-12);
  // derivatives consistent with finite differences
  double x1, v1, a1, x2, v2, a2;
  q.eval(1.2 - 1e-6, x1, v1, a1);
  q.eval(1.2 + 1e-6, x2, v2, a2);
  q.eval(1.2, x, v, a);
  EXPECT_NEAR((x2 - x1) / 2e-6, v, 1e-7);
  EXPECT_NEAR((v2 - v1) / 2e-6, a, 1e-7);
}

TEST(ApproachPath, EndsAtCapturePointWithFinalVelocity) {
  const Eigen::Vector3d p0(0.935, 1.183, 0), pc(2.5, 1.6, 0), vf(0.19, -0.01, 0);
  const ApproachPath path(0.0, 180.0, p0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), pc, vf,
                          Eigen::Matrix3d(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ())), 0.05);
  EXPECT_NEAR(path.t1(), 180.0 - 2 * 0.05 / vf.norm(), 1e-12);
  const PathSample s0 = path.at(0.0), s1 = path.at(path.t1()), sc = path.at(180.0);
  EXPECT_LT((s0.p_I_m - p0).norm(), 1e-12);
  EXPECT_LT(s0.v_I_m_s.norm(), 1e-12);
  EXPECT_LT((sc.p_I_m - pc).norm(), 1e-12);
  EXPECT_LT((sc.v_I_m_s - vf).norm(), 1e-12);
  EXPECT_LT(s1.v_I_m_s.norm(), 1e-12);  // rest at the junction
  EXPECT_LT((s1.p_I_m - (pc - 0.05 * vf.normalized())).norm(), 1e-12);
  // Straight: every point of segment 1 on the line p0 -> p_pre, of segment 2 on p_pre -> pc;
  // speed never negative along the line.
  const Eigen::Vector3d d1 = (path.preContactPoint() - p0).normalized();
  for (double t = 0; t <= 180.0; t += 0.05) {
    const PathSample s = path.at(t);
    const Eigen::Vector3d d = t <= path.t1() ? d1 : vf.normalized();
    const Eigen::Vector3d o = t <= path.t1() ? p0 : path.preContactPoint();
    EXPECT_LT((s.p_I_m - o).cross(d).norm(), 1e-12) << t;
    EXPECT_GE(s.v_I_m_s.dot(d), -1e-12) << t;
  }
  EXPECT_LT(Eigen::AngleAxisd(sc.R_IE.transpose() * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix()).angle(), 1e-12);
  EXPECT_LT(sc.w_I_rad_s.norm(), 1e-12);
}

}  // namespace
}  // namespace grapple::capture
