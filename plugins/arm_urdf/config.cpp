#include "config.h"

#include <console_bridge/console.h>
#include <sys/stat.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "arm_dh/config.h"
#include "common/driver_config.h"
#include "common/driver_support.h"

namespace grasp::arm_urdf {
namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& message) { throw std::invalid_argument(message); }

// A URDF larger than this is refused before it is read: the largest robot descriptions
// (humanoids with inline meshes aside) are a few hundred kB.
constexpr std::streamoff kMaxUrdfBytes = 16 << 20;

// urdfdom reports why a document is refused through console_bridge (to stderr by default);
// while one document is parsed, its errors are collected here instead, for last_error. The
// handler is process-global, hence the lock.
class Collect : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

// Deepest element nesting a URDF may have. A robot description nests five deep
// (robot > link > visual > geometry > mesh); xacro output and simulator extensions add a few.
// urdfdom's XML parser (TinyXML) descends recursively, one stack frame chain per level, so a
// document nested 100,000 deep (700 kB) overflows any thread's stack: the depth is counted
// before the parser sees it.
constexpr int kMaxXmlDepth = 64;

// How deep `xml`'s elements nest, counted as far as the first level over `limit` (comments,
// CDATA, processing instructions and the DOCTYPE skipped; quoted attribute values may hold '>').
// Malformed text is not judged here: the parser refuses it with its own reason.
int xml_depth(const std::string& xml, int limit) {
  int depth = 0, deepest = 0;
  const size_t n = xml.size();
  auto skip_past = [&](size_t from, const char* end) {
    const size_t at = xml.find(end, from);
    return at == std::string::npos ? n : at + std::char_traits<char>::length(end);
  };
  for (size_t i = 0; i < n && deepest <= limit;) {
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skip_past(i + 4, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skip_past(i + 9, "]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      i = skip_past(i + 2, "?>");
    } else if (xml.compare(i, 2, "<!") == 0) {  // DOCTYPE, its internal subset in [...]
      bool subset = false;
      for (i += 2; i < n && (subset || xml[i] != '>'); ++i) {
        if (xml[i] == '[') subset = true;
        else if (xml[i] == ']') subset = false;
      }
      ++i;
    } else if (xml.compare(i, 2, "</") == 0) {
      --depth;
      i = skip_past(i + 2, ">");
    } else {  // a start tag: to its '>', past quoted values; "/>" closes it at once
      char quote = 0;
      size_t j = i + 1;
      for (; j < n && (quote || xml[j] != '>'); ++j) {
        if (quote) {
          if (xml[j] == quote) quote = 0;
        } else if (xml[j] == '"' || xml[j] == '\'') {
          quote = xml[j];
        }
      }
      if (j < n && xml[j - 1] != '/') deepest = std::max(deepest, ++depth);
      i = j + 1;
    }
  }
  return deepest;
}

[[noreturn]] void refuse_cycle(const std::string& link) {
  bad("the URDF's joints form a cycle through link '" + link + "': a robot description is a tree");
}

// urdfdom links every joint's child under its parent before it looks for the one root, and its
// links hold their children by shared_ptr: a document whose joints give a link two parents or
// close a cycle is either refused then ("Two root links found"), leaking the cyclic tree it
// built, or accepted when a valid root remains. The joints' graph is checked here first (with
// urdfdom's own XML parser, in time linear in the joints), so urdfdom only ever builds a forest.
// What this does not judge (a joint without parent or child) urdfdom refuses.
void check_joint_graph(const std::string& xml) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.Error() ? nullptr : doc.FirstChildElement("robot");
  if (robot == nullptr) return;
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child → (parent, joint)
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const TiXmlElement* p = j->FirstChildElement("parent");
    const TiXmlElement* c = j->FirstChildElement("child");
    const char* parent = p ? p->Attribute("link") : nullptr;
    const char* child = c ? c->Attribute("link") : nullptr;
    const char* name = j->Attribute("name");
    if (!parent || !child || !name) continue;
    const auto [it, fresh] = parent_of.emplace(child, std::make_pair(std::string(parent), std::string(name)));
    if (!fresh)
      bad("link '" + std::string(child) + "' is the child of two joints ('" + it->second.second + "' and '" + name +
          "'): a robot description is a tree");
  }
  // Each link's walk up to a root stops at the first link already known to reach one: every
  // link is walked once. Meeting a link of the walk itself is a cycle.
  std::set<std::string> reaches_root;
  for (const auto& entry : parent_of) {
    std::vector<const std::string*> walk;
    std::set<std::string> on_walk;
    for (const std::string* link = &entry.first; !reaches_root.count(*link);) {
      if (!on_walk.insert(*link).second) refuse_cycle(*link);
      walk.push_back(link);
      const auto up = parent_of.find(*link);
      if (up == parent_of.end()) break;  // a root
      link = &up->second.first;
    }
    for (const std::string* link : walk) reaches_root.insert(*link);
  }
}

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml) {
  if (xml_depth(xml, kMaxXmlDepth) > kMaxXmlDepth)
    bad("the URDF nests its elements more than " + std::to_string(kMaxXmlDepth) +
        " deep; a robot description needs fewer than ten levels");
  check_joint_graph(xml);
  static std::mutex lock;
  std::lock_guard<std::mutex> hold(lock);
  Collect collect;
  struct Redirect {  // the previous handler comes back however parseURDF returns
    explicit Redirect(Collect* c) { console_bridge::useOutputHandler(c); }
    ~Redirect() { console_bridge::restorePreviousOutputHandler(); }
  };
  urdf::ModelInterfaceSharedPtr model;
  {
    const Redirect redirect(&collect);
    model = urdf::parseURDF(xml);
  }
  if (!model) bad("the URDF is not valid: " + (collect.first_error.empty() ? std::string("urdfdom refused it") : collect.first_error));
  return model;
}

