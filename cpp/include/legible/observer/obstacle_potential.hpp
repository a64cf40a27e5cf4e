// ObstaclePotential: the obstacle term an observer expects the robot to respect (thesis
// Fig. 6.8, C' = C + U_obs), as one Gaussian bump per obstacle in the observed space,
//     u(y) = weight * sum_k exp(-||y - c_k||^2 / (2 r_k^2)),
// centre c_k, radius r_k. A bump rather than CHOMP's hinge on a distance field because the
// observer's inference integrates over paths: Laplace's method (Eq. 3.16) needs u smooth with
// bounded curvature (its second and third derivatives are analytic here), and the exact
// soft-value-iteration comparison needs u everywhere on its grid. The bump's largest negative
// curvature is weight / r^2 (at its centre): the completions' Hessian stays positive definite
// while that is below about pi^2 min(C_W) (the stiffness of the slowest path mode), which the
// Laplace inference checks where it matters, at the optimum.
#pragma once

#include <vector>

#include "legible/observer/observation_model.hpp"
#include "legible/observer/observer_potential.hpp"
#include "legible/world/scene.hpp"

namespace legible {

class ObstaclePotential : public ObserverPotential {
 public:
  /// `centres` (n_obstacles >= 1, dim), `radii` n_obstacles entries > 0, `weight` >= 0, all
  /// finite. Throws InvalidArgument naming the argument otherwise.
  ObstaclePotential(const RowMatrix& centres, const Vector& radii, double weight);
  int dim() const override { return static_cast<int>(centres_.cols()); }
  double value(const Vector& y, Vector* gradient, Eigen::MatrixXd* hessian) const override;
  Eigen::MatrixXd hessianDerivative(const Vector& y, const Vector& v) const override;
  /// The obstacles of a scene as the observer sees them: one bump per object, centred on its
  /// axis-aligned bounding box with the box's bounding-sphere radius, in the observed space of
  /// `space` when that holds world positions: an end-effector observer without extra joints,
  /// a 3-D point robot's configuration, or the x-y plane of a planar point robot's
  /// configuration. Throws InvalidArgument for an empty scene or another space (a camera's
  /// image plane, extra joints, an arm's joint space: give (centre, radius) pairs there).
  static std::shared_ptr<ObstaclePotential> fromScene(const Scene& scene, double weight,
                                                      const ObservationModel& space);
  const RowMatrix& centres() const { return centres_; }
  const Vector& radii() const { return radii_; }
  double weight() const { return weight_; }

 private:
  RowMatrix centres_;
  Vector radii_;
  double weight_;
};

}  // namespace legible
