#include "config.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <nlohmann/json.hpp>

#include "common/driver_config.h"
#include "common/driver_support.h"
#include "grasp/plugin.h"
#include "presets.h"

namespace grasp::arm_dh {
namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& message) { throw std::invalid_argument(message); }

using driver::only_keys;

// Magnitudes a configuration may hold: lengths within ±100 m and angles within ±4π, so that
// forward kinematics stays well-conditioned (a base at 1e308 m was accepted, and made every
// pose non-finite). A robot arm is a few metres; a joint turns a few times around at most.
constexpr double kMaxLength = 100.0;     // metres
constexpr double kMaxAngle = 4 * M_PI;   // radians

void require_within(double v, double limit, const std::string& what, const char* unit) {
  if (std::abs(v) <= limit) return;
  char value[32];
  std::snprintf(value, sizeof value, "%g", v);
  bad(what + " = " + value + " is outside ±" + (limit == kMaxAngle ? "4π" : "100") + " " + unit);
}

double number(const json& object, const char* key, const std::string& where, double fallback, bool required) {
  const auto it = object.find(key);
  if (it == object.end()) {
    if (required) bad(where + " needs '" + key + "'");
    return fallback;
  }
  if (!it->is_number()) bad(where + "." + key + " must be a number");
  const double v = it->get<double>();
  if (!std::isfinite(v)) bad(where + "." + key + " must be finite");
  return v;
}

double length(const json& object, const char* key, const std::string& where, double fallback, bool required) {
  const double v = number(object, key, where, fallback, required);
  require_within(v, kMaxLength, where + "." + key, "m");
  return v;
}

double angle(const json& object, const char* key, const std::string& where, double fallback, bool required) {
  const double v = number(object, key, where, fallback, required);
  require_within(v, kMaxAngle, where + "." + key, "rad");
  return v;
}

// A count within [lo, hi], checked before it is converted to an int.
int count(const json& object, const char* key, const std::string& where, int fallback, int lo, int hi) {
  const double v = number(object, key, where, fallback, false);
  if (!(v >= lo && v <= hi && v == std::floor(v)))
    bad(where + "." + key + " must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
  return int(v);
}

std::string text(const json& object, const char* key, const std::string& where, const char* fallback) {
  const auto it = object.find(key);
  if (it == object.end()) return fallback;
  if (!it->is_string()) bad(where + "." + key + " must be a string");
  return it->get<std::string>();
}

DhRow parse_row(const json& j, const std::string& where) {
  DhRow row;
  row.a = length(j, "a", where, 0, false);
  row.alpha = angle(j, "alpha", where, 0, false);
  row.d = length(j, "d", where, 0, false);
  row.theta = angle(j, "theta", where, 0, false);
  return row;
}

}  // namespace

Eigen::Matrix4d parse_pose(const json& j, const std::string& where) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (j.is_array()) {
    if (j.size() != 16) bad(where + " must have 16 numbers (4x4 row-major)");
    for (int k = 0; k < 16; ++k) {
      if (!j[k].is_number()) bad(where + " must hold numbers");
      m(k / 4, k % 4) = j[k].get<double>();
    }
    if (!m.allFinite()) bad(where + " must be finite");
    for (int k = 0; k < 3; ++k) require_within(m(k, 3), kMaxLength, where + " translation", "m");
    const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
    if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || r.determinant() < 0 ||
        m(3, 0) != 0 || m(3, 1) != 0 || m(3, 2) != 0 || m(3, 3) != 1)
      bad(where + " is not a rigid transform (orthonormal rotation within 1e-6, last row 0 0 0 1)");
    return m;
  }
  only_keys(j, {"xyz", "rpy"}, where);
  auto vec3 = [&](const char* key) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    const auto it = j.find(key);
    if (it == j.end()) return v;
    if (!it->is_array() || it->size() != 3) bad(where + "." + key + " must have 3 numbers");
    for (int k = 0; k < 3; ++k) {
      if (!(*it)[k].is_number()) bad(where + "." + key + " must hold numbers");
      v[k] = (*it)[k].get<double>();
    }
    if (!v.allFinite()) bad(where + "." + key + " must be finite");
    for (int k = 0; k < 3; ++k)
      require_within(v[k], key[0] == 'x' ? kMaxLength : kMaxAngle, where + "." + key, key[0] == 'x' ? "m" : "rad");
    return v;
  };
  const Eigen::Vector3d xyz = vec3("xyz"), rpy = vec3("rpy");
  m.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  m.block<3, 1>(0, 3) = xyz;
  return m;
}

