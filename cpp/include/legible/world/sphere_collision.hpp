// Sphere-based collision checking: the fast path for robots whose collision model is spheres
// (spherized URDFs such as MotionBenchMaker's panda_spherized.urdf, or covering spheres of any
// robot's shapes) against scenes of primitives (boxes, spheres, cylinders, capsules).
//
// Why a second checker beside FCL's CollisionChecker: a sampling planner spends nearly all its
// time asking "is q free?". For a robot made of spheres every robot-primitive test is a few
// arithmetic operations with a closed form (the distance of a point to a box, a cylinder, a
// segment), so going through FCL's generic object interface, AABB updates and GJK is most of
// the cost. This checker keeps the robot's spheres and the scene's primitives as structure-of-
// arrays columns (Eigen), so that one link's spheres are tested against one primitive in one
// vectorised expression, and it shares the forward kinematics with the check:
//
//   for each link, parents first:   pose = parent pose * joint transform(q)      (FK step)
//     place the link's spheres (one 3x3 product over a block of centres)
//     broadphase: the link's bounding sphere against every primitive (exact sphere tests)
//     narrow phase: the link's spheres against each primitive the bound touches
//     self: the link's spheres against those of every earlier link of an enabled pair
//     (bounding spheres first); stop at the first overlap (early exit)
//
// so a colliding configuration usually costs a few links of FK, and a free one one pass.
//
// Exactness: each sphere-primitive and sphere-sphere test is exact (touching is not a
// collision). What the answer means depends on where the spheres come from (SphereModelKind):
// when every collision shape of the robot is a sphere (Exact), the answer is the same as FCL's
// on the same model up to floating point (a gtest and a pytest compare them); otherwise the
// spheres cover the robot's shapes (Covering, body_spheres.hpp), so "free" implies "free under
// FCL" but a near-contact may be reported as a collision; the robot's own body spheres
// (BodySpheres) may be user-given and promise neither.
//
// Model/data split (as Pinocchio): SphereCollisionModel is immutable after construction and may
// be shared by any number of threads; SphereCollisionData is the per-thread scratch (link poses,
// world sphere centres). SphereCollisionChecker bundles a shared model with its own data and
// has CollisionChecker's interface; copies share the model and may run in different threads.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "legible/world/collision_checker.hpp"
#include "legible/robot/robot_model.hpp"
#include "legible/world/scene.hpp"

namespace legible {

/// Where the robot's spheres come from, and so what a "free" answer promises.
enum class SphereModelKind {
  Exact,        ///< every collision shape of the robot is a sphere: the spheres are the model
  Covering,     ///< spheres covering the collision shapes: free implies free under FCL
  BodySpheres,  ///< RobotModel::bodySpheres() as given (user-given spheres need not cover)
};

std::string toString(SphereModelKind kind);

/// Which spheres stand for the robot.
enum class SphereSource {
  Geometry,     ///< the collision shapes: themselves if all are spheres, else covering spheres
  BodySpheres,  ///< RobotModel::bodySpheres() (the spheres of the CHOMP obstacle cost)
};

struct SphereCheckerOptions {
  SphereSource source = SphereSource::Geometry;
  /// Spacing of covering spheres (as RobotModelOptions::sphere_spacing) when the collision
  /// shapes are not all spheres; ignored otherwise.
  double spacing = 1.0;
  bool self_collision = true;  ///< also check the enabled self pairs (RobotModel::selfCollisionDisabled)
};

/// The immutable part: the robot's spheres grouped by link, the enabled self pairs, and a
/// snapshot of the scene's primitives (its version is kept to notice edits).
class SphereCollisionModel {
 public:
  /// Throws InvalidArgument if robot is null, the scene holds a mesh (see supports()), the
  /// spacing is not positive and finite, or the chosen source gives no sphere at all.
  SphereCollisionModel(RobotModelPtr robot, const Scene& scene, SphereCheckerOptions options = {});

