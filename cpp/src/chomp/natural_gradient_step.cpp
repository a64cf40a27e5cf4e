#include "legible/chomp/natural_gradient_step.hpp"

namespace legible {

void NaturalGradientStep::step(const StepContext& c, Trajectory& delta, StepWorkspace&) const {
  const int n = c.last_free - c.first_free + 1;
  if (n != c.metric.size())
    throw InvalidArgument("metric size " + std::to_string(c.metric.size()) +
                          " does not match the free rows " + std::to_string(n));
  delta.setZero(c.trajectory.rows(), c.trajectory.cols());
  auto free = delta.middleRows(c.first_free, n);
  free = (-1.0 / c.eta) * c.gradient.middleRows(c.first_free, n);
  c.metric.solveInPlace(free);
}

}  // namespace legible
