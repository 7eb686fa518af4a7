// URDF arms through urdfdom: XML errors with their line from tinyxml, urdfdom's own complaints
// (which it logs through console_bridge) captured into the InputError, then the base..tip chain.
#include "sphereguard/io/urdf_robot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <set>
#include <sstream>
#include <string_view>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/core/file_bytes.hpp"
#include "sphereguard/core/world_range.hpp"
#include "sphereguard/io/robot_sources.hpp"

namespace sphereguard {

namespace {

constexpr double kContinuousLimit = 2.0 * std::numbers::pi;  // continuous joints: a turn each way

// Where each <link> and <joint> element starts, from a tinyxml parse of the same text.
struct ElementLines {
  std::map<std::string, std::pair<int, int>> links, joints;
  /// Each joint's parent and child link names, as written (empty when missing).
  std::vector<std::pair<std::string, std::pair<std::string, std::string>>> edges;
};

// The link attribute of a joint's <parent> or <child> element, or "" when there is none.
std::string joint_link(const TiXmlElement& joint, const char* tag) {
  const TiXmlElement* e = joint.FirstChildElement(tag);
  const char* link = e ? e->Attribute("link") : nullptr;
  return link ? link : "";
}

// Refuses a loop of joints (a joint whose child is its own parent, or an ancestor of it) before
// urdfdom sees it: urdfdom links such links to each other by owning pointers and leaks them.
void check_no_loops(const ElementLines& lines, const std::string& source) {
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> children;
  for (const auto& [joint, link] : lines.edges) {
    if (!link.first.empty() && !link.second.empty())
      children[link.first].push_back({joint, link.second});
  }
  std::map<std::string, int> state;  // 1: on the current path, 2: done
  for (const auto& [start, unused] : children) {
    if (state[start] != 0) continue;
    // Iterative depth-first search: (link, index of its next child).
    std::vector<std::pair<std::string, std::size_t>> stack = {{start, 0}};
    state[start] = 1;
    while (!stack.empty()) {
      auto& [link, next] = stack.back();
      const auto it = children.find(link);
      if (it == children.end() || next == it->second.size()) {
        state[link] = 2;
        stack.pop_back();
        continue;
      }
      const auto& [joint, child] = it->second[next++];
      if (state[child] == 1) {
        const auto at = lines.joints.find(joint);
        const std::string where = at == lines.joints.end()
                                      ? source
                                      : source + ":" + std::to_string(at->second.first) + ":" +
                                            std::to_string(at->second.second);
        throw InputError(
            where + ": joint '" + joint + "' closes a loop (its child link '" + child + "' is " +
            (child == link ? "its parent" : "an ancestor of its parent '" + link + "'") +
            "): a URDF must be a tree");
      }
      if (state[child] == 0) {
        state[child] = 1;
        stack.push_back({child, 0});
      }
    }
  }
}

// Refuses text that is not UTF-8 (a stray or truncated multi-byte sequence) or holds a NUL byte:
// tinyxml 2.6 trusts a UTF-8 lead byte's length and reads past the end of the text.
void check_utf8(const std::string& text, const std::string& source) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto lead = static_cast<unsigned char>(text[i]);
    const std::size_t length = lead < 0x80           ? 1
                               : (lead >> 5) == 0x6  ? 2
                               : (lead >> 4) == 0xe  ? 3
                               : (lead >> 3) == 0x1e ? 4
                                                     : 0;
    bool ok = length > 0 && lead != 0 && i + length <= text.size();
    for (std::size_t k = 1; ok && k < length; ++k)
      ok = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (!ok) {
      char byte[8];
      std::snprintf(byte, sizeof byte, "0x%02x", lead);
      throw InputError(source + ":" + std::to_string(line) + ":" + std::to_string(column) +
                       ": invalid text: byte " + byte +
                       (lead == 0 ? " (NUL)" : " does not start a complete UTF-8 character") +
                       "; expected UTF-8 XML");
    }
    if (lead == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
    i += length;
  }
}

constexpr int kMaxXmlDepth = 256;  // tinyxml parses elements recursively: bound its stack

// Scans the markup before tinyxml sees it: element nesting deeper than kMaxXmlDepth (tinyxml
// would overflow the stack) and DOCTYPE or ENTITY declarations (entity expansion, the "billion
// laughs" file; a URDF needs neither) are refused with their line.
void check_xml_shape(const std::string& text, const std::string& source) {
  int line = 1, depth = 0;
  auto fail = [&](const std::string& message) {
    throw InputError(source + ":" + std::to_string(line) + ": " + message);
  };
  // Moves i past `end` (counting lines); false when the text ends first.
  auto skip_past = [&](std::size_t& i, std::string_view end) {
    const std::size_t at = text.find(end, i);
    const std::size_t stop = at == std::string::npos ? text.size() : at + end.size();
    for (; i < stop; ++i) line += text[i] == '\n';
    return at != std::string::npos;
  };
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] != '<') {
      line += text[i++] == '\n';
      continue;
    }
    const std::string_view rest = std::string_view(text).substr(i);
    if (rest.starts_with("<!--")) {
      if (!skip_past(i, "-->")) return;
    } else if (rest.starts_with("<![CDATA[")) {
      if (!skip_past(i, "]]>")) return;
    } else if (rest.starts_with("<!DOCTYPE") || rest.starts_with("<!ENTITY")) {
      fail(std::string("a <!") + (rest[2] == 'D' ? "DOCTYPE" : "ENTITY") +
           "> declaration: DOCTYPE and ENTITY declarations are not accepted (entity expansion, "
           "as in a 'billion laughs' file); a URDF needs none");
    } else if (rest.starts_with("<!") || rest.starts_with("<?") || rest.starts_with("</")) {
      if (rest[1] == '/') --depth;
      if (!skip_past(i, ">")) return;
    } else {
      // A start tag: up to its '>' outside quoted attribute values; "/>" closes it at once.
      const int start_line = line;
      char quote = 0, previous = 0;
      for (++i; i < text.size(); ++i) {
        const char c = text[i];
        line += c == '\n';
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
        previous = c;
      }
      if (i >= text.size()) return;  // unterminated: tinyxml reports it
      ++i;
      if (previous != '/' && ++depth > kMaxXmlDepth) {
        line = start_line;
        fail("XML nesting deeper than " + std::to_string(kMaxXmlDepth) +
             " levels (expected a URDF: robot, link, collision, geometry, ...)");
      }
    }
  }
}

