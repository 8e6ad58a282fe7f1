#include "api/presets.h"

#include <map>
#include <stdexcept>

#include "api/preset_files.h"
#include "api/scenario_fields.h"

namespace icedem::api {

namespace {

// The presets as the repository's presets/ holds them (embedded at build time):
// index.json lists them in order with their descriptions and marks each type's
// reference; NAME.json is the complete scenario. The files are checked by
// tests/api/scenario_fields_test.cc (complete and valid); a malformed embedded file
// is a build defect, so it stops the program at first use rather than being skipped.
struct Store {
  std::vector<PresetInfo> list;
  std::map<std::string, nlohmann::json> docs;
  std::map<std::string, std::string> reference;  // type -> its reference preset
};

Store load() {
  std::map<std::string, nlohmann::json> files;
  for (const EmbeddedFile& f : embedded_preset_files()) {
    files[std::string(f.name)] = nlohmann::json::parse(f.text);
  }
  const char* type_key = scenario_type_field().name;
  Store s;
  for (const nlohmann::json& entry : files.at("index.json").at("presets")) {
    const std::string name = entry.at("name").get<std::string>();
    const nlohmann::json& doc = files.at(name + ".json");
    const std::string type = doc.at(type_key).get<std::string>();
    s.list.push_back({name, type, entry.at("description").get<std::string>()});
    s.docs[name] = doc;
    if (entry.value("reference", false) && !s.reference.emplace(type, name).second) {
      throw std::logic_error("presets/index.json: two reference presets for type " + type);
    }
  }
  return s;
}

const Store& store() {
  static const Store s = load();
  return s;
}

}  // namespace

const std::vector<PresetInfo>& preset_list() {
  return store().list;
}

const nlohmann::json* find_preset(const std::string& name) {
  const auto& docs = store().docs;
  const auto it = docs.find(name);
  return it == docs.end() ? nullptr : &it->second;
}

std::string default_preset_for(const std::string& type) {
  const auto& ref = store().reference;
  const auto it = ref.find(type);
  return it == ref.end() ? "" : it->second;
}

}  // namespace icedem::api
