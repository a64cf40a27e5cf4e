#include "legible/observer/observation_model.hpp"

namespace legible {

ConfigurationObservation::ConfigurationObservation(int dof) : dof_(dof) {
  if (dof < 1) throw InvalidArgument("dof must be >= 1, got " + std::to_string(dof));
}

void ConfigurationObservation::observe(const Eigen::Ref<const Vector>& q, ObservationScratch&,
                                       Eigen::Ref<Vector> y, Eigen::Ref<Vector> world,
                                       RowMatrix* jacobian) const {
  y = q;
  world = q;
  if (jacobian) jacobian->setIdentity(dof_, dof_);
}

}  // namespace legible
