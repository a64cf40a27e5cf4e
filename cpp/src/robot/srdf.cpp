// SRDF parsing (TinyXML, the parser urdfdom itself uses), planning-group resolution against the
// URDF tree, and applying the self-collision matrix and group states to a RobotModel.
#include "legible/robot/srdf.hpp"

#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "legible/core/errors.hpp"

namespace legible {
namespace {

bool isXmlText(const std::string& s) {
  const auto i = s.find_first_not_of(" \t\r\n");
  return i != std::string::npos && s[i] == '<';
}

std::string readText(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw FileError("cannot read " + what + " file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string where(const Srdf& srdf, const TiXmlElement* e) {
  return "SRDF " + srdf.source + ", <" + e->ValueStr() + "> on line " + std::to_string(e->Row());
}

std::string requiredAttribute(const Srdf& srdf, const TiXmlElement* e, const char* name) {
  const char* value = e->Attribute(name);
  if (!value || !*value) throw ModelError(where(srdf, e) + ": missing attribute '" + name + "'");
  return value;
}

SrdfGroup parseGroup(const Srdf& srdf, const TiXmlElement* e) {
  SrdfGroup g;
  g.name = requiredAttribute(srdf, e, "name");
  for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    const std::string tag = c->ValueStr();
    if (tag == "chain")
      g.chains.emplace_back(requiredAttribute(srdf, c, "base_link"), requiredAttribute(srdf, c, "tip_link"));
    else if (tag == "joint")
      g.joints.push_back(requiredAttribute(srdf, c, "name"));
    else if (tag == "link")
      g.links.push_back(requiredAttribute(srdf, c, "name"));
    else if (tag == "group")
      g.subgroups.push_back(requiredAttribute(srdf, c, "name"));
  }
  return g;
}

SrdfGroupState parseGroupState(const Srdf& srdf, const TiXmlElement* e) {
  SrdfGroupState s;
  s.name = requiredAttribute(srdf, e, "name");
  s.group = requiredAttribute(srdf, e, "group");
  for (const TiXmlElement* j = e->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const std::string joint = requiredAttribute(srdf, j, "name");
    const std::string text = requiredAttribute(srdf, j, "value");
    // Multi-DOF joints list several numbers; the chains we build only hold one-DOF joints.
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || !std::isfinite(value))
      throw ModelError(where(srdf, j) + ": joint '" + joint + "' of state '" + s.name +
                       "' has a non-numeric value '" + text + "'");
    s.values.emplace_back(joint, value);
  }
  return s;
}

void checkSubgroups(const Srdf& srdf, const SrdfGroup& g, std::vector<std::string>& path) {
  if (std::find(path.begin(), path.end(), g.name) != path.end()) {
    std::string cycle;
    for (const auto& n : path) cycle += n + " -> ";
    throw ModelError("SRDF " + srdf.source + ": group '" + g.name + "' includes itself (" + cycle + g.name + ")");
  }
  path.push_back(g.name);
  for (const auto& sub : g.subgroups) checkSubgroups(srdf, srdf.group(sub), path);
  path.pop_back();
}

urdf::ModelInterfaceSharedPtr parseUrdfText(const std::string& text) {
  const auto urdf = urdf::parseURDF(text);
  if (!urdf || !urdf->getRoot())
    throw ModelError("malformed URDF: urdfdom could not parse it (see its message on stderr)");
  return urdf;
}

/// The links from `link` up to the root, `link` first.
std::vector<std::string> ancestry(const urdf::ModelInterface& urdf, const std::string& link) {
  std::vector<std::string> out;
  for (auto l = urdf.getLink(link); l; l = l->getParent()) out.push_back(l->name);
  return out;
}

struct GroupContents {
  std::vector<std::string> anchors;  ///< links the base must be above: chain bases, joint parents
  std::vector<std::string> members;  ///< chain tips, joint children, listed links (in order)
  std::vector<std::string> moving_joints;  ///< listed non-fixed joints
};

void collect(const Srdf& srdf, const SrdfGroup& g, const urdf::ModelInterface& urdf, GroupContents& out) {
  const auto requireLink = [&](const std::string& link) {
    if (!urdf.getLink(link))
      throw ModelError("SRDF " + srdf.source + ": group '" + g.name + "' names link '" + link +
                       "', which URDF '" + urdf.getName() + "' does not have");
  };
  for (const auto& [base, tip] : g.chains) {
    requireLink(base);
    requireLink(tip);
    out.anchors.push_back(base);
    out.members.push_back(tip);
  }
  for (const auto& name : g.joints) {
    const auto joint = urdf.getJoint(name);
    if (!joint)
      throw ModelError("SRDF " + srdf.source + ": group '" + g.name + "' names joint '" + name +
                       "', which URDF '" + urdf.getName() + "' does not have");
    out.anchors.push_back(joint->parent_link_name);
    out.members.push_back(joint->child_link_name);
    if (joint->type != urdf::Joint::FIXED) out.moving_joints.push_back(name);
  }
  for (const auto& link : g.links) {
    requireLink(link);
    out.members.push_back(link);
  }
  for (const auto& sub : g.subgroups) collect(srdf, srdf.group(sub), urdf, out);
}

struct GroupResolution {
  std::string base;
  std::vector<std::string> tips;
  std::vector<std::string> moving_joints;
};

GroupResolution resolveGroup(const Srdf& srdf, const std::string& name, const urdf::ModelInterface& urdf) {
  GroupContents c;
  collect(srdf, srdf.group(name), urdf, c);
  if (c.members.empty())
    throw ModelError("SRDF " + srdf.source + ": group '" + name + "' has no chain, joint or link");
  // A group of links only (a gripper) hangs off the parent of its links.
  if (c.anchors.empty())
    for (const auto& link : c.members)
      if (const auto parent = urdf.getLink(link)->getParent()) c.anchors.push_back(parent->name);
  if (c.anchors.empty())
    throw ModelError("SRDF " + srdf.source + ": group '" + name + "' holds only the URDF root; it has no chain");
  GroupResolution r;
  for (const auto& candidate : ancestry(urdf, c.anchors.front())) {
    const bool above_all = std::all_of(c.anchors.begin(), c.anchors.end(), [&](const std::string& a) {
      const auto up = ancestry(urdf, a);
      return std::find(up.begin(), up.end(), candidate) != up.end();
    });
    if (above_all) {
      r.base = candidate;
      break;
    }
  }
  // Up to the root across fixed joints: poses are then in the URDF's root frame, the model
  // frame MoveIt plans in (MotionBenchMaker's UR5 stands on a fixed 0.91 m pedestal link).
  for (auto l = urdf.getLink(r.base); l->getParent() && l->parent_joint->type == urdf::Joint::FIXED;
       l = l->getParent())
    r.base = l->getParent()->name;
  for (const auto& link : c.members) {
    if (link == r.base || std::find(r.tips.begin(), r.tips.end(), link) != r.tips.end()) continue;
    const bool has_member_below = std::any_of(c.members.begin(), c.members.end(), [&](const std::string& other) {
      if (other == link) return false;
      const auto up = ancestry(urdf, other);
      return std::find(up.begin() + 1, up.end(), link) != up.end();
    });
    const auto up = ancestry(urdf, link);
    const bool below_base = std::find(up.begin() + 1, up.end(), r.base) != up.end();
    if (!has_member_below && below_base) r.tips.push_back(link);
  }
  if (r.tips.empty())
    throw ModelError("SRDF " + srdf.source + ": group '" + name + "' has no link below its base '" + r.base + "'");
  r.moving_joints = c.moving_joints;
  return r;
}

}  // namespace

