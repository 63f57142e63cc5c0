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

# the hand-spinning benchmark renders through MuJoCo, so it links OSMesa (and makes its context)
if(TARGET spin_bench)
  target_link_libraries(spin_bench PRIVATE hst_spin hst_osmesa)
endif()

# em_compare: not a benchmark program; the project's side of compare_sklearn.py (reads a data
# CSV and an initial mixture, runs EM, prints JSON)
add_executable(em_compare em_compare.cpp)
target_include_directories(em_compare PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(em_compare PRIVATE hst_core nlohmann_json::nlohmann_json)
hst_target_defaults(em_compare)

# the C++ side of compare_numpy_hmm.py (a plain program, not a Google Benchmark one)
add_executable(hmm_compare_driver hmm_compare_driver.cpp)
target_include_directories(hmm_compare_driver PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hmm_compare_driver PRIVATE hst_core nlohmann_json::nlohmann_json)
hst_target_defaults(hmm_compare_driver)

# the UI frame benchmark renders the real UI off-screen: it needs the headless (OSMesa) library
if(TARGET ui_frame_bench)
  target_link_libraries(ui_frame_bench PRIVATE hst_headless)
  target_compile_definitions(ui_frame_bench PRIVATE HST_ASSETS_DIR="${HST_ASSETS_DIR}")
endif()