// Farthest a joint's origin may lie from its parent link's frame, metres.
constexpr double kMaxJointOffset = 100.0;

Eigen::Matrix4d matrix(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  m(0, 3) = p.position.x;
  m(1, 3) = p.position.y;
  m(2, 3) = p.position.z;
  return m;
}

std::string read_file(const std::string& path) {
  const std::string problem = grasp::driver::path_problem(path);
  if (!problem.empty()) bad("urdf '" + path + "' " + problem);
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) bad("urdf '" + path + "' is a folder, not a URDF file");
  std::ifstream in(path, std::ios::binary);
  if (!in) bad("urdf '" + path + "' cannot be opened");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) bad("urdf '" + path + "' cannot be read");
  if (size > kMaxUrdfBytes) bad("urdf '" + path + "' is larger than 16 MB");
  in.seekg(0);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

SerialChain chain_from_urdf(const std::string& urdf_xml, const std::string& base_link, const std::string& tip_link) {
  const urdf::ModelInterfaceSharedPtr model = parse_urdf(urdf_xml);
  const std::string base = base_link.empty() ? model->getRoot()->name : base_link;
  if (!model->getLink(base)) bad("base_link '" + base + "' is not a link of robot '" + model->getName() + "'");

  // check_joint_graph has made the links a forest, so a walk through N links takes fewer than N
  // steps; the walks below still stop at N, should urdfdom ever read a document otherwise.
  const size_t links = model->links_.size();

  std::string tip = tip_link;
  if (tip.empty()) {
    // Walk down from the base while the tree does not branch.
    urdf::LinkConstSharedPtr link = model->getLink(base);
    for (size_t steps = 0; !link->child_links.empty(); ++steps) {
      if (steps >= links) refuse_cycle(link->name);
      if (link->child_links.size() > 1)
        bad("the URDF branches at link '" + link->name + "' (" + link->child_links[0]->name + ", " +
            link->child_links[1]->name + ", ...): say which link ends the arm with 'tip_link'");
      link = link->child_links[0];
    }
    tip = link->name;
  }
  urdf::LinkConstSharedPtr link = model->getLink(tip);
  if (!link) bad("tip_link '" + tip + "' is not a link of robot '" + model->getName() + "'");

  std::vector<urdf::JointConstSharedPtr> path;
  while (link->name != base) {
    if (path.size() >= links) refuse_cycle(link->name);
    const urdf::JointConstSharedPtr joint = link->parent_joint;
    if (!joint) bad("tip_link '" + tip + "' is not below base_link '" + base + "'");
    path.push_back(joint);
    link = model->getLink(joint->parent_link_name);
    if (!link) bad("joint '" + joint->name + "' names a parent link that is not in the URDF");
  }

  SerialChain chain;
  Eigen::Matrix4d pending = Eigen::Matrix4d::Identity();
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const urdf::Joint& j = **it;
    const Eigen::Matrix4d origin = matrix(j.parent_to_joint_origin_transform);
    // A link of an arm is metres long, not 1e308 m: refused here, not at the first FK.
    if (!origin.allFinite() || origin.topRightCorner<3, 1>().norm() > kMaxJointOffset)
      bad("joint '" + j.name + "' has an origin that is not finite or lies farther than " +
          std::to_string(int(kMaxJointOffset)) + " m from its parent link");
    if (j.type == urdf::Joint::FIXED) {
      pending = pending * origin;
      continue;
    }
    const std::string where = "joint '" + j.name + "'";
    if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS && j.type != urdf::Joint::PRISMATIC)
      bad(where + " is floating or planar: arm_urdf takes serial chains of revolute, continuous, prismatic and fixed joints");
    if (j.mimic) bad(where + " mimics joint '" + j.mimic->joint_name + "': arm_urdf takes independent joints only");
    ChainJoint c;
    c.name = j.name;
    c.origin = pending * origin;
    pending.setIdentity();
    c.prismatic = j.type == urdf::Joint::PRISMATIC;
    // Scaled before normalizing: an axis of (1e308, 0, 0) is the x axis (its norm would
    // overflow, and the normalized axis be zero).
    Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!axis.allFinite()) bad(where + " has an axis that is not finite");
    const double largest = axis.cwiseAbs().maxCoeff();
    if (!(largest > 0)) bad(where + " has a zero axis");
    axis /= largest;
    if (!(axis.norm() > 1e-9)) bad(where + " has a zero axis");
    c.axis = axis.normalized();
    if (j.type == urdf::Joint::CONTINUOUS) {
      c.lower = -2 * M_PI;
      c.upper = 2 * M_PI;
    } else {
      if (!j.limits) bad(where + " has no <limit>");
      c.lower = j.limits->lower;
      c.upper = j.limits->upper;
      if (!(std::isfinite(c.lower) && std::isfinite(c.upper) && c.lower < c.upper))
        bad(where + " needs finite limits with lower < upper (it has [" + std::to_string(c.lower) + ", " +
            std::to_string(c.upper) + "])");
    }
    chain.joints.push_back(c);
  }
  chain.tip = pending;
  if (chain.joints.empty()) bad("no moving joint between base_link '" + base + "' and tip_link '" + tip + "'");
  if (chain.dof() > kinematics::kMaxJoints)
    bad("the chain has " + std::to_string(chain.dof()) + " moving joints; at most " +
        std::to_string(kinematics::kMaxJoints) + " are supported");
  return chain;
}

