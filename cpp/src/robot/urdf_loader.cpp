// URDF -> RobotModel: urdfdom parses, we convert the tree to KDL by hand (no kdl_parser, see
// BUILD_NOTES), select the chains from the base to each tip plus the links rigidly attached to
// them, and derive collision geometry, body spheres and the self-collision filter.
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "legible/robot/body_spheres.hpp"
#include "legible/core/errors.hpp"
#include "legible/robot/mesh_io.hpp"
#include "legible/robot/robot_model.hpp"
#include "legible/world/scene.hpp"
#include "legible/robot/urdf_messages.hpp"

namespace legible {

class RobotModelBuilder {
 public:
  RobotModelBuilder(const urdf::ModelInterface& urdf, const RobotModelOptions& options)
      : urdf_(urdf), options_(options) {}

  RobotModel build(const std::string& base, const std::vector<std::string>& tips) {
    requireAcyclic();
    RobotModel model;
    model.name_ = urdf_.getName();
    model.tree_ = kdlTree();
    selectLinks(model, base, tips);
    readCollisions(model);
    makeBodySpheres(model);
    makeSelfCollisionFilter(model);
    return model;
  }

 private:
  static Pose toPose(const urdf::Pose& p) {
    Pose T = Pose::Identity();
    T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
    T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                     .normalized()
                     .toRotationMatrix();
    return T;
  }

  static KDL::Frame toKdl(const urdf::Pose& p) {
    return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                      KDL::Vector(p.position.x, p.position.y, p.position.z));
  }

  // The KDL joint sits at the URDF joint origin with its axis expressed in the parent frame,
  // as kdl_parser does; fixed joints become Joint::Fixed.
  static KDL::Joint toKdl(const urdf::Joint& j) {
    const KDL::Frame F = toKdl(j.parent_to_joint_origin_transform);
    const KDL::Vector axis = F.M * KDL::Vector(j.axis.x, j.axis.y, j.axis.z);
    switch (j.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: return KDL::Joint(j.name, F.p, axis, KDL::Joint::RotAxis);
      case urdf::Joint::PRISMATIC: return KDL::Joint(j.name, F.p, axis, KDL::Joint::TransAxis);
      default: return KDL::Joint(j.name, KDL::Joint::Fixed);
    }
  }

  // urdfdom links a joint's parent and child without checking for cycles (a joint whose parent
  // is its own child, or a loop of joints below the root); every walk over the tree would then
  // run forever. One pass up from each link, marking links whose way to the root is known.
  void requireAcyclic() const {
    std::vector<urdf::LinkSharedPtr> all;
    urdf_.getLinks(all);
    std::map<const urdf::Link*, int> state;  // 1: on the current walk, 2: reaches the root
    for (const auto& start : all) {
      std::vector<const urdf::Link*> walk;
      for (const urdf::Link* l = start.get(); l; l = l->getParent().get()) {
        const int st = state[l];
        if (st == 2) break;
        if (st == 1) {
          const std::string joint = l->parent_joint ? l->parent_joint->name : std::string("?");
          throw ModelError("URDF '" + urdf_.getName() + "' has a kinematic cycle through link '" +
                           l->name + "' (joint '" + joint + "'): a robot must be a tree");
        }
        state[l] = 1;
        walk.push_back(l);
      }
      for (const auto* l : walk) state[l] = 2;
    }
  }

  KDL::Tree kdlTree() const {
    const auto root = urdf_.getRoot();
    KDL::Tree tree(root->name);
    std::vector<urdf::LinkConstSharedPtr> stack(root->child_links.begin(), root->child_links.end());
    while (!stack.empty()) {
      const auto link = stack.back();
      stack.pop_back();
      const auto& j = *link->parent_joint;
      tree.addSegment(KDL::Segment(link->name, toKdl(j), toKdl(j.parent_to_joint_origin_transform)),
                      link->getParent()->name);
      stack.insert(stack.end(), link->child_links.begin(), link->child_links.end());
    }
    return tree;
  }