const SrdfGroup& Srdf::group(const std::string& name) const {
  for (const auto& g : groups)
    if (g.name == name) return g;
  std::string known;
  for (const auto& g : groups) known += (known.empty() ? "" : ", ") + g.name;
  throw ModelError("SRDF " + source + " has no group '" + name + "'; groups: " + (known.empty() ? "none" : known));
}

Srdf parseSrdf(const std::string& path_or_xml) {
  Srdf srdf;
  std::string text;
  if (isXmlText(path_or_xml)) {
    text = path_or_xml;
    srdf.source = "<SRDF text>";
  } else {
    text = readText(path_or_xml, "SRDF");
    srdf.source = "'" + path_or_xml + "'";
  }
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error())
    throw ModelError("malformed SRDF " + srdf.source + ": " + doc.ErrorDesc() + " (line " +
                     std::to_string(doc.ErrorRow()) + ")");
  const TiXmlElement* root = doc.RootElement();
  if (!root || root->ValueStr() != "robot")
    throw ModelError("malformed SRDF " + srdf.source + ": the root element must be <robot>");
  if (const char* name = root->Attribute("name")) srdf.robot_name = name;
  for (const TiXmlElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->ValueStr();
    if (tag == "group") {
      srdf.groups.push_back(parseGroup(srdf, e));
    } else if (tag == "group_state") {
      srdf.group_states.push_back(parseGroupState(srdf, e));
    } else if (tag == "disable_collisions") {
      SrdfDisabledPair p{requiredAttribute(srdf, e, "link1"), requiredAttribute(srdf, e, "link2"), ""};
      if (const char* reason = e->Attribute("reason")) p.reason = reason;
      srdf.disabled_collisions.push_back(std::move(p));
    }
  }
  std::vector<std::string> path;
  for (const auto& g : srdf.groups) checkSubgroups(srdf, g, path);
  for (const auto& s : srdf.group_states) {
    try {
      srdf.group(s.group);
    } catch (const ModelError& e) {
      throw ModelError("group state '" + s.name + "': " + e.what());
    }
  }
  return srdf;
}

