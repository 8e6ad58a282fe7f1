// Presets: the reference cases of docs/model.md §6 as complete scenario documents,
// kept as data in presets/ (index.json and one NAME.json each) and embedded at build
// time (cmake/EmbedPresets.cmake).
//
//   kulluk  moored floater in drifting managed ice (§6.3)
//   hsva    towed iceberg in an ice basin (§6.2)
//   timco   isolated floe impacts against a wall, the contact calibration (§6.1)
//
// A request resolves as: its type's preset (or the named one), then the request's
// own fields merged over it. Thread safety: immutable data.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace icedem::api {

struct PresetInfo {
  std::string name;
  std::string type;  // the scenario type it is for
  std::string description;
};

const std::vector<PresetInfo>& preset_list();
// The preset document, or nullptr when there is no preset of that name.
const nlohmann::json* find_preset(const std::string& name);
// The preset a type uses when the request names none ("" for an unknown type).
std::string default_preset_for(const std::string& type);

}  // namespace icedem::api