  /// True if every object of the scene is a primitive this checker tests exactly.
  static bool supports(const Scene& scene);
  /// True if the robot has collision geometry and every shape of it is a sphere.
  static bool robotIsSpheres(const RobotModel& robot);

  SphereModelKind kind() const { return kind_; }
  const RobotModel& robot() const { return *robot_; }
  const RobotModelPtr& robotPtr() const { return robot_; }
  const SphereCheckerOptions& options() const { return options_; }
  std::uint64_t sceneVersion() const { return scene_version_; }
  int numSpheres() const { return static_cast<int>(radius_.size()); }
  int numObstacles() const { return static_cast<int>(obstacle_names_.size()); }
  /// Enabled link pairs checked for self-collision (each tests all sphere pairs of the two links).
  int numSelfLinkPairs() const { return static_cast<int>(self_pairs_.size()); }
  /// Sphere i (i < numSpheres()): its link and centre in the link frame, and its radius.
  int sphereLink(int i) const { return sphere_link_[i]; }
  Eigen::Vector3d sphereCenter(int i) const { return local_.row(i).transpose(); }
  double sphereRadius(int i) const { return radius_[i]; }

 private:
  friend struct SphereCollisionData;
  friend struct SphereKernels;

  /// One link of the robot in FK order, with its block of spheres.
  struct Link {
    int parent = -1;
    int joint = -1;
    JointType joint_type = JointType::Revolute;
    bool axis_is_z = false;
    Eigen::Matrix3d origin_rotation = Eigen::Matrix3d::Identity();  ///< parent frame -> joint frame
    Eigen::Vector3d origin_translation = Eigen::Vector3d::Zero();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    int begin = 0, count = 0;                  ///< its spheres: rows begin .. begin+count-1
    Eigen::Vector3d bound_center = Eigen::Vector3d::Zero();  ///< link frame
    double bound_radius = 0.0;                 ///< contains all of its spheres
    int pairs_begin = 0, pairs_end = 0;        ///< self pairs whose later link is this one
    std::vector<int> chain;                    ///< links with a joint from this one to the root, leaf first
  };
  /// Primitives of one type as columns; row k is one object.
  struct Boxes {
    Eigen::ArrayXd cx, cy, cz, hx, hy, hz;
    Eigen::ArrayXd r[9];  ///< rotation entries r[3*i+j] = R(i, j) (R: object axes in the world)
    std::vector<int> object;  ///< index into obstacle_names_
  };
  struct Spheres {
    Eigen::ArrayXd cx, cy, cz, radius;
    std::vector<int> object;
  };
  /// Cylinders and capsules: centre, unit axis, half length, radius.
  struct Axial {
    Eigen::ArrayXd cx, cy, cz, ax, ay, az, half, radius;
    std::vector<int> object;
  };

