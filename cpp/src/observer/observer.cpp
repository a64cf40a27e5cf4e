#include "legible/observer/observer.hpp"

#include "legible/observer/closed_form_inference.hpp"
#include "legible/observer/laplace_inference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace legible {
namespace {

std::string shape(Eigen::Index r, Eigen::Index c) {
  return "(" + std::to_string(r) + ", " + std::to_string(c) + ")";
}

// Observes every waypoint into ws.y / ws.world (and Jacobians) and fills ws.source.
void observeAll(const Observer& obs, const std::vector<Occluder>& occluders,
                const Trajectory& traj, ObserverWorkspace& ws, bool with_jacobians) {
  const ObservationModel& model = obs.model();
  const int n = static_cast<int>(traj.rows());
  const int m = model.observedDim();
  const int w = model.worldDim();
  if (ws.rows != n || ws.y.cols() != m || ws.p.cols() != obs.numGoals()) {
    ws.y.resize(n, m);
    ws.world.resize(n, w);
    ws.log_p.resize(n, obs.numGoals());
    ws.p.resize(n, obs.numGoals());
    ws.ds.resize(n, obs.numGoals());
    ws.d2.resize(n, obs.numGoals());
    ws.dy.resize(n, m);
    ws.scores.resize(obs.numGoals());
    ws.source.assign(n, 0);
    ws.jacobian.clear();
    ws.rows = n;
  }
  if (!ws.scratch) ws.scratch = model.makeScratch();
  const bool need_jac = with_jacobians && !model.isIdentity();
  if (need_jac && static_cast<int>(ws.jacobian.size()) != n) ws.jacobian.assign(n, RowMatrix());
  if (model.isIdentity()) {
    ws.y = traj;
    ws.world = traj;
  } else {
    Vector y(m), world(w);
    for (int i = 0; i < n; ++i) {
      model.observe(traj.row(i).transpose(), *ws.scratch, y, world, need_jac ? &ws.jacobian[i] : nullptr);
      ws.y.row(i) = y.transpose();
      ws.world.row(i) = world.transpose();
    }
  }
  ws.source[0] = 0;  // the observer knows where the robot starts
  for (int i = 1; i < n; ++i) {
    bool hidden = false;
    for (const Occluder& box : occluders)
      if (box.contains(ws.world.row(i).transpose())) { hidden = true; break; }
    ws.source[i] = hidden ? ws.source[i - 1] : i;
  }
}

}  // namespace

bool Occluder::contains(const Eigen::Ref<const Vector>& p) const {
  return (p.array() >= lower.array()).all() && (p.array() <= upper.array()).all();
}

