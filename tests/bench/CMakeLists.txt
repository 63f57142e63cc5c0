# Google Benchmark programs: performance is measured here, never asserted in tests.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE hst_core benchmark::benchmark benchmark::benchmark_main)
  if(TARGET hst_devices)
    target_link_libraries(${name} PRIVATE hst_devices)
  endif()
  hst_target_defaults(${name})
endforeach()

# the UI frame benchmark renders the real UI off-screen: it needs the headless (OSMesa) library
if(TARGET ui_frame_bench)
  target_link_libraries(ui_frame_bench PRIVATE hst_headless)
endif()
