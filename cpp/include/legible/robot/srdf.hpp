// Srdf: the semantic robot description MoveIt keeps beside a URDF. A URDF says what the robot
// is; the SRDF says how to plan for it: planning groups (which chains move together), named
// configurations of a group ("ready", "home"), and the link pairs whose collisions are never
// checked, the self-collision matrix that a tool such as the MoveIt Setup Assistant computed by
// sampling (links adjacent in the tree, always in contact, or unable ever to touch).
//
// Without that matrix a robot whose links are covered by many spheres (a "spherized" URDF)
// checks every non-adjacent pair, and spheres of neighbouring links that overlap by design make
// ordinary configurations look self-colliding. The SRDF is applied to a RobotModel that was
// built from the URDF: the decisions (which pairs are off, which states exist) end up in the
// model, where every checker reads them. The parser is C++ (TinyXML, which urdfdom already
// links) rather than Python so that C++ code (gtests, the C++ benchmarks against VAMP) builds
// the same robot with the same self-collision matrix as Robot.from_urdf(srdf=).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "legible/robot/robot_model.hpp"

namespace legible {

/// A planning group: chains (base link, tip link), joints, links and other groups it includes.
struct SrdfGroup {
  std::string name;
  std::vector<std::pair<std::string, std::string>> chains;
  std::vector<std::string> joints;
  std::vector<std::string> links;
  std::vector<std::string> subgroups;
};

/// A named configuration of a group: joint name -> value.
struct SrdfGroupState {
  std::string group;
  std::string name;
  std::vector<std::pair<std::string, double>> values;
};

/// A pair of links whose collisions are not checked, with the reason the SRDF gives
/// ("Adjacent", "Never", "Default", ...).
struct SrdfDisabledPair {
  std::string link1, link2, reason;
};

struct Srdf {
  std::string robot_name;
  std::string source;  ///< file path, or "<SRDF text>", for messages
  std::vector<SrdfGroup> groups;
  std::vector<SrdfGroupState> group_states;
  std::vector<SrdfDisabledPair> disabled_collisions;

  /// The group called `name`; throws ModelError listing the known groups.
  const SrdfGroup& group(const std::string& name) const;
};

/// Parses SRDF text (a string whose first non-blank character is '<') or reads the file at
/// `path_or_xml`. Throws FileError for unreadable files and ModelError (naming the source and
/// the element) for malformed XML, a root other than <robot>, missing attributes, non-numeric
/// joint values and subgroup cycles.
Srdf parseSrdf(const std::string& path_or_xml);

/// The base link and tip links of a group, for RobotModel::fromUrdf*. A <chain> gives its
/// ends. Joints and links (also through subgroups) give as base the deepest link that is an
/// ancestor of every joint's parent link (and of every chain's base), and as tips the group's
/// links (a joint contributes its child link) that have no other group link below them, in the
/// order the group lists them. The base then moves up across fixed joints as far as it can
/// (to the URDF root when only fixed joints lie above it), so that link poses are in the frame
/// MoveIt calls the model frame, the one planning scenes are written in. `urdf_path_or_xml` is the robot's URDF (file or text). Throws
/// ModelError for an unknown group, links or joints missing from the URDF, or an empty group.
std::pair<std::string, std::vector<std::string>> srdfGroupChains(const Srdf& srdf,
                                                                  const std::string& group,
                                                                  const std::string& urdf_path_or_xml);

/// Returns `model` with the SRDF applied: every disabled pair whose two links are in the model
/// joins its self-collision filter (pairs naming links outside the selected chains are skipped,
/// as an SRDF describes the whole robot), and every group state that gives a value to each of
/// the model's joints becomes a named state (values of other joints are ignored; when two
/// states share a name the first is kept).
RobotModel applySrdf(RobotModel model, const Srdf& srdf);

/// A robot model from a URDF (file or text) and its SRDF (file or text). With a non-empty
/// `group` the chains come from srdfGroupChains and `base` / `tips` must be empty; a group
/// listed by joints must then be exactly the model's actuated joints (ModelError naming the
/// difference otherwise). Without `group`, `base` and `tips` select the chains as in
/// RobotModel::fromUrdfFile. Then applySrdf.
RobotModel robotModelWithSrdf(const std::string& urdf_path_or_xml, const std::string& srdf_path_or_xml,
                              const std::string& group, const std::string& base,
                              const std::vector<std::string>& tips, const RobotModelOptions& options = {});

}  // namespace legible