  std::string someLinks() const {
    std::vector<urdf::LinkSharedPtr> all;
    urdf_.getLinks(all);
    std::ostringstream s;
    const std::size_t shown = std::min<std::size_t>(all.size(), 12);
    for (std::size_t i = 0; i < shown; ++i) s << (i ? ", " : "") << all[i]->name;
    if (shown < all.size()) s << ", ... (" << all.size() << " in all)";
    return s.str();
  }

  urdf::LinkConstSharedPtr requireLink(const std::string& name, const std::string& role) const {
    auto link = urdf_.getLink(name);
    if (!link)
      throw ModelError("unknown " + role + " link '" + name + "' in URDF '" + urdf_.getName() +
                       "'; known links: " + someLinks());
    return link;
  }

  static JointType jointType(const urdf::Joint& j) {
    switch (j.type) {
      case urdf::Joint::REVOLUTE: return JointType::Revolute;
      case urdf::Joint::CONTINUOUS: return JointType::Continuous;
      case urdf::Joint::PRISMATIC: return JointType::Prismatic;
      default:
        throw ModelError("joint '" + j.name +
                         "' has an unsupported type (floating and planar joints cannot be in a chain)");
    }
  }

  void addLink(RobotModel& model, const urdf::LinkConstSharedPtr& link, int parent) {
    LinkInfo info;
    info.name = link->name;
    info.parent = parent;
    if (parent >= 0) {
      const urdf::Joint& j = *link->parent_joint;
      info.origin = toPose(j.parent_to_joint_origin_transform);
      if (j.type != urdf::Joint::FIXED) {
        if (j.mimic)
          throw ModelError("joint '" + j.name + "' mimics '" + j.mimic->joint_name +
                           "': mimic joints are not supported in a planning chain");
        info.joint_type = jointType(j);
        Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
        if (!(axis.norm() > 1e-12))
          throw ModelError("joint '" + j.name + "' has a zero axis");
        info.axis = axis.normalized();
        info.joint = model.dof();
        JointInfo joint;
        joint.name = j.name;
        joint.type = info.joint_type;
        if (info.joint_type == JointType::Continuous || !j.limits) {
          joint.lower = -std::numeric_limits<double>::infinity();
          joint.upper = std::numeric_limits<double>::infinity();
        } else {
          joint.lower = j.limits->lower;
          joint.upper = j.limits->upper;
          if (!(joint.lower <= joint.upper))
            throw ModelError("joint '" + j.name + "' has lower limit " + std::to_string(joint.lower) +
                             " above its upper limit " + std::to_string(joint.upper));
        }
        if (j.limits && j.limits->velocity > 0.0) joint.velocity = j.limits->velocity;
        if (j.limits && j.limits->effort > 0.0) joint.effort = j.limits->effort;
        model.joints_.push_back(joint);
      }
    }
    index_[link->name] = static_cast<int>(model.links_.size());
    model.links_.push_back(info);
    urdf_links_.push_back(link);
  }

  // Links of the chains base -> tip (tips in the given order, shared links once), then every
  // link attached by fixed joints to a selected link (a hand on a flange, a sensor on a torso).
  void selectLinks(RobotModel& model, const std::string& base, const std::vector<std::string>& tips) {
    if (tips.empty()) throw ModelError("at least one tip link is required");
    const auto base_link = requireLink(base, "base");
    addLink(model, base_link, -1);
    for (const auto& tip : tips) {
      std::vector<urdf::LinkConstSharedPtr> path;
      for (auto l = requireLink(tip, "tip"); l && l->name != base; l = l->getParent()) {
        path.push_back(l);
        if (!l->getParent())
          throw ModelError("tip link '" + tip + "' is not below base link '" + base +
                           "' (walking up from the tip reaches the root '" + l->name + "')");
      }
      for (auto it = path.rbegin(); it != path.rend(); ++it)
        if (!index_.count((*it)->name)) addLink(model, *it, index_.at((*it)->getParent()->name));
      model.tips_.push_back(index_.at(tip));
    }
    for (std::size_t i = 0; i < urdf_links_.size(); ++i)
      for (const auto& child : urdf_links_[i]->child_links)
        if (child->parent_joint->type == urdf::Joint::FIXED && !index_.count(child->name))
          addLink(model, child, static_cast<int>(i));
    if (model.dof() == 0)
      throw ModelError("the chains from '" + base + "' to the tips have no actuated joint");
    model.support_.resize(model.links_.size());
    for (std::size_t i = 1; i < model.links_.size(); ++i) {
      const LinkInfo& l = model.links_[i];
      model.support_[i] = model.support_[l.parent];
      if (l.joint >= 0) model.support_[i].push_back(static_cast<int>(i));
    }
  }

