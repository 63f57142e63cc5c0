#include "ui/scene_mesh.h"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>
#include <numbers>

#include "core/covariance_shape.h"
#include "core/error.h"

namespace hst::ui {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// index grid of a (rings + 1) x segments vertex lattice wrapped around in the segment direction;
// triangles face outward when ring r+1 is further along the axis than ring r and the segment
// angle turns counter-clockwise about that axis
void GridIndices(std::uint32_t base, int rings, int segments, std::vector<std::uint32_t>* out) {
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t a = base + r * segments + s;
      const std::uint32_t b = base + r * segments + (s + 1) % segments;
      const std::uint32_t c = base + (r + 1) * segments + s;
      const std::uint32_t d = base + (r + 1) * segments + (s + 1) % segments;
      out->insert(out->end(), {a, b, d, a, d, c});
    }
  }
}

Eigen::Vector3f F(const Eigen::Vector3d& v) { return v.cast<float>(); }

// any unit vector perpendicular to t
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& t) {
  const Eigen::Vector3d helper = std::abs(t.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return t.cross(helper).normalized();
}

}  // namespace

void Mesh::Append(const Mesh& other) {
  const auto base = static_cast<std::uint32_t>(positions.size());
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  for (std::uint32_t i : other.indices) indices.push_back(base + i);
}

Eigen::Matrix3d CovarianceSqrt(const Eigen::Matrix3d& covariance, double min_sigma) {
  const core::PrincipalAxes3 p = core::Principal3(covariance);
  const Eigen::Vector3d s = p.sigmas.cwiseMax(min_sigma);
  return p.axes * s.asDiagonal() * p.axes.transpose();
}

Mesh EllipsoidMesh(const Eigen::Vector3d& mean, const Eigen::Matrix3d& covariance, double k_sigma,
                   int rings, int segments) {
  HST_ASSERT(rings >= 2 && segments >= 3 && "an ellipsoid needs at least 2 rings and 3 segments");
  // a flat component still gets a visible, shadeable thickness: 1% of its largest axis
  const double largest = core::Principal3(covariance).sigmas(0);
  const Eigen::Matrix3d S = CovarianceSqrt(covariance, std::max(largest * 0.01, 1e-9));
  const Eigen::Matrix3d A = k_sigma * S;
  // normals of a linearly mapped surface transform with the inverse transpose (S is symmetric)
  const Eigen::Matrix3d N = S.inverse();
  Mesh m;
  // poles are rings too (degenerate quads there are harmless and keep one index scheme)
  for (int r = 0; r <= rings; ++r) {
    const double theta = std::numbers::pi * r / rings;  // from the -z pole to the +z pole
    for (int s = 0; s < segments; ++s) {
      const double phi = kTwoPi * s / segments;
      const Eigen::Vector3d u(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta));
      m.positions.push_back(F(mean + A * u));
      m.normals.push_back(F((N * u).normalized()));
    }
  }
  GridIndices(0, rings, segments, &m.indices);
  return m;
}

Mesh SphereMesh(const Eigen::Vector3d& center, double radius, int rings, int segments) {
  return EllipsoidMesh(center, Eigen::Matrix3d::Identity() * radius * radius, 1.0, rings, segments);
}

