// The first steps every shipped driver takes with its JSON configuration (arm_dh, arm_urdf,
// camera_files, camera_rosbag), each throwing std::invalid_argument with a one-line message
// that names the key (the driver's open() returns it as GRASP_PLUGIN_E_INVALID_ARGUMENT):
//   parse_config  the text as a strict JSON object ("" is {}; a repeated key is refused,
//                 strict_json.h): "configuration is not valid JSON: ...", "the configuration
//                 must be a JSON object"
//   only_keys     refuses a key of `object` not in `keys`: "unknown key 'k' in WHERE (known:
//                 a, b, ...)" — a typo must not fall back to a default silently
//   text          the non-empty string at `key`, `fallback` when absent: "'key' must be a
//                 non-empty string"
//   flag          true or false at `key`, `fallback` when absent: "'key' must be true or false"
// Header-only; drivers link no grasp library.
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "common/strict_json.h"

namespace grasp::driver {

inline nlohmann::json parse_config(const std::string& text) {
  nlohmann::json config;
  try {
    config = grasp::json::parse_strict(text.empty() ? std::string("{}") : text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("configuration is not valid JSON: ") + e.what());
  }
  if (!config.is_object()) throw std::invalid_argument("the configuration must be a JSON object");
  return config;
}

inline void only_keys(const nlohmann::json& object, std::initializer_list<const char*> keys, const std::string& where) {
  if (!object.is_object()) throw std::invalid_argument(where + " must be a JSON object");
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool known = false;
    std::string list;
    for (const char* k : keys) {
      known = known || it.key() == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!known) throw std::invalid_argument("unknown key '" + it.key() + "' in " + where + " (known: " + list + ")");
  }
}

inline std::string text(const nlohmann::json& config, const char* key, const std::string& fallback = "") {
  const auto it = config.find(key);
  if (it == config.end()) return fallback;
  if (!it->is_string() || it->get<std::string>().empty())
    throw std::invalid_argument(std::string("'") + key + "' must be a non-empty string");
  return it->get<std::string>();
}

inline bool flag(const nlohmann::json& config, const char* key, bool fallback) {
  const auto it = config.find(key);
  if (it == config.end()) return fallback;
  if (!it->is_boolean()) throw std::invalid_argument(std::string("'") + key + "' must be true or false");
  return it->get<bool>();
}

}  // namespace grasp::driver
