#include "legible/world/collision_checker.hpp"

#include <sstream>

#include "path_sampling.hpp"

namespace legible {

CollisionChecker::CollisionChecker(RobotModelPtr robot, ScenePtr scene, CollisionCheckerOptions options)
    : robot_(std::move(robot)), scene_(std::move(scene)), options_(options) {
  if (!robot_) throw InvalidArgument("robot must not be null");
  if (!scene_) throw InvalidArgument("scene must not be null");
  model_ = std::make_shared<const CollisionModel>(robot_, scene_, options_);
  data_ = std::make_unique<CollisionData>(*model_);
}

CollisionChecker::CollisionChecker(const CollisionChecker& other)
    : robot_(other.robot_), scene_(other.scene_), options_(other.options_), model_(other.model_),
      data_(std::make_unique<CollisionData>(*other.model_)) {}

CollisionChecker& CollisionChecker::operator=(const CollisionChecker& other) {
  if (this != &other) {
    robot_ = other.robot_;
    scene_ = other.scene_;
    options_ = other.options_;
    model_ = other.model_;
    data_ = std::make_unique<CollisionData>(*model_);
  }
  return *this;
}

void CollisionChecker::setScene(ScenePtr scene) {
  if (!scene) throw InvalidArgument("scene must not be null");
  scene_ = std::move(scene);
  const std::int64_t checks = data_->checks;
  model_ = std::make_shared<const CollisionModel>(robot_, scene_, options_);
  data_ = std::make_unique<CollisionData>(*model_);
  data_->checks = checks;
}

void CollisionChecker::refresh() {
  if (scene_->version() == model_->sceneVersion()) return;
  setScene(scene_);
}

int CollisionChecker::numSelfPairs() const { return model_->numSelfPairs(); }

void CollisionChecker::checkQ(const Eigen::Ref<const Vector>& q, const char* arg) const {
  if (q.size() != robot_->dof()) {
    std::ostringstream os;
    os << arg << " must have " << robot_->dof() << " entries (the robot's dof), got " << q.size();
    throw InvalidArgument(os.str());
  }
  if (!q.allFinite()) throw InvalidArgument(std::string(arg) + " contains NaN or inf");
}

bool CollisionChecker::inCollision(const Eigen::Ref<const Vector>& q) {
  checkQ(q, "q");
  refresh();
  return fclInCollision(*model_, *data_, q);
}

DistanceReport CollisionChecker::distance(const Eigen::Ref<const Vector>& q) {
  checkQ(q, "q");
  refresh();
  return fclDistance(*model_, *data_, q);
}

std::vector<bool> CollisionChecker::inCollisionBatch(const Eigen::Ref<const RowMatrix>& configurations) {
  world::checkConfigurations(configurations, robot_->dof());
  refresh();
  std::vector<bool> out(configurations.rows());
  for (Eigen::Index i = 0; i < configurations.rows(); ++i)
    out[i] = fclInCollision(*model_, *data_, configurations.row(i).transpose());
  return out;
}

PathCheckReport CollisionChecker::checkSegment(const Eigen::Ref<const Vector>& q0,
                                               const Eigen::Ref<const Vector>& q1, double resolution) {
  checkQ(q0, "q0");
  checkQ(q1, "q1");
  refresh();
  return fclCheckSegment(*model_, *data_, q0, q1, resolution);
}

PathCheckReport CollisionChecker::checkPath(const Eigen::Ref<const RowMatrix>& trajectory, double resolution) {
  world::checkTrajectory(trajectory, robot_->dof());
  refresh();
  return fclCheckPath(*model_, *data_, trajectory, resolution);
}

PathDistanceReport CollisionChecker::pathDistance(const Eigen::Ref<const RowMatrix>& trajectory) {
  world::checkTrajectory(trajectory, robot_->dof());
  refresh();
  return fclPathDistance(*model_, *data_, trajectory);
}

}  // namespace legible