// Refuses a '%' in any attribute value: urdfdom hands some messages that quote a value (a vector
// it cannot read, a radius that is not a number) to console_bridge as the printf format itself, so
// "%s" in a value reads arbitrary memory there (a fuzzer finding). No URDF quantity needs a '%'.
void check_no_percent(const TiXmlDocument& doc, const std::string& source) {
  // Depth first in document order, so that the first offending element is the one named.
  std::vector<const TiXmlElement*> stack;
  auto push_children = [&stack](const TiXmlNode& parent) {
    const std::size_t first = stack.size();
    for (const TiXmlElement* c = parent.FirstChildElement(); c; c = c->NextSiblingElement())
      stack.push_back(c);
    std::reverse(stack.begin() + static_cast<std::ptrdiff_t>(first), stack.end());
  };
  push_children(doc);
  while (!stack.empty()) {
    const TiXmlElement* e = stack.back();
    stack.pop_back();
    for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      if (std::string_view(a->Value()).find('%') == std::string_view::npos) continue;
      throw InputError(source + ":" + std::to_string(e->Row()) + ":" + std::to_string(e->Column()) +
                       ": <" + e->ValueStr() + "> attribute '" + a->Name() +
                       "' holds a '%': not accepted (the URDF reader, urdfdom, would "
                       "take it for printf format text); expected numbers, names or file paths "
                       "without '%'");
    }
    push_children(*e);
  }
}

// Parses the XML (InputError with line and column if it is not well formed) and records where
// the robot's link and joint elements are.
ElementLines xml_lines(const std::string& text, const std::string& source) {
  check_utf8(text, source);
  check_xml_shape(text, source);
  TiXmlDocument doc;
  doc.Parse(text.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) {
    const int row = std::max(doc.ErrorRow(), 1), col = std::max(doc.ErrorCol(), 1);
    throw InputError(source + ":" + std::to_string(row) + ":" + std::to_string(col) +
                     ": invalid XML: " + doc.ErrorDesc());
  }
  check_no_percent(doc, source);
  ElementLines lines;
  // The first <robot> element, as urdfdom takes it (not merely the first element).
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw InputError(source + ": invalid URDF: no <robot> element");
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    const std::string tag = e->ValueStr();
    auto& map = tag == "link" ? lines.links : lines.joints;
    if (tag == "link" || tag == "joint") map.emplace(name, std::make_pair(e->Row(), e->Column()));
    if (tag == "joint")
      lines.edges.push_back({name, {joint_link(*e, "parent"), joint_link(*e, "child")}});
  }
  check_no_loops(lines, source);
  return lines;
}

