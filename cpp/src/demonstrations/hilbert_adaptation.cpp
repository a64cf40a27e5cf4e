#include "legible/demonstrations/hilbert_adaptation.hpp"

#include <string>

namespace legible {

Trajectory adapt(const Trajectory& demo, const Vector& start, const Vector& goal,
                 const TrajectoryNorm& norm) {
  Trajectory out;
  adaptInto(demo, start, goal, norm, out);
  return out;
}

void adaptInto(const Trajectory& demo, const Vector& start, const Vector& goal,
               const TrajectoryNorm& norm, Trajectory& out) {
  if (demo.rows() < 3)
    throw InvalidArgument("demo must have at least 3 waypoints (start, one free waypoint, goal), "
                          "got " + std::to_string(demo.rows()));
  norm.requireTrajectory(demo, "demo");
  const Eigen::Index n = demo.rows(), dof = demo.cols();
  requireVector(start, dof, "start");
  requireVector(goal, dof, "goal");
  const RowMatrix& g = norm.influence();
  out.resize(n, dof);
  const Eigen::RowVectorXd s_hat = start.transpose(), g_hat = goal.transpose();
  if (norm.freeTranslations()) {
    // Eq. 5.8: sigma_s^-1( sigma_s(xi_D) + M~^-1 e_N gamma ), gamma fixed by the goal.
    const Eigen::RowVectorXd delta = (g_hat - s_hat) - (demo.row(n - 1) - demo.row(0));
    const Eigen::RowVectorXd shift = s_hat - demo.row(0);
    if (norm.isGeneral()) {
      // Free scalar rows are waypoints 1..N-2, the constrained ones the goal's dof entries.
      const Vector change = g * delta.transpose();
      out = demo.rowwise() + shift;
      out.middleRows(1, n - 2) +=
          Eigen::Map<const RowMatrix>(change.data(), n - 2, dof);
    } else {
      out = demo.rowwise() + shift;
      out.middleRows(1, n - 2).noalias() += g.col(0) * delta;
    }
  } else {
    const Eigen::RowVectorXd ds = s_hat - demo.row(0), dg = g_hat - demo.row(n - 1);
    out = demo;
    if (norm.isGeneral()) {
      Vector change_in(2 * dof);
      change_in << ds.transpose(), dg.transpose();
      const Vector change = g * change_in;
      out.middleRows(1, n - 2) += Eigen::Map<const RowMatrix>(change.data(), n - 2, dof);
    } else {
      out.middleRows(1, n - 2).noalias() += g.col(0) * ds + g.col(1) * dg;
    }
  }
  out.row(0) = s_hat;
  out.row(n - 1) = g_hat;
}

}  // namespace legible