  RobotModelPtr robot_;
  SphereCheckerOptions options_;
  SphereModelKind kind_ = SphereModelKind::Exact;
  std::uint64_t scene_version_ = 0;
  std::vector<Link> links_;
  Eigen::Matrix<double, Eigen::Dynamic, 3> local_;  ///< sphere centres in their link frames (SoA)
  Eigen::ArrayXd radius_;
  std::vector<int> sphere_link_;
  std::vector<double> bound_radii_;  ///< links_[i].bound_radius, as one array for the kernels
  std::vector<std::pair<int, int>> self_pairs_;  ///< (earlier link, later link), by later link
  /// Per self pair (a, b): how many joints of a's chain, and of b's, are not shared with the
  /// other (the shared ones move both links rigidly and leave their distance unchanged).
  std::vector<std::pair<int, int>> self_depths_;
  int max_chain_ = 0;  ///< longest chain
  Eigen::ArrayXd offset_;            ///< per sphere: distance of its centre from its link's bound centre
  std::vector<double> max_offset_;   ///< per link: the largest offset of its spheres
  int fk_links_ = 0;  ///< links FK has to visit (up to the last one carrying spheres)
  Boxes boxes_;
  Spheres spheres_;
  Axial cylinders_, capsules_;
  /// Every primitive as a rounded box (centre, rotation, half extents, rounding radius) that
  /// contains it: itself for boxes, spheres and capsules, the bounding box for cylinders. The
  /// broadphase tests a link's bounding sphere against all of them in one vectorised pass.
  struct Bounds {
    Boxes box;
    Eigen::ArrayXd rounding;
    std::vector<int> kind;  ///< 0 box, 1 sphere, 2 cylinder, 3 capsule
    std::vector<int> index;  ///< row in that kind's columns
  };
  Bounds bounds_;
  std::vector<std::string> obstacle_names_;
};

using SphereCollisionModelPtr = std::shared_ptr<const SphereCollisionModel>;

/// Per-thread scratch of the checks: link poses and world sphere centres. Allocate once.
struct SphereCollisionData {
  explicit SphereCollisionData(const SphereCollisionModel& model);
  std::vector<Eigen::Matrix3d> rotations;     ///< world rotation of each link
  std::vector<Eigen::Vector3d> translations;  ///< world position of each link
  Eigen::Matrix<double, Eigen::Dynamic, 3> centers;  ///< world sphere centres (SoA columns)
  Eigen::ArrayXd scratch;                            ///< narrow-phase measures, one per sphere
  std::vector<Eigen::Vector3d> bound_centers;        ///< world centres of the links' bounding spheres
  Eigen::ArrayXd broad;                              ///< broadphase measures, one per primitive
  Eigen::ArrayXd sweep_margin;   ///< per-sphere travel bound of the piece (or box) being checked
  Eigen::ArrayXd swept_radius;   ///< radius + margin of the piece being checked
  std::vector<double> link_margin, swept_bound;  ///< per link: largest margin, bound + margin
  /// Advancement margins, per link (row) after the first e joints of its chain (column e,
  /// leaf first): sphere i of the link has margin partial_a + partial_b * offset_i. Column
  /// "chain length" is the whole margin; smaller ones are relative to a link sharing the rest.
  Eigen::ArrayXXd partial_a, partial_b;
  Vector sweep_q;                ///< the middle of the piece being checked
  Vector sweep_h;                ///< its half-widths (per joint)
  std::vector<std::pair<double, double>> sweep_queue;  ///< parts still to check: (middle, scale), or (lo, hi) when advancing
  int placed_links = 0;  ///< links whose pose and spheres the last call computed
};

/// True if the robot at q overlaps a scene primitive or itself (an enabled self pair). Stops at
/// the first overlap, so data holds the poses of the links placed so far only. q must have
/// dof entries (not checked here; SphereCollisionChecker checks).
bool sphereInCollision(const SphereCollisionModel& model, SphereCollisionData& data,
                       const Eigen::Ref<const Vector>& q);

/// Sweep margins for the box of configurations around q with half-widths h (|q'_j - q_j| <= h_j):
/// entry i bounds the distance of sphere i's centre at any q' in the box from its centre at q.
/// Derived from the lever arms at q (each centre's distance from each joint axis) and a bound
/// on how much they grow in the box (see the kernel's docs); prismatic joints add their travel.
/// Places the robot at q (data). Sizes are not checked here.
const Eigen::ArrayXd& sphereSweepMargins(const SphereCollisionModel& model, SphereCollisionData& data,
                                         const Eigen::Ref<const Vector>& q, const Eigen::Ref<const Vector>& h);

/// Continuous check of the straight joint-space motion q0 -> q1 (every configuration on it,
/// not samples), sound for the sphere model: the motion is cut into n = ceil(|q1 - q0|_inf /
/// step) pieces; a piece with middle c and half-widths h is free if the robot at c with every
/// sphere grown by its sweep margin (sphereSweepMargins(c, h)) is free, because no centre
/// leaves its grown sphere while q stays in the piece, and disjoint grown spheres contain
/// disjoint swept volumes (robot-scene and robot-robot alike). A piece whose grown check
/// fails has its middle checked exactly (a collision ends the check, sharing that FK) and is
/// halved, down to pieces whose largest margin is below `tolerance` (m): a motion that cannot
/// be proven free then counts as colliding (conservative, never a silent pass).
/// `in_order` false: pieces in bisection order (collisions early), returns 1 if free, 0
/// otherwise. `in_order` true: pieces from q0 on, returns the fraction f of the motion proven
/// free ([0, f] is free; 1: all of it). `checks` is increased by the configurations checked
/// (grown and exact). Sizes are not checked here; step and tolerance must be positive.
double sphereMotionCheck(const SphereCollisionModel& model, SphereCollisionData& data,
                         const Eigen::Ref<const Vector>& q0, const Eigen::Ref<const Vector>& q1,
                         double step, double tolerance, bool in_order, std::int64_t& checks);

/// Continuous check of q0 -> q1 by conservative advancement (Schwarzer, Saha & Latombe, IEEE
/// T-RO 2005), sound as sphereMotionCheck but with boxes sized by the clearance: a box of
/// half-widths w |q1 - q0| around a configuration c of the motion is free when every
/// sphere's sweep margin for it is below that sphere's clearance at c (to the primitives and
/// to its enabled self partners, computed where the grown spheres reach something; against a
/// partner only the joints the two links do not share count, as the shared ones move both
/// rigidly). The margins come from one axis distance per joint and link (the link's bound
/// centre, plus each sphere's offset from it), looser than sphereSweepMargins and cheaper. One
/// evaluation at c gives the largest such w up to max_step / 2 rad (max-norm), by the linear
/// bound m_i(t H) <= t m_i(H) of the margins (t <= 1); far from obstacles one evaluation
/// proves a whole box of max_step, near them boxes shrink with the clearance. The parts not
/// yet proven are split around each box and checked in bisection order (in_order false:
/// returns 1 or 0) or from q0 on (in_order true: returns f, [0, f] proven free). An exact
/// collision at an evaluated configuration ends the check; a part whose box is limited by a
/// sphere closer than `tolerance` (m) to contact is not provable and counts as colliding
/// (this bounds the work near a contact). A motion needing more than
/// CollisionChecker::kMaxPathChecks boxes in free space, or with non-finite entries, is not
/// provable (0). `checks` is increased by the configurations evaluated. Sizes are not checked
/// here; max_step and tolerance must be positive.
double sphereMotionAdvance(const SphereCollisionModel& model, SphereCollisionData& data,
                           const Eigen::Ref<const Vector>& q0, const Eigen::Ref<const Vector>& q1,
                           double max_step, double tolerance, bool in_order, std::int64_t& checks);

/// Smallest signed distance (m) between a robot sphere and a primitive or another sphere of an
/// enabled self pair, with the pair's names; exact for spheres against primitives (negative:
/// the depth of the deepest overlap along the centre's closest-point direction). +inf when
/// there is nothing to measure. Bounding spheres prune pairs that cannot beat the best so far.
DistanceReport sphereDistance(const SphereCollisionModel& model, SphereCollisionData& data,
                              const Eigen::Ref<const Vector>& q);

/// How a continuous motion check covers the motion: fixed pieces halved near obstacles
/// (sphereMotionCheck, `step` = piece length) or conservative advancement (sphereMotionAdvance,
/// `step` = largest box). Both are sound.
enum class SweepMethod { Pieces, Advance };

/// Parses "pieces" or "advance"; throws InvalidArgument naming `arg` otherwise.
SweepMethod parseSweepMethod(const std::string& name, const std::string& arg = "method");

/// CollisionChecker's interface over a shared SphereCollisionModel. Re-reads the scene (builds
/// a new model) when its version changes, as CollisionChecker does.
class SphereCollisionChecker {
 public:
  /// Throws InvalidArgument for a null robot or scene, a scene with meshes, bad options.
  SphereCollisionChecker(RobotModelPtr robot, ScenePtr scene, SphereCheckerOptions options = {});
  /// A copy shares the model and gets its own data (copies may be used by different threads).
  SphereCollisionChecker(const SphereCollisionChecker& other);
  SphereCollisionChecker& operator=(const SphereCollisionChecker& other);
  SphereCollisionChecker(SphereCollisionChecker&&) = default;
  SphereCollisionChecker& operator=(SphereCollisionChecker&&) = default;

