# Benchmarks: built, never run as tests. One executable per *_bench.cc.
file(GLOB bench_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc")
foreach(src IN LISTS bench_srcs)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${SAFEFALL_WARNINGS})
  target_link_libraries(${name} PRIVATE safefall_api safefall_nao safefall_paths benchmark::benchmark)
endforeach()

# Diagnostics (not benchmarks): one executable per *_probe.cc (docs/controller.md).
file(GLOB probe_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_probe.cc")
foreach(src IN LISTS probe_srcs)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${SAFEFALL_WARNINGS})
  target_link_libraries(${name} PRIVATE safefall_api safefall_paths)
endforeach()