std::pair<std::string, std::vector<std::string>> srdfGroupChains(const Srdf& srdf, const std::string& group,
                                                                  const std::string& urdf_path_or_xml) {
  const std::string text = isXmlText(urdf_path_or_xml) ? urdf_path_or_xml : readText(urdf_path_or_xml, "URDF");
  const auto r = resolveGroup(srdf, group, *parseUrdfText(text));
  return {r.base, r.tips};
}

RobotModel applySrdf(RobotModel model, const Srdf& srdf) {
  std::map<std::string, int> index;
  for (int i = 0; i < model.numLinks(); ++i) index[model.links_[i].name] = i;
  for (const auto& p : srdf.disabled_collisions) {
    const auto a = index.find(p.link1), b = index.find(p.link2);
    if (a == index.end() || b == index.end()) continue;
    model.self_collision_disabled_[a->second][b->second] = true;
    model.self_collision_disabled_[b->second][a->second] = true;
  }
  for (const auto& s : srdf.group_states) {
    const bool taken = std::any_of(model.named_states_.begin(), model.named_states_.end(),
                                   [&](const auto& named) { return named.first == s.name; });
    if (taken) continue;
    Vector q(model.dof());
    bool complete = true;
    for (int j = 0; j < model.dof() && complete; ++j) {
      const auto it = std::find_if(s.values.begin(), s.values.end(),
                                   [&](const auto& v) { return v.first == model.joints_[j].name; });
      if (it == s.values.end())
        complete = false;
      else
        q[j] = it->second;
    }
    if (complete) model.named_states_.emplace_back(s.name, q);
  }
  return model;
}

RobotModel robotModelWithSrdf(const std::string& urdf_path_or_xml, const std::string& srdf_path_or_xml,
                              const std::string& group, const std::string& base,
                              const std::vector<std::string>& tips, const RobotModelOptions& options) {
  const Srdf srdf = parseSrdf(srdf_path_or_xml);
  const bool urdf_is_text = isXmlText(urdf_path_or_xml);
  std::string chain_base = base;
  std::vector<std::string> chain_tips = tips;
  std::vector<std::string> group_joints;
  if (!group.empty()) {
    if (!base.empty() || !tips.empty())
      throw InvalidArgument("give an SRDF group or base and tip(s), not both");
    const std::string text = urdf_is_text ? urdf_path_or_xml : readText(urdf_path_or_xml, "URDF");
    auto r = resolveGroup(srdf, group, *parseUrdfText(text));
    chain_base = r.base;
    chain_tips = r.tips;
    group_joints = r.moving_joints;
  }
  RobotModel model = urdf_is_text
                         ? RobotModel::fromUrdfString(urdf_path_or_xml, chain_base, chain_tips, options)
                         : RobotModel::fromUrdfFile(urdf_path_or_xml, chain_base, chain_tips, options);
  if (!group_joints.empty()) {
    const auto names = model.jointNames();
    std::string missing, extra;
    for (const auto& j : group_joints)
      if (std::find(names.begin(), names.end(), j) == names.end()) missing += (missing.empty() ? "" : ", ") + j;
    for (const auto& j : names)
      if (std::find(group_joints.begin(), group_joints.end(), j) == group_joints.end())
        extra += (extra.empty() ? "" : ", ") + j;
    if (!missing.empty() || !extra.empty())
      throw ModelError("SRDF group '" + group + "' does not form chains from '" + chain_base +
                       "': the chains to its tips " + (extra.empty() ? "" : "also move " + extra) +
                       (!extra.empty() && !missing.empty() ? " and " : "") +
                       (missing.empty() ? "" : "miss " + missing));
  }
  return applySrdf(std::move(model), srdf);
}

}  // namespace legible