  Shape meshShape(const urdf::Mesh& m) {
    const std::string path = resolveMeshPath(m.filename, options_.package_dirs, options_.base_dir);
    auto& cached = meshes_[path];
    if (!cached) cached = loadMesh(path);
    auto mesh = std::make_shared<Mesh>(*cached);
    const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
    if (!scale.allFinite() || (scale.array() == 0.0).any())
      throw ModelError("mesh '" + m.filename + "' has a zero or non-finite scale");
    for (auto& v : mesh->vertices) v = v.cwiseProduct(scale);
    return Shape::fromMesh(mesh);
  }

  Shape toShape(const urdf::Geometry& g) {
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(g);
        return Shape::box(Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z));
      }
      case urdf::Geometry::SPHERE: return Shape::sphere(static_cast<const urdf::Sphere&>(g).radius);
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        return Shape::cylinder(c.radius, c.length);
      }
      case urdf::Geometry::MESH: return meshShape(static_cast<const urdf::Mesh&>(g));
    }
    throw ModelError("unknown collision geometry type");
  }

  void readCollisions(RobotModel& model) {
    for (std::size_t i = 0; i < urdf_links_.size(); ++i) {
      const auto& link = urdf_links_[i];
      std::vector<urdf::CollisionSharedPtr> shapes = link->collision_array;
      if (shapes.empty() && link->collision) shapes.push_back(link->collision);
      for (const auto& c : shapes) {
        if (!c || !c->geometry) continue;
        CollisionGeometry geom;
        geom.link = static_cast<int>(i);
        geom.origin = toPose(c->origin);
        try {
          geom.shape = toShape(*c->geometry);
          checkShape(geom.shape);
        } catch (const ModelError&) {
          throw;
        } catch (const InvalidArgument& e) {
          throw ModelError("collision geometry of link '" + link->name + "': " + e.what());
        }
        model.collision_.push_back(std::move(geom));
      }
    }
  }

  void makeBodySpheres(RobotModel& model) {
    if (!options_.body_spheres.empty()) {
      for (std::size_t k = 0; k < options_.body_spheres.size(); ++k) {
        const auto& [link_name, s] = options_.body_spheres[k];
        const std::string arg = "body_spheres[" + std::to_string(k) + "]";
        if (!(s.radius > 0.0) || !std::isfinite(s.radius))
          throw InvalidArgument(arg + " radius must be positive and finite, got " + std::to_string(s.radius));
        requireFinite(s.center, arg + " center");
        BodySphere b = s;
        b.link = model.linkIndex(link_name);
        model.spheres_.push_back(b);
      }
      return;
    }
    for (const auto& g : model.collision_)
      for (const auto& s : coveringSpheres(g.shape, g.origin, options_.sphere_spacing))
        model.spheres_.push_back({g.link, s.center, s.radius});
  }

  // Links in one rigid group (joined by fixed joints) never collide with each other; nor do
  // groups where one hangs directly off the other by a single joint (adjacent bodies).
  void makeSelfCollisionFilter(RobotModel& model) {
    const int n = model.numLinks();
    std::vector<int> group(n, 0);
    for (int i = 1; i < n; ++i)
      group[i] = model.links_[i].joint >= 0 ? i : group[model.links_[i].parent];
    auto& off = model.self_collision_disabled_;
    off.assign(n, std::vector<bool>(n, false));
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        const int ga = group[a], gb = group[b];
        const bool adjacent = ga == gb || (ga > 0 && group[model.links_[ga].parent] == gb) ||
                              (gb > 0 && group[model.links_[gb].parent] == ga);
        off[a][b] = adjacent;
      }
    for (const auto& [na, nb] : options_.disabled_collision_pairs) {
      const int a = model.linkIndex(na), b = model.linkIndex(nb);
      off[a][b] = off[b][a] = true;
    }
  }

  const urdf::ModelInterface& urdf_;
  const RobotModelOptions& options_;
  std::map<std::string, int> index_;
  std::vector<urdf::LinkConstSharedPtr> urdf_links_;
  std::map<std::string, std::shared_ptr<Mesh>> meshes_;
};

