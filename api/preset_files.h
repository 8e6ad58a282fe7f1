// The files of presets/ as embedded at build time (cmake/EmbedPresets.cmake generates
// the definition): the presets are data in the repository, and the binary reads no
// file at run time. Read through api/presets.h. Thread safety: immutable data.
#pragma once

#include <string_view>
#include <vector>

namespace icedem::api {

struct EmbeddedFile {
  std::string_view name;  // file name in presets/, e.g. "kulluk.json"
  std::string_view text;
};

// Sorted by name.
const std::vector<EmbeddedFile>& embedded_preset_files();
// The files of presets/studies/ (the study presets of api/study_json.h), sorted by name.
const std::vector<EmbeddedFile>& embedded_study_preset_files();

}  // namespace icedem::api
