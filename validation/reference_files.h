// validation/references.json as embedded at build time (cmake/EmbedPresets.cmake
// generates the definition, as for the presets): the reference table is data in the
// repository, and the binary reads no file at run time. Read through
// validation/references.h. Thread safety: immutable data.
#pragma once

#include <vector>

#include "api/preset_files.h"

namespace icedem::validation {

using api::EmbeddedFile;

// The *.json files of validation/ (references.json), sorted by name.
const std::vector<EmbeddedFile>& embedded_reference_files();

}  // namespace icedem::validation