namespace {

/// Deepest element nesting a URDF may have. Real URDFs nest 4-5 levels; the XML parser takes
/// time and stack in proportion to the depth, so a pathological depth is rejected up front.
constexpr int kMaxXmlDepth = 256;

/// Element nesting depth of XML text, by a scan of its tags (comments, declarations and
/// processing instructions skipped; quoted attribute values may hold '>').
int xmlDepth(const std::string& xml) {
  int depth = 0, deepest = 0;
  std::size_t i = 0;
  const std::size_t n = xml.size();
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      const std::size_t end = xml.find("-->", i + 4);
      if (end == std::string::npos) break;
      i = end + 3;
      continue;
    }
    const bool closing = i + 1 < n && xml[i + 1] == '/';
    const bool special = i + 1 < n && (xml[i + 1] == '!' || xml[i + 1] == '?');
    char quote = 0;
    std::size_t j = i + 1;
    for (; j < n; ++j) {
      if (quote) {
        if (xml[j] == quote) quote = 0;
      } else if (xml[j] == '"' || xml[j] == '\'') {
        quote = xml[j];
      } else if (xml[j] == '>') {
        break;
      }
    }
    if (j >= n) break;
    if (!special) {
      if (closing) {
        --depth;
      } else if (xml[j - 1] != '/') {
        deepest = std::max(deepest, ++depth);
      }
    }
    i = j + 1;
  }
  return deepest;
}

}  // namespace

RobotModel RobotModel::fromUrdfString(const std::string& urdf_xml, const std::string& base,
                                      const std::vector<std::string>& tips,
                                      const RobotModelOptions& options) {
  if (urdf_xml.find('<') == std::string::npos)
    throw ModelError("malformed URDF: the text holds no XML element");
  if (xmlDepth(urdf_xml) > kMaxXmlDepth)
    throw ModelError("malformed URDF: elements nest deeper than " + std::to_string(kMaxXmlDepth) +
                     " levels");
  if (!(options.sphere_spacing > 0.0) || !std::isfinite(options.sphere_spacing))
    throw InvalidArgument("sphere_spacing must be positive and finite, got " +
                          std::to_string(options.sphere_spacing));
  UrdfMessageCapture messages;
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_xml);
  if (!urdf || !urdf->getRoot())
    throw ModelError("malformed URDF: urdfdom could not parse it:\n" + messages.text());
  return RobotModelBuilder(*urdf, options).build(base, tips);
}

RobotModel RobotModel::fromUrdfFile(const std::string& path, const std::string& base,
                                    const std::vector<std::string>& tips, RobotModelOptions options) {
  std::ifstream in(path);
  if (!in) throw FileError("cannot read URDF file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (options.base_dir.empty())
    options.base_dir = std::filesystem::absolute(path).parent_path().string();
  try {
    return fromUrdfString(text.str(), base, tips, options);
  } catch (const ModelError& e) {
    throw ModelError("URDF file '" + path + "': " + e.what());  // the message names the file
  }
}

}  // namespace legible
