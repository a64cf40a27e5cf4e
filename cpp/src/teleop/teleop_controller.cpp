#include "legible/teleop/teleop_controller.hpp"

#include <chrono>
#include <cmath>
#include <thread>

namespace legible::teleop {
namespace {

void positive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v)) throw InvalidArgument(std::string(name) + " must be finite and > 0, got " + std::to_string(v));
}

std::string shape(const RowMatrix& m) {
  return "(" + std::to_string(m.rows()) + ", " + std::to_string(m.cols()) + ")";
}

}  // namespace

void validate(const TeleopOptions& o) {
  positive(o.rate_hz, "rate_hz");
  positive(o.max_joint_speed, "max_joint_speed");
  positive(o.confidence_distance, "confidence_distance");
  positive(o.horizon, "horizon");
  positive(o.collision_resolution, "collision_resolution");
  if (!(o.max_time_fraction >= 0.0 && o.max_time_fraction < 1.0))
    throw InvalidArgument("max_time_fraction must be in [0, 1), got " + std::to_string(o.max_time_fraction));
}

TeleopController::TeleopController(RobotModelPtr robot, ScenePtr scene, const RowMatrix& goal_configurations,
                                   GoalPredictorPtr predictor, ArbitrationPtr arbitration, TeleopOptions options,
                                   const RowMatrix& goal_positions)
    : robot_(std::move(robot)),
      scene_(std::move(scene)),
      goal_q_(goal_configurations),
      predictor_(std::move(predictor)),
      arbitration_(std::move(arbitration)),
      options_(options),
      data_(robot_ ? *robot_ : throw InvalidArgument("robot must not be null")) {
  if (!predictor_) throw InvalidArgument("predictor must not be null");
  if (!arbitration_) throw InvalidArgument("arbitration must not be null");
  validate(options_);
  const int dof = robot_->dof();
  if (goal_q_.rows() < 1 || goal_q_.cols() != dof)
    throw InvalidArgument("goal_configurations must have shape (n_goals >= 1, " + std::to_string(dof) + "), got " + shape(goal_q_));
  for (int g = 0; g < goal_q_.rows(); ++g)
    robot_->checkConfiguration(goal_q_.row(g).transpose(), "goal_configurations[" + std::to_string(g) + "]", true);
  if (predictor_->numGoals() != goal_q_.rows())
    throw InvalidArgument("predictor has " + std::to_string(predictor_->numGoals()) + " goals but goal_configurations has " +
                          std::to_string(goal_q_.rows()));
  if (predictor_->configurationDim() != dof)
    throw InvalidArgument("predictor reads " + std::to_string(predictor_->configurationDim()) +
                          "-entry configurations but the robot has dof " + std::to_string(dof));
  if (goal_positions.size() == 0) {
    goal_x_.resize(goal_q_.rows(), 3);
    for (int g = 0; g < goal_q_.rows(); ++g) goal_x_.row(g) = tipPosition(goal_q_.row(g).transpose()).transpose();
  } else {
    if (goal_positions.rows() != goal_q_.rows() || goal_positions.cols() != 3)
      throw InvalidArgument("goal_positions must have shape (" + std::to_string(goal_q_.rows()) + ", 3), got " + shape(goal_positions));
    requireFinite(goal_positions, "goal_positions");
    goal_x_ = goal_positions;
  }
  if (scene_) checker_.emplace(robot_, scene_);
  lower_ = robot_->lowerLimits();
  upper_ = robot_->upperLimits();
  step_limit_ = options_.max_joint_speed / options_.rate_hz;
  report_.q.resize(dof);
  report_.u.resize(dof);
  report_.p.resize(dof);
  report_.step.resize(dof);
  report_.probabilities.resize(goal_q_.rows());
  q_.resize(dof);
  start_.resize(dof);
}

Eigen::Vector3d TeleopController::tipPosition(const Eigen::Ref<const Vector>& q) {
  forwardKinematics(*robot_, data_, q);
  return data_.link_poses[robot_->tips().front()].translation();
}

