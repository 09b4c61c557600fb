// JSON texts read strictly: a key repeated within one object is an error naming it, where a
// plain parse keeps the last one and silently drops the others (`{"preset": "wam7", "preset":
// "panda"}` would open a Panda). Used for every configuration and index the project reads:
// driver configurations, intrinsics.json, dataset.json. Header-only (nlohmann/json); shared by
// the drivers and the library.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace grasp::json {

// A key that appears twice in one object ("views", or "base.xyz" inside an object "base").
struct DuplicateKey : std::invalid_argument {
  explicit DuplicateKey(const std::string& path)
      : std::invalid_argument("the key '" + path + "' appears twice (a repeated key is ambiguous)"), key(path) {}
  std::string key;
};

// Parses `text`. Throws nlohmann::json::parse_error for malformed JSON and DuplicateKey for a
// repeated key; the path names the enclosing objects' keys ("[]" for an array element).
inline nlohmann::json parse_strict(const std::string& text) {
  struct Open {
    std::set<std::string> keys;
    std::string last;  // the key whose value is being read
  };
  std::vector<Open> objects;
  std::vector<bool> in_object;  // per open container: an object (true) or an array
  auto path = [&](const std::string& key) {
    std::string p;
    size_t o = 0;
    for (size_t c = 0; c + 1 < in_object.size(); ++c) {
      if (in_object[c]) p += objects[o++].last + ".";
      else p += "[].";
    }
    return p + key;
  };
  using Event = nlohmann::json::parse_event_t;
  const nlohmann::json::parser_callback_t check = [&](int, Event event, nlohmann::json& parsed) {
    switch (event) {
      case Event::object_start:
        objects.emplace_back();
        in_object.push_back(true);
        break;
      case Event::array_start:
        in_object.push_back(false);
        break;
      case Event::object_end:
        objects.pop_back();
        in_object.pop_back();
        break;
      case Event::array_end:
        in_object.pop_back();
        break;
      case Event::key: {
        const std::string key = parsed.get<std::string>();
        if (!objects.back().keys.insert(key).second) throw DuplicateKey(path(key));
        objects.back().last = key;
        break;
      }
      case Event::value:
        break;
    }
    return true;
  };
  return nlohmann::json::parse(text, check);
}

}  // namespace grasp::json
