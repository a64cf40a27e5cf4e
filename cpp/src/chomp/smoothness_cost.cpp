#include "legible/chomp/smoothness_cost.hpp"

#include <utility>

namespace legible {
namespace {

struct SmoothnessWorkspace : CostWorkspace {
  RowMatrix residuals;
};

}  // namespace

std::unique_ptr<CostWorkspace> SmoothnessCost::makeWorkspace() const {
  return std::make_unique<SmoothnessWorkspace>();
}

SmoothnessCost::SmoothnessCost(Metric metric, std::string name)
    : metric_(std::move(metric)), name_(std::move(name)) {
  if (!metric_.hasDifferencing())
    throw InvalidArgument("metric of a SmoothnessCost must be a finite-difference metric (velocity, "
                          "acceleration, jerk, their reweightings and sums)");
}

void SmoothnessCost::check(const Trajectory& trajectory) const {
  if (trajectory.rows() != metric_.trajectoryLength())
    throw InvalidArgument("trajectory must have " + std::to_string(metric_.trajectoryLength()) +
                          " rows for this smoothness cost, got " + std::to_string(trajectory.rows()));
  const Vector& w = metric_.jointWeights();
  if (w.size() > 0 && trajectory.cols() != w.size())
    throw InvalidArgument("trajectory must have " + std::to_string(w.size()) +
                          " columns (one per joint weight), got " + std::to_string(trajectory.cols()));
}

double SmoothnessCost::value(const Trajectory& trajectory, CostWorkspace& workspace) const {
  RowMatrix& residuals = workspaceAs<SmoothnessWorkspace>(workspace, "SmoothnessCost").residuals;
  check(trajectory);
  residuals.resize(metric_.differencingRows(), trajectory.cols());
  metric_.applyDifferencing(trajectory, residuals);
  const Vector& w = metric_.jointWeights();
  if (w.size() == 0) return 0.5 * residuals.squaredNorm();
  return 0.5 * (residuals.colwise().squaredNorm().transpose().array() * w.array()).sum();
}

double SmoothnessCost::valueAndGradient(const Trajectory& trajectory, Trajectory& gradient,
                                        CostWorkspace& workspace) const {
  const double c = value(trajectory, workspace);
  RowMatrix& residuals = static_cast<SmoothnessWorkspace&>(workspace).residuals;
  const Vector& w = metric_.jointWeights();
  if (w.size() > 0) residuals.array().rowwise() *= w.transpose().array();
  gradient.resize(trajectory.rows(), trajectory.cols());
  metric_.applyDifferencingTranspose(residuals, gradient);
  return c;
}

}  // namespace legible
