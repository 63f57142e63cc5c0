# hst_core: learning, control, sessions, storage. No GUI, no GL, no device I/O.
# Links Eigen only; nlohmann-json is header-only and private (model and session files).
# Every .cpp in this folder belongs to the library (one file per job; globbed so that adding a
# file needs no edit here).
file(GLOB hst_core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hst_core STATIC ${hst_core_sources})
target_include_directories(hst_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hst_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
hst_target_defaults(hst_core)
# DTW's distance kernel vectorises std::sqrt only without errno (nothing in core reads errno)
set_source_files_properties(dtw.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
