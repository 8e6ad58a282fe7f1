# icedem_embed_json(SOURCE DIR [FUNCTION name] [HEADER path] [NAMESPACE ns]): generates
# SOURCE, a C++ source holding every *.json file of DIR (cmake/EmbedPresets.cmake, which
# also gives the defaults of FUNCTION, HEADER and NAMESPACE), again whenever one of them
# changes. The presets, the static OpenAPI document and the validation's reference table
# are embedded so.
function(icedem_embed_json source dir)
  cmake_parse_arguments(PARSE_ARGV 2 ARG "" "FUNCTION;HEADER;NAMESPACE" "")
  file(GLOB files CONFIGURE_DEPENDS "${dir}/*.json")
  set(options "")
  foreach(option IN ITEMS FUNCTION HEADER NAMESPACE)
    if(ARG_${option})
      list(APPEND options "-D${option}=${ARG_${option}}")
    endif()
  endforeach()
  file(RELATIVE_PATH shown "${PROJECT_SOURCE_DIR}" "${dir}")
  add_custom_command(
    OUTPUT "${source}"
    COMMAND "${CMAKE_COMMAND}" -DDIR=${dir} -DOUT=${source} ${options}
            -P "${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake"
    DEPENDS ${files} "${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake"
    COMMENT "Embedding ${shown}/*.json"
    VERBATIM)
endfunction()