void TeleopController::reset(const Eigen::Ref<const Vector>& start, const std::optional<Vector>& user_start) {
  robot_->checkConfiguration(start, "start", true);
  if (user_start) requireVector(*user_start, robot_->dof(), "user_start");
  if (checker_ && checker_->inCollision(start)) throw InvalidArgument("start is in collision");
  q_ = start;
  start_ = user_start ? *user_start : Vector(start);
  time_ = 0.0;
  started_ = true;
}

void TeleopController::clipStep(Eigen::Ref<Vector> v) const {
  const double largest = v.cwiseAbs().maxCoeff();
  if (largest > step_limit_) v *= step_limit_ / largest;
}

const TickReport& TeleopController::tick(const Eigen::Ref<const Vector>& user_input) {
  if (!started_) throw PlanningError("TeleopController::tick before reset(start)");
  requireVector(user_input, robot_->dof(), "user_input");
  TickReport& r = report_;
  const double t = std::min(options_.max_time_fraction, time_ / options_.horizon);
  predictor_->predict(start_, user_input, t, r.probabilities);
  r.probabilities.maxCoeff(&r.predicted_goal);
  r.p = goal_q_.row(r.predicted_goal).transpose() - q_;
  clipStep(r.p);
  r.u = user_input - q_;
  clipStep(r.u);
  if (options_.confidence == ConfidenceKind::Distance) {
    const double d = (tipPosition(q_) - goal_x_.row(r.predicted_goal).transpose()).norm();
    r.confidence = distanceConfidence(d, options_.confidence_distance);
  } else {
    r.confidence = std::clamp(r.probabilities[r.predicted_goal], 0.0, 1.0);
  }
  r.alpha = arbitration_->alpha(r.confidence);
  r.step = (1.0 - r.alpha) * r.u + r.alpha * r.p;
  r.q = (q_ + r.step).cwiseMax(lower_).cwiseMin(upper_);
  r.blocked = false;
  if (checker_ && (r.q - q_).cwiseAbs().maxCoeff() > 0.0)
    r.blocked = !checker_->checkSegment(q_, r.q, options_.collision_resolution).collision_free;
  if (r.blocked) r.q = q_;
  r.step = r.q - q_;
  q_ = r.q;
  time_ += 1.0 / options_.rate_hz;
  r.time = time_;
  return r;
}

LoopLog runFixedRate(TeleopController& controller, const std::function<Vector(const TickReport*)>& input, int ticks,
                     bool realtime, const std::function<bool(const TickReport&)>& stop) {
  if (ticks < 1) throw InvalidArgument("ticks must be >= 1, got " + std::to_string(ticks));
  if (!input) throw InvalidArgument("input must be a function");
  const int dof = controller.robot().dof();
  LoopLog log;
  log.q.resize(ticks + 1, dof);
  log.inputs.resize(ticks, dof);
  log.alpha.resize(ticks);
  log.confidence.resize(ticks);
  log.compute_us.resize(ticks);
  log.predicted_goal.reserve(ticks);
  log.blocked.reserve(ticks);
  log.q.row(0) = controller.configuration().transpose();
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / controller.options().rate_hz));
  auto next = Clock::now() + period;
  const TickReport* last = nullptr;
  int k = 0;
  for (; k < ticks; ++k) {
    const Vector u = input(last);
    const auto begin = Clock::now();
    last = &controller.tick(u);
    const auto end = Clock::now();
    log.compute_us[k] = std::chrono::duration<double, std::micro>(end - begin).count();
    log.inputs.row(k) = u.transpose();
    log.q.row(k + 1) = last->q.transpose();
    log.alpha[k] = last->alpha;
    log.confidence[k] = last->confidence;
    log.predicted_goal.push_back(last->predicted_goal);
    log.blocked.push_back(last->blocked);
    if (realtime) {
      if (end > next) ++log.overruns;
      std::this_thread::sleep_until(next);
      next += period;
    }
    if (stop && stop(*last)) { ++k; break; }
  }
  log.ticks = k;
  log.q.conservativeResize(k + 1, dof);
  log.inputs.conservativeResize(k, dof);
  log.alpha.conservativeResize(k);
  log.confidence.conservativeResize(k);
  log.compute_us.conservativeResize(k);
  return log;
}

}  // namespace legible::teleop