  /// As CollisionChecker::inCollision (size and finiteness checked; joint limits are not).
  bool inCollision(const Eigen::Ref<const Vector>& q);
  DistanceReport distance(const Eigen::Ref<const Vector>& q);
  std::vector<bool> inCollisionBatch(const Eigen::Ref<const RowMatrix>& configurations);
  /// As CollisionChecker::checkSegment: samples at a max-norm step of `resolution`, in order.
  PathCheckReport checkSegment(const Eigen::Ref<const Vector>& q0,
                               const Eigen::Ref<const Vector>& q1, double resolution);
  /// As CollisionChecker::checkPath: every waypoint and every segment at `resolution`.
  PathCheckReport checkPath(const Eigen::Ref<const RowMatrix>& trajectory, double resolution);
  /// Continuous check of the motion q0 -> q1 (sphereMotionCheck or, with SweepMethod::Advance,
  /// sphereMotionAdvance; from q0 on): the report's first_colliding_fraction is the end of the
  /// part proven free. Throws
  /// InvalidArgument for wrong sizes, non-finite entries, a non-positive step or tolerance.
  PathCheckReport checkMotion(const Eigen::Ref<const Vector>& q0, const Eigen::Ref<const Vector>& q1,
                              double step, double tolerance = kSweepTolerance,
                              SweepMethod method = SweepMethod::Pieces);
  /// Continuous check of every segment of a trajectory (checkMotion, segment by segment).
  PathCheckReport checkPathSwept(const Eigen::Ref<const RowMatrix>& trajectory, double step,
                                 double tolerance = kSweepTolerance,
                                 SweepMethod method = SweepMethod::Pieces);
  /// Default margin (m) below which sphereMotionCheck stops halving a piece.
  static constexpr double kSweepTolerance = 1e-4;