Mesh TubeMesh(const std::vector<Eigen::Vector3d>& mean, const std::vector<Eigen::Matrix3d>& covariance,
              double k_sigma, int segments) {
  HST_ASSERT(mean.size() == covariance.size() && "one covariance per tube step");
  HST_ASSERT(segments >= 3 && "a tube needs at least 3 segments");
  Mesh m;
  // drop steps that do not move: they have no direction
  std::vector<size_t> steps;
  for (size_t i = 0; i < mean.size(); ++i)
    if (steps.empty() || (mean[i] - mean[steps.back()]).norm() > 1e-9) steps.push_back(i);
  if (steps.size() < 2) return m;

  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < steps.size(); ++k) {
    const Eigen::Vector3d& p = mean[steps[k]];
    // tangent by central differences (one-sided at the ends)
    const Eigen::Vector3d& prev = mean[steps[k == 0 ? 0 : k - 1]];
    const Eigen::Vector3d& next = mean[steps[k + 1 == steps.size() ? k : k + 1]];
    const Eigen::Vector3d t = (next - prev).normalized();
    // parallel transport of the previous frame's u onto the plane normal to t
    u = (k == 0) ? Perpendicular(t) : (u - u.dot(t) * t);
    if (u.norm() < 1e-9) u = Perpendicular(t);
    u.normalize();
    const Eigen::Vector3d v = t.cross(u);
    // the covariance restricted to span(u, v) and its symmetric square root (continuous in the
    // covariance, so rings do not flip like eigenvectors can)
    Eigen::Matrix<double, 3, 2> B;
    B << u, v;
    const Eigen::Matrix2d C = B.transpose() * covariance[steps[k]] * B;
    const core::PrincipalAxes2 pa = core::Principal2(C);
    const Eigen::Vector2d sig = pa.sigmas.cwiseMax(std::max(pa.sigmas(0) * 0.01, 1e-9));
    const Eigen::Matrix2d S = pa.axes * sig.asDiagonal() * pa.axes.transpose();
    const Eigen::Matrix2d Sinv = pa.axes * sig.cwiseInverse().asDiagonal() * pa.axes.transpose();
    for (int s = 0; s < segments; ++s) {
      const double a = kTwoPi * s / segments;
      const Eigen::Vector2d c(std::cos(a), std::sin(a));
      m.positions.push_back(F(p + k_sigma * B * (S * c)));
      m.normals.push_back(F((B * (Sinv * c)).normalized()));
    }
  }
  GridIndices(0, static_cast<int>(steps.size()) - 1, segments, &m.indices);
  return m;
}

Mesh ArrowMesh(const Eigen::Vector3d& tail, const Eigen::Vector3d& tip, double shaft_radius, int segments) {
  Mesh m;
  const Eigen::Vector3d d = tip - tail;
  const double length = d.norm();
  if (length < 1e-6) return m;
  const Eigen::Vector3d t = d / length;
  const Eigen::Vector3d u = Perpendicular(t);
  const Eigen::Vector3d v = t.cross(u);
  // the head is at most a third of the arrow
  const double head_length = std::min(length / 3.0, 8.0 * shaft_radius);
  const double head_radius = 2.5 * shaft_radius;
  const Eigen::Vector3d neck = tip - head_length * t;
  const double slope = head_radius / head_length;  // cone normal tilt
  const auto ring = [&](const Eigen::Vector3d& centre, double radius, double normal_tilt) {
    for (int s = 0; s < segments; ++s) {
      const double a = kTwoPi * s / segments;
      const Eigen::Vector3d radial = std::cos(a) * u + std::sin(a) * v;
      m.positions.push_back(F(centre + radius * radial));
      m.normals.push_back(F((radial + normal_tilt * t).normalized()));
    }
  };
  // shaft: two rings; cone: its base ring and a ring collapsed at the tip
  ring(tail, shaft_radius, 0.0);
  ring(neck, shaft_radius, 0.0);
  GridIndices(0, 1, segments, &m.indices);
  const auto cone = static_cast<std::uint32_t>(m.positions.size());
  ring(neck, head_radius, slope);
  ring(tip, 0.0, slope);
  GridIndices(cone, 1, segments, &m.indices);
  // flat disc under the cone, facing back along the shaft (its own vertices: its own normal)
  const auto disc_centre = static_cast<std::uint32_t>(m.positions.size());
  m.positions.push_back(F(neck));
  m.normals.push_back(F(-t));
  for (int s = 0; s < segments; ++s) {
    m.positions.push_back(m.positions[cone + s]);
    m.normals.push_back(F(-t));
  }
  for (int s = 0; s < segments; ++s) {
    const std::uint32_t a = disc_centre + 1 + s, b = disc_centre + 1 + (s + 1) % segments;
    m.indices.insert(m.indices.end(), {disc_centre, b, a});
  }
  return m;
}

std::vector<Eigen::Vector3f> BoxEdges(const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  std::vector<Eigen::Vector3f> lines;
  const auto corner = [&](int i) {
    return Eigen::Vector3f(static_cast<float>((i & 1) ? max.x() : min.x()),
                           static_cast<float>((i & 2) ? max.y() : min.y()),
                           static_cast<float>((i & 4) ? max.z() : min.z()));
  };
  // an edge joins corners that differ in exactly one coordinate bit
  for (int i = 0; i < 8; ++i)
    for (int bit = 1; bit < 8; bit <<= 1)
      if (!(i & bit)) {
        lines.push_back(corner(i));
        lines.push_back(corner(i | bit));
      }
  return lines;
}

}  // namespace hst::ui
