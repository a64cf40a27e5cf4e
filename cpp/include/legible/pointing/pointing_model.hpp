// PointingModel: the cost of a pointing configuration and the observer's inference of the
// object it points at (thesis Section 8.3, Eqs. 8.4-8.8).
//
// A pointer is a frame phi(P) rigidly attached to one link of any robot: an origin (`offset`
// in the link frame) and a pointing axis (`axis` in the link frame). Rays of a RaySet leave
// the origin in a cone about the axis (the cone's frame turns with the link). For the
// restricted space of Section 8.3.3 and Figs. 8.14-8.16 (the pointer "constrained to point
// directly at the goal object") set aim = AtGoal: the axis is then the unit vector from the
// origin to the goal object's centre, whatever the link's orientation.
//
//   R_g(P) = sum_i w_i delta_i(g)                                       (8.4)
// where delta_i(g) = 1 when the first scene object ray i hits is candidate g: every other
// scene object, and every other candidate, blocks the ray. The robot's own links do not.
//   C_g(P) = (1 - R_g(P)) + lambda / M ||S - P||^2,  M = max_{p in Q} ||S - p||^2   (8.5, 8.6)
// with Q the box of joint limits (for a continuous joint the farthest angle is pi away), and
//   log P(g | P) = -C_g(P) - logsumexp_h(-C_h(P))                        (8.7, 8.8)
// normalised over the candidates in log space (log_normalize.hpp). The proximity term is the
// same for every g and cancels: P(g | P) does not depend on S (Section 8.3.2).
#pragma once

#include <string>
#include <vector>

#include "legible/pointing/ray_scene.hpp"
#include "legible/pointing/ray_set.hpp"
#include "legible/robot/robot_model.hpp"
#include "legible/world/scene.hpp"

namespace legible {

enum class PointerAim {
  Axis,    ///< the pointing axis is fixed in the link frame
  AtGoal,  ///< the axis is aimed from the pointer origin at the goal object's centre
};

/// "axis" or "goal"; throws InvalidArgument naming `arg`.
PointerAim pointerAimFromName(const std::string& name, const std::string& arg = "aim");

struct PointingOptions {
  std::string link;                                 ///< pointer link; empty = the robot's first tip
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< pointing axis in the link frame (normalised)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero(); ///< pointer origin in the link frame
  PointerAim aim = PointerAim::Axis;
  RaySetOptions rays;
  double lambda = 1.0;  ///< weight of the proximity term of Eq. 8.5, >= 0
  /// Least distance (m) from the pointer origin to every candidate's bounding sphere for a
  /// configuration to count as pointing: a pointer pressed against an object catches every
  /// ray (R_G -> 1, the degenerate optimum noted in Section 8.3.1) but is a reach, not a point.
  double standoff = 0.0;
};

/// The pointer's world frame: origin and a rotation whose third column is the pointing axis.
struct PointerFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  Eigen::Vector3d axis() const { return frame.col(2); }
};

/// Everything the model says about one pointing configuration.
struct PointingEvaluation {
  Vector ray_value;        ///< R_g(P) per candidate (Eq. 8.4)
  Vector cost;             ///< C_g(P) per candidate (Eq. 8.5)
  Vector log_probability;  ///< log P(g | P) per candidate (Eq. 8.8)
  double proximity = 0.0;  ///< lambda / M ||S - P||^2
  PointerFrame pointer;
};

class PointingModel {
 public:
  /// `candidates` name scene objects (at least one, no repeats); `start` is S. Throws
  /// InvalidArgument for null robot or scene, unknown or repeated candidates, a start of the
  /// wrong size or outside the joint limits, a zero axis, negative lambda, bad ray options;
  /// ModelError for an unknown link.
  PointingModel(RobotModelPtr robot, ScenePtr scene, std::vector<std::string> candidates,
                const Vector& start, const PointingOptions& options = {});

  const RobotModel& robot() const { return *robot_; }
  const RobotModelPtr& robotPtr() const { return robot_; }
  const ScenePtr& scenePtr() const { return scene_; }
  const RayScene& rayScene() const { return ray_scene_; }
  const RaySet& rays() const { return rays_; }
  const PointingOptions& options() const { return options_; }
  const Vector& start() const { return start_; }
  int numCandidates() const { return static_cast<int>(candidates_.size()); }
  const std::vector<std::string>& candidates() const { return candidates_; }
  /// Scene-object index of candidate g.
  int candidateObject(int g) const { return candidate_objects_[g]; }
  int pointerLink() const { return link_; }
  /// M of Eq. 8.6.
  double normalizer() const { return normalizer_; }
  /// Search box: the joint limits, continuous joints limited to start +- pi.
  const Vector& lower() const { return lower_; }
  const Vector& upper() const { return upper_; }

  /// Pointer frame at q (forward kinematics into `data`); `goal` selects the aim for AtGoal.
  PointerFrame pointer(KinematicsData& data, const Eigen::Ref<const Vector>& q, int goal) const;
  /// R_g of every candidate for a pointer frame given directly (Eq. 8.4).
  Vector rayValues(const PointerFrame& pointer) const;
  /// Every ray of the set from `pointer`: world directions (3 x n_rays) and each ray's first
  /// hit (scene-object index, -1 for none), for drawing and inspection.
  struct RayCast {
    Eigen::Matrix3Xd directions;
    std::vector<RayHit> hits;
  };
  RayCast castRays(const PointerFrame& pointer) const;
  /// Costs, log-probabilities from ray values and the proximity term (Eqs. 8.5, 8.8).
  PointingEvaluation combine(const Vector& ray_value, double proximity) const;
  /// Full evaluation of configuration q pointing for candidate `goal` (q is size- and
  /// finiteness-checked; joint limits are not).
  PointingEvaluation evaluate(KinematicsData& data, const Eigen::Ref<const Vector>& q, int goal) const;
  /// Distance from the pointer origin to the nearest candidate's bounding sphere minus the
  /// standoff: the configuration keeps the standoff when this is >= 0.
  double standoffMargin(const PointerFrame& pointer) const;
  /// lambda / M ||S - q||^2.
  double proximity(const Eigen::Ref<const Vector>& q) const;
  /// Throws InvalidArgument naming `arg` unless 0 <= goal < numCandidates().
  void checkGoal(int goal, const std::string& arg = "goal") const;

 private:
  RobotModelPtr robot_;
  ScenePtr scene_;
  std::vector<std::string> candidates_;
  std::vector<int> candidate_objects_;
  std::vector<int> candidate_of_object_;  ///< per scene object: candidate index or -1
  Vector start_;
  PointingOptions options_;
  RayScene ray_scene_;
  RaySet rays_;
  Eigen::Matrix3d cone_in_link_;  ///< cone frame in the link frame (third column = axis)
  int link_ = -1;
  double normalizer_ = 1.0;
  Vector lower_, upper_;
};

/// A frame whose third column is the unit vector `axis` (the first two complete it, chosen
/// deterministically by Eigen's unitOrthogonal).
Eigen::Matrix3d frameAround(const Eigen::Vector3d& axis);

}  // namespace legible