  std::int64_t numChecks() const { return checks_; }
  void resetCounters() { checks_ = 0; }
  SphereModelKind kind() const { return model_->kind(); }
  const SphereCollisionModel& model() const;
  /// The checker's scratch, for the model-level functions (sphereMotionCheck) on its model.
  SphereCollisionData& data() { return *data_; }
  const RobotModel& robot() const { return *robot_; }
  const Scene& scene() const { return *scene_; }

 private:
  void refresh();
  bool collides(const Eigen::Ref<const Vector>& q);
  RobotModelPtr robot_;
  ScenePtr scene_;
  SphereCheckerOptions options_;
  SphereCollisionModelPtr model_;
  std::unique_ptr<SphereCollisionData> data_;
  Vector scratch_;
  std::int64_t checks_ = 0;
};

/// Which checker a planner uses for its validity checks.
enum class CheckerChoice {
  Auto,     ///< spheres when the robot's collision shapes are all spheres and the scene has no mesh
  Fcl,      ///< CollisionChecker (FCL) always
  Spheres,  ///< SphereCollisionChecker (SphereSource::Geometry); InvalidArgument for mesh scenes
};

/// Parses "auto", "fcl" or "spheres"; throws InvalidArgument naming `arg` otherwise.
CheckerChoice parseCheckerChoice(const std::string& name, const std::string& arg = "collision_checker");
std::string toString(CheckerChoice choice);
/// True if `choice` resolves to the sphere checker for this robot and scene (Spheres with a mesh
/// scene throws InvalidArgument naming `arg`).
bool useSphereChecker(CheckerChoice choice, const RobotModel& robot, const Scene& scene,
                      const std::string& arg = "collision_checker");

}  // namespace legible
