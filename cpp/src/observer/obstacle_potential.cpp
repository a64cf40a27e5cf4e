#include "legible/observer/obstacle_potential.hpp"

#include <cmath>

#include <fcl/narrowphase/collision_object.h>

namespace legible {

ObstaclePotential::ObstaclePotential(const RowMatrix& centres, const Vector& radii, double weight)
    : centres_(centres), radii_(radii), weight_(weight) {
  if (centres.rows() == 0 || centres.cols() == 0)
    throw InvalidArgument("obstacles must contain at least one (centre, radius), got none");
  requireFinite(centres, "obstacle centres");
  requireVector(radii, static_cast<int>(centres.rows()), "obstacle radii");
  if ((radii.array() <= 0.0).any()) throw InvalidArgument("obstacle radii must be > 0");
  if (!(weight >= 0.0) || !std::isfinite(weight))
    throw InvalidArgument("obstacle_weight must be a finite number >= 0, got " + std::to_string(weight));
}

std::shared_ptr<ObstaclePotential> ObstaclePotential::fromScene(const Scene& scene, double weight,
                                                                const ObservationModel& space) {
  if (scene.empty()) throw InvalidArgument("obstacles scene has no objects");
  const int dim = space.observedDim();
  const bool world = space.space() == "end_effector" ? dim == 3
                                                     : space.space() == "configuration" && (dim == 2 || dim == 3);
  if (!world)
    throw InvalidArgument("obstacles from a scene need an observed space of world positions (an end-effector "
                          "observer without extra joints, a point robot's configuration); this '" + space.space() +
                          "' observer's is not: give (centre, radius) pairs in its observed space instead");
  const auto& objects = scene.objects();
  RowMatrix centres(static_cast<Eigen::Index>(objects.size()), dim);
  Vector radii(static_cast<Eigen::Index>(objects.size()));
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const auto& aabb = objects[k].fcl_object->getAABB();
    const Eigen::Vector3d lo = aabb.min_, hi = aabb.max_;
    const Eigen::Vector3d c = 0.5 * (lo + hi);
    const Eigen::Index r = static_cast<Eigen::Index>(k);
    centres.row(r) = c.head(dim).transpose();
    radii(r) = 0.5 * (hi - lo).head(dim).norm();
  }
  return std::make_shared<ObstaclePotential>(centres, radii, weight);
}

// Per bump b = weight exp(-|r|^2 / (2 s^2)), r = y - c:
//   grad = -b r / s^2,  hess = b (r r^T / s^4 - I / s^2),
//   d hess [v] = (grad . v) (r r^T / s^4 - I / s^2) + b (v r^T + r v^T) / s^4.
double ObstaclePotential::value(const Vector& y, Vector* gradient, Eigen::MatrixXd* hessian) const {
  const int d = dim();
  if (gradient) gradient->setZero(d);
  if (hessian) hessian->setZero(d, d);
  double u = 0.0;
  for (Eigen::Index k = 0; k < centres_.rows(); ++k) {
    const Vector r = y - centres_.row(k).transpose();
    const double s2 = radii_(k) * radii_(k);
    const double b = weight_ * std::exp(-0.5 * r.squaredNorm() / s2);
    u += b;
    if (gradient) *gradient -= (b / s2) * r;
    if (hessian) {
      *hessian += (b / (s2 * s2)) * (r * r.transpose());
      hessian->diagonal().array() -= b / s2;
    }
  }
  return u;
}

Eigen::MatrixXd ObstaclePotential::hessianDerivative(const Vector& y, const Vector& v) const {
  const int d = dim();
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(d, d);
  for (Eigen::Index k = 0; k < centres_.rows(); ++k) {
    const Vector r = y - centres_.row(k).transpose();
    const double s2 = radii_(k) * radii_(k);
    const double b = weight_ * std::exp(-0.5 * r.squaredNorm() / s2);
    const double gv = -(b / s2) * r.dot(v);
    Eigen::MatrixXd m = (r * r.transpose()) / (s2 * s2);
    m.diagonal().array() -= 1.0 / s2;
    out += gv * m + (b / (s2 * s2)) * (v * r.transpose() + r * v.transpose());
  }
  return out;
}

}  // namespace legible