static ArmConfig parse_config_checked(const std::string& json_text) {
  const json config = driver::parse_config(json_text);
  driver::only_keys(config, {"urdf", "urdf_xml", "base_link", "tip_link", "base", "tool", "initial_joints", "ik"},
                    "the configuration");
  const std::string path = driver::text(config, "urdf");
  const std::string inline_xml = driver::text(config, "urdf_xml");
  if (path.empty() == inline_xml.empty())
    bad("arm_urdf needs exactly one of 'urdf' (a file) and 'urdf_xml' (the document itself)");
  ArmConfig out;
  out.chain = chain_from_urdf(path.empty() ? inline_xml : read_file(path), driver::text(config, "base_link"),
                              driver::text(config, "tip_link"));
  SerialChain& chain = out.chain;
  if (config.contains("base")) chain.base = arm_dh::parse_pose(config["base"], "base");
  if (config.contains("tool")) chain.tool = arm_dh::parse_pose(config["tool"], "tool");
  const int n = chain.dof();
  double lower[kinematics::kMaxJoints], upper[kinematics::kMaxJoints];
  kinematics::joint_limits(chain.joints, lower, upper);
  out.initial_joints = arm_dh::parse_initial_joints(config, lower, upper, n);
  out.ik = arm_dh::parse_ik(config, kinematics::revolute_mask(chain.joints));
  for (const ChainJoint& joint : chain.joints) out.joint_names.push_back(joint.name);
  arm_dh::check_joint_names(out.joint_names, "the URDF's moving joints");
  return out;
}

ArmConfig parse_config(const std::string& json_text) {
  try {
    return parse_config_checked(json_text);
  } catch (const json::exception& e) {
    bad(std::string("configuration: ") + e.what());
  }
}

}  // namespace grasp::arm_urdf
