# Compile options every icedem target gets through icedem_options().
add_library(icedem_options INTERFACE)
target_compile_options(icedem_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
  # Results must not depend on whether the compiler fuses a*b+c into an FMA.
  -ffp-contract=off)
if(ICEDEM_WERROR)
  target_compile_options(icedem_options INTERFACE -Werror)
endif()
if(ICEDEM_TSAN)
  target_compile_options(icedem_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer
    -Wno-maybe-uninitialized)
  target_link_options(icedem_options INTERFACE -fsanitize=thread)
endif()
if(ICEDEM_SANITIZE)
  # GCC 12's -Wmaybe-uninitialized reports false positives inside libstdc++ (std::regex,
  # std::function) once the sanitizers instrument it; the release build keeps the check.
  target_compile_options(icedem_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
    -Wno-maybe-uninitialized)
  target_link_options(icedem_options INTERFACE -fsanitize=address,undefined)
endif()
if(ICEDEM_FUZZ)
  # Every library gets libFuzzer's coverage instrumentation and the sanitizers, so the
  # fuzz targets (fuzz/) see edges and memory errors inside the code they drive; only the
  # fuzz executables link libFuzzer's main (-fsanitize=fuzzer, fuzz/CMakeLists.txt).
  # UBSan findings abort (no recovery) so libFuzzer keeps them as crashes.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ICEDEM_FUZZ needs clang (libFuzzer): use the `fuzz` preset")
  endif()
  target_compile_options(icedem_options INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  target_link_options(icedem_options INTERFACE -fsanitize=address,undefined)
endif()
# Third-party headers are included as system headers so their warnings do not fail our build.