kinematics::JointVector parse_initial_joints(const json& config, const double* lower, const double* upper, int n) {
  kinematics::JointVector q(n);
  if (config.contains("initial_joints")) {
    const json& v = config["initial_joints"];
    if (!v.is_array() || v.size() != size_t(n))
      bad("'initial_joints' must have " + std::to_string(n) + " numbers (one per joint)");
    for (int i = 0; i < n; ++i) {
      if (!v[i].is_number()) bad("'initial_joints' must hold numbers");
      q[i] = v[i].get<double>();
      if (!(q[i] >= lower[i] && q[i] <= upper[i]))
        bad("initial_joints[" + std::to_string(i) + "] is outside the joint limits");
    }
  } else {
    for (int i = 0; i < n; ++i) q[i] = std::min(std::max(0.0, lower[i]), upper[i]);
  }
  return q;
}

kinematics::DlsOptions parse_ik(const json& config, uint32_t revolute_mask) {
  kinematics::DlsOptions out;
  out.revolute_mask = revolute_mask;
  if (!config.contains("ik")) return out;
  const json& ik = config["ik"];
  only_keys(ik, {"max_iterations", "max_starts", "extra_starts", "position_tolerance", "orientation_tolerance"}, "ik");
  out.max_iterations = count(ik, "max_iterations", "ik", out.max_iterations, 1, 1000000);
  out.max_starts = count(ik, "max_starts", "ik", out.max_starts, 1, 10000);
  out.extra_starts = count(ik, "extra_starts", "ik", out.extra_starts, 0, 10000);
  out.position_tolerance = number(ik, "position_tolerance", "ik", out.position_tolerance, false);
  out.orientation_tolerance = number(ik, "orientation_tolerance", "ik", out.orientation_tolerance, false);
  if (!(out.position_tolerance > 0 && out.position_tolerance <= 1) ||
      !(out.orientation_tolerance > 0 && out.orientation_tolerance <= 1))
    bad("ik: tolerances must be in (0, 1] (metres, radians)");
  return out;
}

void check_joint_names(const std::vector<std::string>& names, const std::string& where) {
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string& name = names[i];
    const std::string at = where + "[" + std::to_string(i) + "]";
    const driver::JointNameFault fault = driver::joint_name_fault(name.data(), name.size());
    if (fault.kind == driver::JointNameFault::kEmpty) bad(at + " is empty");
    if (fault.kind == driver::JointNameFault::kTooLong)
      bad(at + " is longer than " + std::to_string(GRASP_PLUGIN_MAX_JOINT_NAME - 1) + " bytes");
    if (fault.kind == driver::JointNameFault::kByte)
      bad(at + " '" + name + "' has a character other than printable ASCII without spaces");
    for (size_t k = 0; k < i; ++k)
      if (names[k] == name) bad(at + " '" + name + "' is also the name of joint " + std::to_string(k));
  }
}

std::vector<std::string> parse_joint_names(const json& config, int n) {
  std::vector<std::string> names;
  if (!config.contains("joint_names")) {
    for (int i = 0; i < n; ++i) names.push_back("joint_" + std::to_string(i + 1));
    return names;
  }
  const json& v = config["joint_names"];
  if (!v.is_array() || v.size() != size_t(n))
    bad("'joint_names' must have " + std::to_string(n) + " strings (one per joint)");
  for (const json& name : v) {
    if (!name.is_string()) bad("'joint_names' must hold strings");
    names.push_back(name.get<std::string>());
  }
  check_joint_names(names, "joint_names");
  return names;
}