// Collects what urdfdom logs while it parses; restores the previous handler when destroyed.
// console_bridge's handler is global, so parses are serialised.
class LogCapture : public console_bridge::OutputHandler {
 public:
  LogCapture() { console_bridge::useOutputHandler(this); }
  ~LogCapture() override { console_bridge::restorePreviousOutputHandler(); }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      errors.push_back(text);
    } else if (level == console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      warnings.push_back(text);
    }
  }

  std::vector<std::string> errors, warnings;
};

std::mutex& parse_mutex() {
  static std::mutex mutex;
  return mutex;
}

class Builder {
 public:
  Builder(const std::string& source, ElementLines lines)
      : source_(source), lines_(std::move(lines)) {}

  // "<source>:<line>:<col>: joint 'name'" (the line when the element was found).
  std::string joint_where(const std::string& name) const {
    return where(lines_.joints, "joint", name);
  }
  std::string link_where(const std::string& name) const {
    return where(lines_.links, "link", name);
  }

  // The first "[name]" in urdfdom's message that names a joint or link, located in the file.
  std::string locate(const std::string& message) const {
    std::size_t open = message.find('[');
    while (open != std::string::npos) {
      const std::size_t close = message.find(']', open);
      if (close == std::string::npos) break;
      const std::string name = message.substr(open + 1, close - open - 1);
      for (const auto* map : {&lines_.joints, &lines_.links}) {
        const auto it = map->find(name);
        if (it != map->end()) {
          return source_ + ":" + std::to_string(it->second.first) + ":" +
                 std::to_string(it->second.second);
        }
      }
      open = message.find('[', close);
    }
    return source_;
  }

  int link_line(const std::string& name) const {
    const auto it = lines_.links.find(name);
    return it == lines_.links.end() ? 0 : it->second.first;
  }

  const std::string& source() const { return source_; }

 private:
  std::string where(const std::map<std::string, std::pair<int, int>>& map, const char* kind,
                    const std::string& name) const {
    const auto it = map.find(name);
    std::string out = source_;
    if (it != map.end()) {
      out += ":" + std::to_string(it->second.first) + ":" + std::to_string(it->second.second);
    }
    return out + ": " + kind + " '" + name + "'";
  }

  std::string source_;
  ElementLines lines_;
};

Eigen::Isometry3d to_isometry(const urdf::Pose& pose, const std::string& what) {
  const double values[7] = {pose.position.x, pose.position.y, pose.position.z, pose.rotation.x,
                            pose.rotation.y, pose.rotation.z, pose.rotation.w};
  for (double v : values) {
    if (!std::isfinite(v)) throw InputError(what + " origin: expected finite numbers");
  }
  for (int k = 0; k < 3; ++k) require_extent(std::fabs(values[k]), what + " origin xyz");
  Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  if (!(rotation.norm() > 0.5)) throw InputError(what + " origin: expected a valid rotation");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rotation.normalized().toRotationMatrix();
  X.translation() = Vec3(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    default:
      return "of unknown type";
  }
}

// The base..tip path: the links from base to tip and the joints between them (joint i joins
// links i and i + 1).
void chain_path(const urdf::ModelInterface& urdf, const Builder& b, const std::string& base,
                const std::string& tip, std::vector<urdf::LinkConstSharedPtr>& links,
                std::vector<urdf::JointConstSharedPtr>& joints) {
  std::string names;
  for (const auto& [name, link] : urdf.links_) names += (names.empty() ? "" : ", ") + name;
  if (!urdf.getLink(base)) {
    throw InputError(b.source() + ": base_link '" + base + "' is not a link of robot '" +
                     urdf.getName() + "' (links: " + names + ")");
  }
  urdf::LinkConstSharedPtr link = urdf.getLink(tip);
  if (!link) {
    throw InputError(b.source() + ": tip_link '" + tip + "' is not a link of robot '" +
                     urdf.getName() + "' (links: " + names + ")");
  }
  std::string walked = tip;
  links.push_back(link);
  while (link->name != base) {
    const urdf::JointConstSharedPtr joint = link->parent_joint;
    const urdf::LinkConstSharedPtr parent = link->getParent();
    if (!joint || !parent || links.size() > urdf.links_.size()) {
      throw InputError(b.link_where(tip) + ": tip_link is not below base_link '" + base +
                       "': its chain up to the root is " + walked);
    }
    joints.push_back(joint);
    links.push_back(parent);
    link = parent;
    walked += " <- " + link->name;
  }
  std::reverse(links.begin(), links.end());
  std::reverse(joints.begin(), joints.end());
}

