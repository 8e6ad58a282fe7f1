// The files of server/openapi/ as embedded at build time (cmake/EmbedPresets.cmake
// generates the definition, as for the presets): the static part of the OpenAPI
// document is data in the repository, and the binary reads no file at run time.
// server/openapi.cc assembles them. Thread safety: immutable data.
#pragma once

#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "api/preset_files.h"

namespace icedem::server {

using api::EmbeddedFile;

// Sorted by name.
const std::vector<EmbeddedFile>& embedded_openapi_files();

// The file server/openapi/<name> parsed (std::logic_error for a name not embedded).
nlohmann::json openapi_file(std::string_view name);

}  // namespace icedem::server
