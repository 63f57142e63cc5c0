// Triangle meshes and line lists for the 3-D view, built from the plain scene description:
// ellipsoids and the GMR tube from means and covariances, arrows, spheres, the workspace box.
// Pure geometry (Eigen only), unit-tested in tests/ui/scene_mesh_test.cpp; the GL renderer only
// uploads what these return.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace hst::ui {

// clang-format off
struct Mesh {
  std::vector<Eigen::Vector3f> positions;    // vertices, device frame, m                 (V)
  std::vector<Eigen::Vector3f> normals;      // outward unit normals                      (V)
  std::vector<std::uint32_t> indices;        // triangles, counter-clockwise seen from outside (3 F)
  void Append(const Mesh& other);
};
// clang-format on

// the k-sigma surface of N(mean, covariance): the unit sphere mapped through k * Sigma^(1/2)
// (via core::Principal3); flat directions are given a tiny thickness so normals stay defined
Mesh EllipsoidMesh(const Eigen::Vector3d& mean, const Eigen::Matrix3d& covariance, double k_sigma,
                   int rings = 14, int segments = 24);

Mesh SphereMesh(const Eigen::Vector3d& center, double radius, int rings = 12, int segments = 20);

// a tube around the polyline `mean` (T >= 2 points) whose cross-section at step i is the k-sigma
// ellipse of covariance i restricted to the plane normal to the path there. Rings are framed by
// parallel transport, so the tube does not twist; consecutive duplicate points are skipped.
Mesh TubeMesh(const std::vector<Eigen::Vector3d>& mean, const std::vector<Eigen::Matrix3d>& covariance,
              double k_sigma, int segments = 16);

// a shaft and a cone from tail to tip; empty when the arrow is shorter than 1e-6 m
Mesh ArrowMesh(const Eigen::Vector3d& tail, const Eigen::Vector3d& tip, double shaft_radius,
               int segments = 16);

// the 12 edges of an axis-aligned box as 24 line-list vertices
std::vector<Eigen::Vector3f> BoxEdges(const Eigen::Vector3d& min, const Eigen::Vector3d& max);

// the symmetric square root S = V diag(sigma) V^T of a covariance (S S = Sigma); with the
// smallest sigma raised to at least min_sigma
Eigen::Matrix3d CovarianceSqrt(const Eigen::Matrix3d& covariance, double min_sigma);

}  // namespace hst::ui