Joint movable_joint(const urdf::Joint& j, const Eigen::Isometry3d& origin, const Builder& b) {
  const std::string where = b.joint_where(j.name);
  if (j.mimic) throw InputError(where + ": mimic joints are not supported in the base..tip chain");
  double lower = -kContinuousLimit, upper = kContinuousLimit;
  if (j.type == urdf::Joint::REVOLUTE) {
    if (!j.limits) throw InputError(where + ": a revolute joint needs <limit lower upper>");
    lower = j.limits->lower;
    upper = j.limits->upper;
    if (!std::isfinite(lower) || !std::isfinite(upper) || lower > upper) {
      std::ostringstream text;
      text << where << ": limits: expected finite lower <= upper, got lower " << lower << " upper "
           << upper << " (rad)";
      throw InputError(text.str());
    }
  }
  const Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
  if (!axis.allFinite() || axis.stableNorm() < 1e-9) {
    throw InputError(where + ": axis: expected a non-zero direction");
  }
  try {
    return axis_joint(origin, axis.stableNormalized(), lower, upper, j.name);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

LinkGeometry make_collision(const urdf::Collision& c, const std::string& link_name, int index,
                            const Builder& b) {
  LinkGeometry out;
  out.name = c.name.empty() ? link_name + "_" + std::to_string(index) : c.name;
  out.link_name = link_name;
  out.line = b.link_line(link_name);
  const std::string what = b.link_where(link_name) + " collision '" + out.name + "'";
  out.X_LG = to_isometry(c.origin, what);
  if (!c.geometry) throw InputError(what + ": expected a <geometry>");
  auto positive = [&](double value, const char* field) {
    if (!(std::isfinite(value) && value > 0.0)) {
      throw InputError(what + " " + field + ": expected a positive number, got " +
                       std::to_string(value));
    }
    require_extent(value, what + " " + field);
  };
  switch (c.geometry->type) {
    case urdf::Geometry::SPHERE: {
      out.shape = LinkGeometry::Shape::kSphere;
      out.radius = std::static_pointer_cast<urdf::Sphere>(c.geometry)->radius;
      positive(out.radius, "sphere radius");
      break;
    }
    case urdf::Geometry::BOX: {
      out.shape = LinkGeometry::Shape::kBox;
      const urdf::Vector3& d = std::static_pointer_cast<urdf::Box>(c.geometry)->dim;
      out.size = Vec3(d.x, d.y, d.z);
      for (int k = 0; k < 3; ++k) positive(out.size[k], "box size");
      break;
    }
    case urdf::Geometry::CYLINDER: {
      out.shape = LinkGeometry::Shape::kCylinder;
      const auto cylinder = std::static_pointer_cast<urdf::Cylinder>(c.geometry);
      out.radius = cylinder->radius;
      out.length = cylinder->length;
      positive(out.radius, "cylinder radius");
      positive(out.length, "cylinder length");
      break;
    }
    case urdf::Geometry::MESH: {
      out.shape = LinkGeometry::Shape::kMesh;
      const auto mesh = std::static_pointer_cast<urdf::Mesh>(c.geometry);
      out.mesh_filename = mesh->filename;
      out.mesh_scale = Vec3(mesh->scale.x, mesh->scale.y, mesh->scale.z);
      for (int k = 0; k < 3; ++k) positive(out.mesh_scale[k], "mesh scale");
      break;
    }
    default:
      throw InputError(what + ": unknown geometry type");
  }
  return out;
}

}  // namespace

UrdfRobot parse_urdf_robot(const std::string& text, const std::string& source,
                           const std::string& base_link, const std::string& tip_link) {
  const Builder b(source, xml_lines(text, source));
  UrdfRobot robot;
  robot.source = source;
  urdf::ModelInterfaceSharedPtr urdf;
  {
    const std::lock_guard<std::mutex> lock(parse_mutex());
    LogCapture log;
    try {
      urdf = urdf::parseURDF(text);
    } catch (const std::exception& e) {
      log.errors.push_back(e.what());
    }
    if (!log.errors.empty() || !urdf) {
      std::string message;
      for (const std::string& e : log.errors) message += (message.empty() ? "" : "; ") + e;
      if (message.empty()) message = "urdfdom could not read the robot";
      throw InputError(b.locate(message) + ": invalid URDF: " + message);
    }
    robot.warnings = log.warnings;
  }

  // urdfdom keeps only the last parent of a link that is the child of several joints: refuse it.
  std::map<std::string, std::vector<std::string>> parents;
  for (const auto& [name, joint] : urdf->joints_) parents[joint->child_link_name].push_back(name);
  for (const auto& [child, joints] : parents) {
    if (joints.size() < 2) continue;
    std::string list;
    for (const std::string& j : joints) list += (list.empty() ? "" : ", ") + j;
    throw InputError(b.link_where(child) + ": the child of " + std::to_string(joints.size()) +
                     " joints (" + list + "): a URDF must be a tree (no loops, one parent a link)");
  }

  std::vector<urdf::LinkConstSharedPtr> path;
  std::vector<urdf::JointConstSharedPtr> path_joints;
  chain_path(*urdf, b, base_link, tip_link, path, path_joints);

  RobotModel& model = robot.model;
  model.name = urdf->getName();
  model.tool = Tool{};
  LinkFrames& frames = robot.frames;
  frames.chain.push_back(base_link);
  frames.attached[base_link] = {0, Eigen::Isometry3d::Identity()};
  std::set<std::string> on_path = {base_link};
  Eigen::Isometry3d X_acc = Eigen::Isometry3d::Identity();  // last chain frame -> current link
  for (std::size_t i = 0; i < path_joints.size(); ++i) {
    const urdf::Joint& j = *path_joints[i];
    const std::string& child = path[i + 1]->name;
    on_path.insert(child);
    const Eigen::Isometry3d origin =
        X_acc * to_isometry(j.parent_to_joint_origin_transform, b.joint_where(j.name));
    if (j.type == urdf::Joint::FIXED) {
      X_acc = origin;
      frames.attached[child] = {model.num_joints(), X_acc};
      continue;
    }
    if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS) {
      throw InputError(b.joint_where(j.name) + ": the joint is " + joint_type_name(j.type) +
                       "; only revolute, continuous and fixed joints are supported between "
                       "base_link and tip_link");
    }
    model.joints.push_back(movable_joint(j, origin, b));
    X_acc = Eigen::Isometry3d::Identity();
    frames.chain.push_back(child);
    frames.attached[child] = {model.num_joints(), X_acc};
  }
  if (model.joints.empty()) {
    throw InputError(b.link_where(tip_link) +
                     ": no revolute or continuous joint between base_link '" + base_link +
                     "' and tip_link '" + tip_link + "'");
  }
  // Links hanging off the path through fixed joints ride on the chain link they hang from.
  std::vector<urdf::LinkConstSharedPtr> stack(path.begin(), path.end());
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    const LinkAttachment parent = frames.attached.at(link->name);
    for (const urdf::JointSharedPtr& j : link->child_joints) {
      if (on_path.count(j->child_link_name) || j->type != urdf::Joint::FIXED) continue;
      const urdf::LinkConstSharedPtr child = urdf->getLink(j->child_link_name);
      if (!child || frames.attached.count(child->name)) continue;
      frames.attached[child->name] = {
          parent.link,
          parent.X_LA * to_isometry(j->parent_to_joint_origin_transform, b.joint_where(j->name))};
      stack.push_back(child);
    }
  }
  // The tip link is the flange: fold fixed joints after the last movable joint into its X_JL.
  const int n = model.num_joints();
  if (X_acc.matrix() != Eigen::Matrix4d::Identity()) {
    model.joints.back().X_JL = model.joints.back().X_JL * X_acc;
    const Eigen::Isometry3d X_tip_inv = X_acc.inverse(Eigen::Isometry);
    for (auto& [name, a] : frames.attached) {
      if (a.link == n) a.X_LA = X_tip_inv * a.X_LA;
    }
    frames.attached[tip_link].X_LA = Eigen::Isometry3d::Identity();
    frames.chain.back() = tip_link;
  }
  try {
    validate_robot_model(model);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }

  // Collision elements in the order their links appear in the file.
  std::vector<urdf::LinkSharedPtr> links;
  urdf->getLinks(links);
  std::stable_sort(links.begin(), links.end(), [&](const auto& l, const auto& r) {
    return b.link_line(l->name) < b.link_line(r->name);
  });
  for (const urdf::LinkSharedPtr& link : links) {
    const LinkAttachment* a = frames.find(link->name);
    for (std::size_t i = 0; i < link->collision_array.size(); ++i) {
      if (!link->collision_array[i]) continue;
      LinkGeometry c =
          make_collision(*link->collision_array[i], link->name, static_cast<int>(i), b);
      if (a) {
        c.link = a->link;
        c.X_LG = a->X_LA * c.X_LG;
      }
      robot.collisions.push_back(std::move(c));
    }
  }
  return robot;
}

UrdfRobot load_urdf_robot(const std::filesystem::path& path, const std::string& base_link,
                          const std::string& tip_link) {
  return parse_urdf_robot(read_text_file(path, "URDF file"), path.string(), base_link, tip_link);
}

}  // namespace sphereguard