Observer::Observer(const RowMatrix& goals, ObservationModelPtr model, ObserverOptions options)
    : user_goals_(goals), model_(std::move(model)), occluders_(std::move(options.occluders)),
      weighting_(std::move(options.weighting)), potential_(std::move(options.potential)) {
  if (!model_) throw InvalidArgument("observer needs an observation model (space)");
  const int gd = model_->goalDim();
  const int m = model_->observedDim();
  if (goals.rows() == 0) throw InvalidArgument("goals must contain at least one goal, got none");
  if (goals.cols() != gd)
    throw InvalidArgument("goals must have shape (n_goals, " + std::to_string(gd) + ") for a " +
                          model_->space() + " observer, got " + shape(goals.rows(), goals.cols()));
  requireFinite(goals, "goals");
  const Eigen::Index k = goals.rows();
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = a + 1; b < k; ++b) {
      const double scale = std::max({1e-300, goals.row(a).lpNorm<Eigen::Infinity>(),
                                     goals.row(b).lpNorm<Eigen::Infinity>()});
      if ((goals.row(a) - goals.row(b)).lpNorm<Eigen::Infinity>() <= 1e-12 * scale)
        throw InvalidArgument("goals must be distinct: goals " + std::to_string(a) + " and " +
                              std::to_string(b) + " are the same");
    }
  goals_.resize(k, m);
  for (Eigen::Index a = 0; a < k; ++a) goals_.row(a) = model_->goalToObserved(goals.row(a).transpose()).transpose();

  if (options.prior.size() == 0) {
    prior_ = Vector::Constant(k, 1.0 / static_cast<double>(k));
  } else {
    requireVector(options.prior, k, "prior");
    if ((options.prior.array() <= 0.0).any()) throw InvalidArgument("prior entries must be > 0");
    // Scale by the largest entry first: the sum of entries near 1e308 overflows.
    const Vector scaled = options.prior / options.prior.maxCoeff();
    prior_ = scaled / scaled.sum();
    if (!prior_.allFinite() || (prior_.array() <= 0.0).any())
      throw InvalidArgument("prior entries must be positive and within a factor 1e300 of each other");
  }
  log_prior_ = prior_.array().log();
  if (options.weights.size() == 0) {
    weights_ = Vector::Ones(m);
  } else {
    requireVector(options.weights, m, "weights");
    if ((options.weights.array() <= 0.0).any()) throw InvalidArgument("weights entries must be > 0");
    weights_ = options.weights;
  }
  const int w = model_->worldDim();
  for (std::size_t b = 0; b < occluders_.size(); ++b) {
    const Occluder& box = occluders_[b];
    const std::string arg = "occluders[" + std::to_string(b) + "]";
    requireVector(box.lower, w, arg + " lower corner");
    requireVector(box.upper, w, arg + " upper corner");
    if ((box.lower.array() > box.upper.array()).any())
      throw InvalidArgument(arg + " must have lower <= upper in every dimension");
  }
  if (potential_ && potential_->dim() != m)
    throw InvalidArgument("obstacles must live in the observed space of " + std::to_string(m) +
                          " dimensions, got " + std::to_string(potential_->dim()));
  if (options.inference)
    inference_ = options.inference->clone();
  else if (potential_)
    inference_ = std::make_shared<LaplaceInference>();
  else
    inference_ = std::make_shared<ClosedFormInference>();
  inference_->check(*this);
}

void Observer::checkTrajectory(const Trajectory& trajectory, const std::string& arg) const {
  if (trajectory.rows() < 2 || trajectory.cols() != configurationDim())
    throw InvalidArgument(arg + " must have shape (N >= 2, " + std::to_string(configurationDim()) +
                          "), got " + shape(trajectory.rows(), trajectory.cols()));
  requireFinite(trajectory, arg);
}

void Observer::checkGoalIndex(int index, const std::string& arg) const {
  if (index < 0 || index >= numGoals())
    throw InvalidArgument(arg + " must be in [0, " + std::to_string(numGoals()) + "), got " +
                          std::to_string(index));
}

void Observer::infer(const Trajectory& traj, ObserverWorkspace& ws, bool with_jacobians) const {
  checkTrajectory(traj);
  observeAll(*this, occluders_, traj, ws, with_jacobians);
  // d2(i, g) = ||G - y_i||_W^2 for all waypoints at once (column-wise, vectorised): the closed
  // form's value function and every inference's t = 1 limit.
  for (int g = 0; g < numGoals(); ++g)
    ws.d2.col(g) = ((ws.y.rowwise() - goals_.row(g)).array().square().rowwise() * weights_.transpose().array())
                       .rowwise().sum().matrix();
  inference_->infer(*this, ws, with_jacobians);
}

void Observer::backpropagate(const Trajectory& traj, ObserverWorkspace& ws, const RowMatrix& dlogp,
                             Trajectory& gradient) const {
  if (!inference_->hasGradient()) inference_->backpropagate(*this, ws);  // throws, naming the inference
  const int n = static_cast<int>(traj.rows());
  scoreAdjoint(dlogp, ws);
  ws.dy.setZero();
  inference_->backpropagate(*this, ws);
  gradient.resize(n, configurationDim());
  if (model_->isIdentity()) {
    gradient = ws.dy;
  } else {
    for (int i = 0; i < n; ++i) gradient.row(i) = ws.dy.row(i) * ws.jacobian[i];
  }
  if (!gradient.allFinite())
    throw InvalidArgument("the observer's gradient overflows for these goals, weights and trajectory (rescale them)");
}

RowMatrix Observer::logGoalProbabilities(const Trajectory& trajectory) const {
  ObserverWorkspace ws;
  infer(trajectory, ws, false);
  return ws.log_p;
}

