#include "ui/scene_mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>

#include "ui/scene_description.h"

namespace hst::ui {
namespace {

Eigen::Matrix3d SomeCovariance() {
  Eigen::Matrix3d c;
  c << 4e-4, 1e-4, -0.5e-4, 1e-4, 2e-4, 0.3e-4, -0.5e-4, 0.3e-4, 1e-4;
  return c;
}

// every triangle's winding agrees with the vertex normals (faces point outward)
void ExpectOutwardWinding(const Mesh& m) {
  int checked = 0;
  for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    const Eigen::Vector3f a = m.positions[m.indices[i]], b = m.positions[m.indices[i + 1]],
                          c = m.positions[m.indices[i + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() < 1e-12f) continue;  // collapsed triangle at a pole or tip
    const Eigen::Vector3f avg = m.normals[m.indices[i]] + m.normals[m.indices[i + 1]] + m.normals[m.indices[i + 2]];
    EXPECT_GT(n.dot(avg), 0) << "triangle " << i / 3;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TEST(EllipsoidMesh, VerticesLieOnTheKSigmaSurface) {
  const Eigen::Vector3d mean(0.01, -0.02, 0.005);
  const Eigen::Matrix3d cov = SomeCovariance();
  const Mesh m = EllipsoidMesh(mean, cov, 2.0, 10, 16);
  ASSERT_EQ(m.positions.size(), 11u * 16u);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  const Eigen::Matrix3d inv = cov.inverse();
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const Eigen::Vector3d d = m.positions[i].cast<double>() - mean;
    EXPECT_NEAR(std::sqrt(d.dot(inv * d)), 2.0, 1e-4) << "vertex " << i;
    EXPECT_NEAR(m.normals[i].norm(), 1.0f, 1e-5f);
    EXPECT_GT(m.normals[i].cast<double>().dot(d), 0.0);  // outward
  }
  for (std::uint32_t idx : m.indices) EXPECT_LT(idx, m.positions.size());
  ExpectOutwardWinding(m);
}

TEST(EllipsoidMesh, NormalsArePerpendicularToTheSurface) {
  // gradient of the quadric d^T Sigma^-1 d is proportional to Sigma^-1 d
  const Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d cov = SomeCovariance();
  const Mesh m = EllipsoidMesh(mean, cov, 1.0);
  const Eigen::Matrix3d inv = cov.inverse();
  for (size_t i = 0; i < m.positions.size(); i += 7) {
    const Eigen::Vector3d g = (inv * m.positions[i].cast<double>()).normalized();
    EXPECT_NEAR(g.dot(m.normals[i].cast<double>()), 1.0, 1e-4);
  }
}

TEST(EllipsoidMesh, FlatComponentStaysFinite) {
  const Eigen::Matrix3d flat = Eigen::Vector3d(1e-4, 1e-4, 0.0).asDiagonal();
  const Mesh m = EllipsoidMesh(Eigen::Vector3d::Zero(), flat, 1.0);
  for (const Eigen::Vector3f& n : m.normals) EXPECT_TRUE(n.allFinite());
  for (const Eigen::Vector3f& p : m.positions) EXPECT_LE(std::abs(p.z()), 1e-4f + 1e-7f);
}

TEST(TubeMesh, IsotropicCovarianceGivesACircularTubeOfRadiusKSigma) {
  std::vector<Eigen::Vector3d> mean;
  std::vector<Eigen::Matrix3d> cov;
  for (int i = 0; i < 40; ++i) {
    const double a = 0.1 * i;
    mean.emplace_back(0.05 * std::cos(a), 0.05 * std::sin(a), 0.001 * i);
    cov.push_back(Eigen::Matrix3d::Identity() * 1e-6);  // sigma = 1 mm
  }
  const int segments = 12;
  const Mesh m = TubeMesh(mean, cov, 2.0, segments);
  ASSERT_EQ(m.positions.size(), 40u * segments);
  EXPECT_EQ(m.indices.size(), 39u * segments * 6);
  for (int k = 0; k < 40; ++k) {
    // the ring's tangent by the same central differences the mesh uses
    const Eigen::Vector3d t = (mean[std::min(k + 1, 39)] - mean[std::max(k - 1, 0)]).normalized();
    for (int s = 0; s < segments; ++s) {
      const Eigen::Vector3d d = m.positions[k * segments + s].cast<double>() - mean[k];
      EXPECT_NEAR(d.norm(), 0.002, 1e-6);          // 2 sigma
      EXPECT_NEAR(d.normalized().dot(t), 0.0, 1e-5);  // in the plane normal to the path
    }
  }
  ExpectOutwardWinding(m);
}

TEST(TubeMesh, RingsFollowTheCovarianceInTheNormalPlane) {
  // a straight tube along x; y variance 4x z variance: the ring is an ellipse 2:1 in y:z
  std::vector<Eigen::Vector3d> mean{{0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}};
  const Eigen::Matrix3d c = Eigen::Vector3d(9e-4, 4e-6, 1e-6).asDiagonal();
  const Mesh m = TubeMesh(mean, {c, c, c}, 1.0, 8);
  double max_y = 0, max_z = 0;
  for (int s = 0; s < 8; ++s) {
    const Eigen::Vector3f p = m.positions[8 + s];
    EXPECT_NEAR(p.x(), 0.1f, 1e-6f);  // the along-path variance does not widen the ring
    max_y = std::max(max_y, std::abs(static_cast<double>(p.y())));
    max_z = std::max(max_z, std::abs(static_cast<double>(p.z())));
  }
  EXPECT_NEAR(max_y, 0.002, 1e-4);
  EXPECT_NEAR(max_z, 0.001, 1e-4);
}

TEST(TubeMesh, RepeatedPointsAreSkippedAndTooShortPathsAreEmpty) {
  const Eigen::Matrix3d c = Eigen::Matrix3d::Identity() * 1e-6;
  EXPECT_TRUE(TubeMesh({{0, 0, 0}, {0, 0, 0}}, {c, c}, 1.0).positions.empty());
  const Mesh m = TubeMesh({{0, 0, 0}, {0, 0, 0}, {0, 0, 0.1}}, {c, c, c}, 1.0, 6);
  EXPECT_EQ(m.positions.size(), 12u);
}

TEST(ArrowMesh, RunsFromTailToTip) {
  const Eigen::Vector3d tail(0.01, 0.02, 0.03), tip(0.01, 0.05, 0.03);
  const Mesh m = ArrowMesh(tail, tip, 0.001);
  ASSERT_FALSE(m.positions.empty());
  double min_y = 1, max_y = -1;
  for (const Eigen::Vector3f& p : m.positions) {
    min_y = std::min(min_y, static_cast<double>(p.y()));
    max_y = std::max(max_y, static_cast<double>(p.y()));
  }
  EXPECT_NEAR(min_y, 0.02, 1e-6);
  EXPECT_NEAR(max_y, 0.05, 1e-6);
  ExpectOutwardWinding(m);
  EXPECT_TRUE(ArrowMesh(tail, tail, 0.001).positions.empty());
}

TEST(BoxEdges, TwelveEdgesOfUnitLengthAlongTheAxes) {
  const std::vector<Eigen::Vector3f> e = BoxEdges({0, 0, 0}, {1, 2, 3});
  ASSERT_EQ(e.size(), 24u);
  double total = 0;
  for (size_t i = 0; i < e.size(); i += 2) {
    const Eigen::Vector3f d = e[i + 1] - e[i];
    EXPECT_EQ((d.array() != 0).count(), 1);  // axis-aligned
    total += d.norm();
  }
  EXPECT_NEAR(total, 4 * (1 + 2 + 3), 1e-6);
}

TEST(SceneBounds, WorkspaceBoxFramesTheScene) {
  SceneDescription s;
  s.polylines.push_back({{{1, 1, 1}}, {}, 1});
  Eigen::Vector3d lo, hi;
  SceneBounds(s, &lo, &hi);
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3d(1, 1, 1)));
  s.boxes.push_back({Eigen::Vector3d(-0.1, -0.1, -0.1), Eigen::Vector3d(0.1, 0.1, 0.1), {}});
  SceneBounds(s, &lo, &hi);
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3d(0.1, 0.1, 0.1)));
  SceneBounds(SceneDescription{}, &lo, &hi);
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3d(0.05, 0.05, 0.05)));
}

TEST(ForceArrow, ScalesNewtonsToMetres) {
  const SceneArrow a = ForceArrow({0, 0, 0}, {2, 0, -1}, 0.01, {});
  EXPECT_TRUE(a.vector_D_m.isApprox(Eigen::Vector3d(0.02, 0, -0.01)));
}

}  // namespace
}  // namespace hst::ui
