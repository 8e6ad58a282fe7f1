# Micro-benchmarks (Google Benchmark) and the named scene runner.
file(GLOB ICEDEM_MICRO_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/micro_*.cc")
if(ICEDEM_MICRO_BENCH_SOURCES)
  add_executable(icedem_micro_bench ${ICEDEM_MICRO_BENCH_SOURCES})
  target_link_libraries(icedem_micro_bench PRIVATE icedem_core benchmark::benchmark_main
                                                   icedem_options)
endif()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/scenes.cc")
  add_executable(icedem_scenes scenes.cc)
  target_link_libraries(icedem_scenes PRIVATE icedem_core icedem_options)
endif()
# Coverage of the Gumbel fit's profile intervals by sample size (docs/studies.md).
add_executable(gumbel_coverage gumbel_coverage.cc)
target_link_libraries(gumbel_coverage PRIVATE icedem_core icedem_options)
# Jobs submitted and claimed per second on each job-store backend (docs/storage.md);
# it starts its own PostgreSQL cluster with the tests' fixture.
add_executable(store_throughput store_throughput.cc)
target_include_directories(store_throughput PRIVATE "${PROJECT_SOURCE_DIR}/tests")
target_link_libraries(store_throughput PRIVATE icedem_storage Threads::Threads icedem_options)
# The Box2D peer of the walled scenes (docs/performance.md, "Against Box2D"): only when
# Box2D is installed (Debian: libbox2d-dev); nothing else needs it.
find_package(box2d CONFIG QUIET)
if(box2d_FOUND)
  add_executable(box2d_peer box2d_peer.cc)
  target_link_libraries(box2d_peer PRIVATE icedem_core icedem_options box2d::box2d)
endif()
