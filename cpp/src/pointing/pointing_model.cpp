#include "legible/pointing/pointing_model.hpp"

#include <cmath>
#include <limits>

#include "legible/core/log_normalize.hpp"

namespace legible {
namespace {

const Scene& requireScene(const ScenePtr& scene) {
  if (!scene) throw InvalidArgument("scene must not be null");
  return *scene;
}

}  // namespace

PointerAim pointerAimFromName(const std::string& name, const std::string& arg) {
  if (name == "axis") return PointerAim::Axis;
  if (name == "goal") return PointerAim::AtGoal;
  throw InvalidArgument(arg + " must be 'axis' (fixed in the link) or 'goal' (aimed at the goal), got '" + name + "'");
}

Eigen::Matrix3d frameAround(const Eigen::Vector3d& axis) {
  Eigen::Matrix3d f;
  f.col(2) = axis;
  f.col(0) = axis.unitOrthogonal();
  f.col(1) = axis.cross(f.col(0));
  return f;
}

PointingModel::PointingModel(RobotModelPtr robot, ScenePtr scene, std::vector<std::string> candidates,
                             const Vector& start, const PointingOptions& options)
    : robot_(std::move(robot)),
      scene_(std::move(scene)),
      candidates_(std::move(candidates)),
      options_(options),
      ray_scene_(requireScene(scene_)),
      rays_(makeRaySet(options.rays)) {
  if (!robot_) throw InvalidArgument("robot must not be null");
  if (candidates_.empty()) throw InvalidArgument("candidates must name at least one scene object");
  candidate_of_object_.assign(ray_scene_.size(), -1);
  for (std::size_t g = 0; g < candidates_.size(); ++g) {
    const int obj = ray_scene_.index(candidates_[g], "candidates[" + std::to_string(g) + "]");
    if (candidate_of_object_[obj] >= 0)
      throw InvalidArgument("candidates names '" + candidates_[g] + "' twice");
    candidate_of_object_[obj] = static_cast<int>(g);
    candidate_objects_.push_back(obj);
  }
  robot_->checkConfiguration(start, "start", true);
  start_ = start;
  if (!options_.axis.allFinite() || options_.axis.norm() < 1e-12)
    throw InvalidArgument("pointer axis must be a finite non-zero 3-vector");
  if (!options_.offset.allFinite()) throw InvalidArgument("pointer offset contains NaN or inf");
  if (!std::isfinite(options_.lambda) || options_.lambda < 0.0)
    throw InvalidArgument("lambda must be finite and >= 0, got " + std::to_string(options_.lambda));
  if (!std::isfinite(options_.standoff) || options_.standoff < 0.0)
    throw InvalidArgument("standoff must be finite and >= 0, got " + std::to_string(options_.standoff));
  options_.axis.normalize();
  link_ = options_.link.empty() ? robot_->tips().front() : robot_->linkIndex(options_.link);
  cone_in_link_ = frameAround(options_.axis);
  const int n = robot_->dof();
  lower_ = robot_->lowerLimits();
  upper_ = robot_->upperLimits();
  normalizer_ = 0.0;
  for (int j = 0; j < n; ++j) {
    if (!std::isfinite(lower_(j))) lower_(j) = start_(j) - M_PI;
    if (!std::isfinite(upper_(j))) upper_(j) = start_(j) + M_PI;
    normalizer_ += std::max(std::pow(start_(j) - lower_(j), 2), std::pow(upper_(j) - start_(j), 2));
  }
  if (!(normalizer_ > 0.0)) normalizer_ = 1.0;  // a robot with zero-width limits cannot move
}

void PointingModel::checkGoal(int goal, const std::string& arg) const {
  if (goal < 0 || goal >= numCandidates())
    throw InvalidArgument(arg + " must be in [0, " + std::to_string(numCandidates()) + "), got " +
                          std::to_string(goal));
}

PointerFrame PointingModel::pointer(KinematicsData& data, const Eigen::Ref<const Vector>& q, int goal) const {
  forwardKinematics(*robot_, data, q);
  const Pose& T = data.link_poses[link_];
  PointerFrame p;
  p.origin = T * options_.offset;
  if (options_.aim == PointerAim::AtGoal) {
    const Eigen::Vector3d d = ray_scene_.center(candidate_objects_[goal]) - p.origin;
    const double len = d.norm();
    p.frame = frameAround(len > 1e-12 ? Eigen::Vector3d(d / len) : Eigen::Vector3d(T.linear() * options_.axis));
  } else {
    p.frame = T.linear() * cone_in_link_;
  }
  return p;
}

Vector PointingModel::rayValues(const PointerFrame& pointer) const {
  Vector r = Vector::Zero(numCandidates());
  const RayCast c = castRays(pointer);
  for (std::size_t i = 0; i < c.hits.size(); ++i) {
    const int obj = c.hits[i].object;
    if (obj >= 0 && candidate_of_object_[obj] >= 0) r(candidate_of_object_[obj]) += rays_.weights(i);
  }
  return r;
}

PointingModel::RayCast PointingModel::castRays(const PointerFrame& pointer) const {
  RayCast c;
  c.directions = pointer.frame * rays_.directions;
  ray_scene_.firstHits(pointer.origin, c.directions, pointer.axis(), std::cos(options_.rays.half_angle), c.hits);
  return c;
}

double PointingModel::standoffMargin(const PointerFrame& pointer) const {
  double margin = std::numeric_limits<double>::infinity();
  for (const int obj : candidate_objects_)
    margin = std::min(margin, (pointer.origin - ray_scene_.center(obj)).norm() - ray_scene_.boundingRadius(obj));
  return margin - options_.standoff;
}

double PointingModel::proximity(const Eigen::Ref<const Vector>& q) const {
  return options_.lambda / normalizer_ * (q - start_).squaredNorm();
}

PointingEvaluation PointingModel::combine(const Vector& ray_value, double proximity) const {
  PointingEvaluation e;
  e.ray_value = ray_value;
  e.proximity = proximity;
  e.cost = (1.0 - ray_value.array()) + proximity;
  e.log_probability = logNormalize(-e.cost, "pointing scores");
  return e;
}

PointingEvaluation PointingModel::evaluate(KinematicsData& data, const Eigen::Ref<const Vector>& q, int goal) const {
  checkGoal(goal);
  robot_->checkConfiguration(q, "q", false);
  const PointerFrame p = pointer(data, q, goal);
  PointingEvaluation e = combine(rayValues(p), proximity(q));
  e.pointer = p;
  return e;
}

}  // namespace legible