RowMatrix Observer::goalProbabilities(const Trajectory& trajectory) const {
  ObserverWorkspace ws;
  infer(trajectory, ws, false);
  return ws.p;
}

double Observer::cost(const Trajectory& trajectory) const {
  checkTrajectory(trajectory);
  ObserverWorkspace ws;
  observeAll(*this, {}, trajectory, ws, false);
  const double inv_dt = static_cast<double>(trajectory.rows() - 1);
  double c = 0.0;
  for (Eigen::Index i = 0; i + 1 < trajectory.rows(); ++i)
    c += ((ws.y.row(i + 1) - ws.y.row(i)).array().square() * weights_.transpose().array()).sum();
  c *= 0.5 * inv_dt;
  if (potential_)
    for (Eigen::Index i = 1; i + 1 < trajectory.rows(); ++i)
      c += potential_->value(ws.y.row(i).transpose(), nullptr, nullptr) / inv_dt;
  if (!std::isfinite(c))
    throw InvalidArgument("the observer's cost C overflows for this trajectory and these weights (rescale them)");
  return c;
}

double Observer::costAndGradient(const Trajectory& trajectory, ObserverWorkspace& ws,
                                 Trajectory& gradient) const {
  checkTrajectory(trajectory);
  observeAll(*this, {}, trajectory, ws, true);
  const int n = static_cast<int>(trajectory.rows());
  const double inv_dt = static_cast<double>(n - 1);
  double c = 0.0;
  ws.dy.setZero();
  for (int i = 0; i + 1 < n; ++i) {
    const auto d = ((ws.y.row(i + 1) - ws.y.row(i)).array() * weights_.transpose().array()).matrix();
    c += (d.array() * (ws.y.row(i + 1) - ws.y.row(i)).array()).sum();
    ws.dy.row(i + 1) += inv_dt * d;
    ws.dy.row(i) -= inv_dt * d;
  }
  c = 0.5 * c * inv_dt;
  if (potential_) {
    Vector gu;
    for (int i = 1; i + 1 < n; ++i) {
      c += potential_->value(ws.y.row(i).transpose(), &gu, nullptr) / inv_dt;
      ws.dy.row(i) += gu.transpose() / inv_dt;
    }
  }
  gradient.resize(n, configurationDim());
  if (model_->isIdentity()) {
    gradient = ws.dy;
  } else {
    for (int i = 0; i < n; ++i) gradient.row(i) = ws.dy.row(i) * ws.jacobian[i];
  }
  return c;
}

double Observer::valueFunction(const Vector& y, int goal, double t) const {
  checkGoalIndex(goal, "goal");
  requireVector(y, observedDim(), "y");
  if (!(t >= 0.0 && t < 1.0)) throw InvalidArgument("t must be in [0, 1), got " + std::to_string(t));
  return 0.5 * ((goals_.row(goal).transpose() - y).array().square() * weights_.array()).sum() / (1.0 - t);
}

RowMatrix Observer::observedPoints(const Trajectory& trajectory) const {
  checkTrajectory(trajectory);
  ObserverWorkspace ws;
  observeAll(*this, {}, trajectory, ws, false);
  return ws.y;
}

std::vector<bool> Observer::visibility(const Trajectory& trajectory) const {
  checkTrajectory(trajectory);
  ObserverWorkspace ws;
  observeAll(*this, occluders_, trajectory, ws, false);
  std::vector<bool> visible(trajectory.rows());
  for (std::size_t i = 0; i < visible.size(); ++i) visible[i] = ws.source[i] == static_cast<int>(i);
  return visible;
}

double legibilityScore(const Observer& observer, const Trajectory& trajectory, int goal_index,
                       const TimeWeighting& weighting) {
  observer.checkGoalIndex(goal_index);
  const RowMatrix p = observer.goalProbabilities(trajectory);
  return weighting.normalized(static_cast<int>(p.rows())).dot(p.col(goal_index));
}

double firstConfidentTime(const Observer& observer, const Trajectory& trajectory, int goal_index,
                          double threshold) {
  observer.checkGoalIndex(goal_index);
  const RowMatrix p = observer.goalProbabilities(trajectory);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    if (p(i, goal_index) > threshold) return static_cast<double>(i) / (p.rows() - 1);
  return -1.0;
}

}  // namespace legible