static ArmConfig parse_config_checked(const std::string& json_text);

ArmConfig parse_config(const std::string& json_text) {
  try {
    return parse_config_checked(json_text);
  } catch (const json::exception& e) {
    // A value of the wrong JSON type somewhere the checks above do not look.
    bad(std::string("configuration: ") + e.what());
  }
}

static ArmConfig parse_config_checked(const std::string& json_text) {
  json user = driver::parse_config(json_text);
  only_keys(user, {"preset", "convention", "joints", "flange", "base", "tool", "initial_joints", "joint_names", "ik"},
            "the configuration");
  json config = json::object();
  if (user.contains("preset")) {
    if (!user["preset"].is_string()) bad("'preset' must be a string");
    const std::string name = user["preset"].get<std::string>();
    const char* text = preset_config(name);
    if (text == nullptr) {
      std::string known;
      for (const std::string& n : preset_names()) known += (known.empty() ? "" : ", ") + n;
      bad("unknown preset '" + name + "' (known: " + known + ")");
    }
    config = json::parse(text);
    user.erase("preset");
    // A table of one's own replaces the preset's joints, and with them their names.
    if (user.contains("joints") && !user.contains("joint_names")) config.erase("joint_names");
  }
  config.merge_patch(user);

  ArmConfig out;
  DhChain& chain = out.chain;
  if (config.contains("convention") && !config["convention"].is_string())
    bad("'convention' must be \"standard\" or \"modified\"");
  const std::string convention = text(config, "convention", "the configuration", "standard");
  if (convention == "standard") chain.convention = Convention::kStandard;
  else if (convention == "modified" || convention == "craig") chain.convention = Convention::kModified;
  else bad("'convention' must be \"standard\" or \"modified\", not \"" + convention + "\"");

  if (!config.contains("joints") || !config["joints"].is_array() || config["joints"].empty())
    bad("the configuration needs a non-empty 'joints' array (or a 'preset')");
  const json& joints = config["joints"];
  if (joints.size() > size_t(kinematics::kMaxJoints))
    bad("at most " + std::to_string(kinematics::kMaxJoints) + " joints are supported");
  for (size_t i = 0; i < joints.size(); ++i) {
    const std::string where = "joints[" + std::to_string(i) + "]";
    only_keys(joints[i], {"a", "alpha", "d", "theta", "type", "lower", "upper"}, where);
    DhJoint j;
    j.row = parse_row(joints[i], where);
    const std::string type = text(joints[i], "type", where, "revolute");
    if (type == "prismatic") j.prismatic = true;
    else if (type != "revolute") bad(where + ".type must be \"revolute\" or \"prismatic\"");
    j.lower = j.prismatic ? length(joints[i], "lower", where, 0, true) : angle(joints[i], "lower", where, 0, true);
    j.upper = j.prismatic ? length(joints[i], "upper", where, 0, true) : angle(joints[i], "upper", where, 0, true);
    if (!(j.lower < j.upper)) bad(where + " needs lower < upper");
    chain.joints.push_back(j);
  }
  if (config.contains("flange")) {
    only_keys(config["flange"], {"a", "alpha", "d", "theta"}, "flange");
    chain.has_flange = true;
    chain.flange = parse_row(config["flange"], "flange");
  }
  if (config.contains("base")) chain.base = parse_pose(config["base"], "base");
  if (config.contains("tool")) chain.tool = parse_pose(config["tool"], "tool");

  const int n = chain.dof();
  double lower[kinematics::kMaxJoints], upper[kinematics::kMaxJoints];
  kinematics::joint_limits(chain.joints, lower, upper);
  out.initial_joints = parse_initial_joints(config, lower, upper, n);
  out.ik = parse_ik(config, kinematics::revolute_mask(chain.joints));
  out.joint_names = parse_joint_names(config, n);
  return out;
}

}  // namespace grasp::arm_dh
