#include "legible/teleop/goal_predictor.hpp"

#include <cmath>
#include <limits>

namespace legible::teleop {

ObserverGoalPredictor::ObserverGoalPredictor(ObserverPtr observer) : observer_(std::move(observer)) {
  if (!observer_) throw InvalidArgument("observer must not be null");
  const ObservationModel& model = observer_->model();
  scratch_ = model.makeScratch();
  y_start_.resize(model.observedDim());
  y_.resize(model.observedDim());
  world_.resize(model.worldDim());
  log_prior_ = observer_->prior().array().log();
}

void ObserverGoalPredictor::predict(const Eigen::Ref<const Vector>& start, const Eigen::Ref<const Vector>& current,
                                    double t, Eigen::Ref<Vector> probabilities) {
  if (!(t >= 0.0 && t < 1.0)) throw InvalidArgument("t must be in [0, 1), got " + std::to_string(t));
  const ObservationModel& model = observer_->model();
  model.observe(start, *scratch_, y_start_, world_, nullptr);
  model.observe(current, *scratch_, y_, world_, nullptr);
  const int n = numGoals();
  for (int g = 0; g < n; ++g)
    probabilities[g] = log_prior_[g] + observer_->valueFunction(y_start_, g, 0.0) - observer_->valueFunction(y_, g, t);
  const double top = probabilities.maxCoeff();
  probabilities = (probabilities.array() - top).exp();
  probabilities /= probabilities.sum();
}

AmnesicGoalPredictor::AmnesicGoalPredictor(RobotModelPtr robot, const RowMatrix& goal_positions, int tip)
    : robot_(std::move(robot)), goals_(goal_positions), tip_(tip), data_(robot_ ? *robot_ : throw InvalidArgument("robot must not be null")) {
  if (goals_.rows() < 1 || goals_.cols() != 3)
    throw InvalidArgument("goal_positions must have shape (n_goals >= 1, 3), got (" + std::to_string(goals_.rows()) +
                          ", " + std::to_string(goals_.cols()) + ")");
  requireFinite(goals_, "goal_positions");
  if (tip_ < 0) tip_ = robot_->tips().front();
  if (tip_ >= robot_->numLinks()) throw InvalidArgument("tip must be a link index below " + std::to_string(robot_->numLinks()));
}

void AmnesicGoalPredictor::predict(const Eigen::Ref<const Vector>&, const Eigen::Ref<const Vector>& current, double,
                                   Eigen::Ref<Vector> probabilities) {
  forwardKinematics(*robot_, data_, current);
  const Eigen::Vector3d x = data_.link_poses[tip_].translation();
  const Vector d2 = (goals_.rowwise() - x.transpose()).rowwise().squaredNorm();
  const double best = d2.minCoeff();
  for (int g = 0; g < numGoals(); ++g) probabilities[g] = d2[g] <= best * (1.0 + 1e-12) ? 1.0 : 0.0;
  probabilities /= probabilities.sum();
}

KnownGoalPredictor::KnownGoalPredictor(int n_goals, int goal, int dof) : n_goals_(n_goals), goal_(goal), dof_(dof) {
  if (n_goals < 1) throw InvalidArgument("n_goals must be >= 1, got " + std::to_string(n_goals));
  if (goal < 0 || goal >= n_goals)
    throw InvalidArgument("goal must be in [0, " + std::to_string(n_goals) + "), got " + std::to_string(goal));
  if (dof < 1) throw InvalidArgument("dof must be >= 1, got " + std::to_string(dof));
}

void KnownGoalPredictor::predict(const Eigen::Ref<const Vector>&, const Eigen::Ref<const Vector>&, double,
                                 Eigen::Ref<Vector> probabilities) {
  probabilities.setZero();
  probabilities[goal_] = 1.0;
}

}  // namespace legible::teleop
