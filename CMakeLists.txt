cmake_minimum_required(VERSION 3.25)
project(icedem VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Managed sea-ice loads on moored floating platforms (2-D DEM service)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ICEDEM_WERROR "Treat compiler warnings as errors" ON)
option(ICEDEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ICEDEM_TSAN "Build with ThreadSanitizer (the threaded step and the service)" OFF)
option(ICEDEM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ICEDEM_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(ICEDEM_FUZZ "Instrument everything for libFuzzer (clang) and build the fuzz/ targets" OFF)

include(cmake/IcedemWarnings.cmake)
include(cmake/IcedemVersion.cmake)
include(cmake/IcedemEmbedJson.cmake)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)  # libcrypto: SHA-256 of bearer tokens, RAND_bytes
# cpp-httplib: only the HTTP client of the tests (the server is Boost.Beast).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib>=0.11)

add_subdirectory(core)
add_subdirectory(api)
add_subdirectory(storage)
add_subdirectory(validation)
add_subdirectory(server)

if(ICEDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(ICEDEM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(ICEDEM_FUZZ)
  add_subdirectory(fuzz)
endif()

include(cmake/IcedemPackage.cmake)
