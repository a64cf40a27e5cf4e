// RobotModel: an immutable kinematic tree (from a URDF) restricted to the chains between one
// base link and one or more tip links, with joint limits, collision geometry and the body
// spheres the CHOMP obstacle cost uses. Mutable per-call state lives in KinematicsData.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <kdl/tree.hpp>

#include "legible/core/geometry.hpp"
#include "legible/core/types.hpp"

namespace legible {

struct Srdf;
class RobotModel;
RobotModel applySrdf(RobotModel model, const Srdf& srdf);

enum class JointType { Revolute, Continuous, Prismatic };

/// One actuated joint of the selected chains, in configuration order.
struct JointInfo {
  std::string name;
  JointType type = JointType::Revolute;
  double lower = 0.0;  ///< -inf for continuous joints
  double upper = 0.0;  ///< +inf for continuous joints
  /// URDF <limit velocity=, effort=>; +inf when the URDF gives none (or 0, urdfdom's default).
  double velocity = std::numeric_limits<double>::infinity();
  double effort = std::numeric_limits<double>::infinity();
};

/// A link of the selected subtree, in topological order (parents before children). The base
/// link is index 0 and has parent -1. Links rigidly attached to moving links are included.
struct LinkInfo {
  std::string name;
  int parent = -1;                             ///< index into links()
  int joint = -1;                              ///< index into joints(), -1 if fixed to parent
  JointType joint_type = JointType::Revolute;  ///< meaningful when joint >= 0
  Pose origin = Pose::Identity();              ///< parent link frame -> joint frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< joint axis in the joint frame
};

/// A collision shape fixed to a link; `origin` is its pose in the link frame.
struct CollisionGeometry {
  int link = -1;
  Shape shape;
  Pose origin = Pose::Identity();
};

/// A sphere fixed to a link (centre in the link frame) used by the workspace obstacle cost.
struct BodySphere {
  int link = -1;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// Options for building a model from a URDF.
struct RobotModelOptions {
  std::vector<std::string> package_dirs;  ///< where package://NAME/... resolves: DIR/NAME/...
  std::string base_dir;                   ///< where relative mesh paths resolve
  /// Extra self-collision pairs to ignore (by link name); adjacent links are always ignored.
  std::vector<std::pair<std::string, std::string>> disabled_collision_pairs;
  /// Body spheres given by the user; when empty they are derived from the collision shapes.
  std::vector<std::pair<std::string, BodySphere>> body_spheres;  ///< (link name, sphere)
  /// Spacing of derived spheres along cylinders/capsules and inside boxes, as a fraction of
  /// the covering radius (smaller = more spheres, tighter cover).
  double sphere_spacing = 1.0;
};

class RobotModel {
 public:
  /// Parses `urdf_xml` and keeps the chains from `base` to each of `tips`.
  /// Throws ModelError for malformed XML, unknown links, tips not below base, mimic joints.
  static RobotModel fromUrdfString(const std::string& urdf_xml, const std::string& base,
                                   const std::vector<std::string>& tips,
                                   const RobotModelOptions& options = {});
  /// As fromUrdfString; relative mesh paths resolve against the file's directory by default.
  /// Throws FileError if the file cannot be read.
  static RobotModel fromUrdfFile(const std::string& path, const std::string& base,
                                 const std::vector<std::string>& tips,
                                 RobotModelOptions options = {});

  const std::string& name() const { return name_; }
  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<JointInfo>& joints() const { return joints_; }
  Vector lowerLimits() const;
  Vector upperLimits() const;
  const std::vector<LinkInfo>& links() const { return links_; }
  int numLinks() const { return static_cast<int>(links_.size()); }
  /// Index of a link by name; throws ModelError listing the known links.
  int linkIndex(const std::string& name) const;
  /// Link indices of the tips, in the order given at construction.
  const std::vector<int>& tips() const { return tips_; }

  const std::vector<CollisionGeometry>& collisionGeometry() const { return collision_; }
  const std::vector<BodySphere>& bodySpheres() const { return spheres_; }
  /// True if self-collision between links a and b is not checked (adjacent or user-disabled).
  bool selfCollisionDisabled(int a, int b) const;

  /// Throws InvalidArgument naming `arg` unless q has dof() finite entries, and (when
  /// `check_limits`) lies within the joint limits (tolerance 1e-9).
  void checkConfiguration(const Vector& q, const std::string& arg, bool check_limits) const;

  /// Links whose joints move `link`, from the base outwards (`link` itself included when it
  /// has a joint). The columns of its Jacobians that can be non-zero belong to their joints.
  const std::vector<int>& supportLinks(int link) const;
  /// Names of the links of the selected subtree, in links() order.
  std::vector<std::string> linkNames() const;
  /// Names of the actuated joints, in configuration order.
  std::vector<std::string> jointNames() const;

  /// The whole parsed tree, for KDL solvers.
  const KDL::Tree& kdlTree() const { return tree_; }

  /// Named configurations (an SRDF's group states, see srdf.hpp), in configuration order.
  const std::vector<std::pair<std::string, Vector>>& namedStates() const { return named_states_; }

 private:
  std::string name_;
  std::vector<JointInfo> joints_;
  std::vector<LinkInfo> links_;
  std::vector<int> tips_;
  std::vector<CollisionGeometry> collision_;
  std::vector<BodySphere> spheres_;
  std::vector<std::vector<bool>> self_collision_disabled_;
  std::vector<std::vector<int>> support_;  ///< per link: moving ancestors, base first
  KDL::Tree tree_;
  std::vector<std::pair<std::string, Vector>> named_states_;
  friend class RobotModelBuilder;
  friend RobotModel applySrdf(RobotModel model, const Srdf& srdf);
};

using RobotModelPtr = std::shared_ptr<const RobotModel>;

/// Per-call mutable kinematics state: the world pose of every link. Allocate once per solve.
struct KinematicsData {
  explicit KinematicsData(const RobotModel& model);
  std::vector<Pose> link_poses;
};

/// Fills data.link_poses for configuration q (no allocation). q must have model.dof() entries.
void forwardKinematics(const RobotModel& model, KinematicsData& data,
                       const Eigen::Ref<const Vector>& q);

/// Positional geometric Jacobian (3 x dof) of a point rigidly attached to `link`, given in
/// world coordinates, at the configuration of the last forwardKinematics call.
void pointJacobian(const RobotModel& model, const KinematicsData& data, int link,
                   const Eigen::Vector3d& point_world,
                   Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> jacobian);

/// Geometric Jacobian (6 x dof: linear velocity of the link origin, then angular velocity),
/// in world coordinates.
void frameJacobian(const RobotModel& model, const KinematicsData& data, int link,
                   Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian);

}  // namespace legible
