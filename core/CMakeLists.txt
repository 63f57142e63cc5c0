# hst_core: learning, control, sessions, storage. No GUI, no GL, no device I/O.
# Links Eigen only; nlohmann-json is header-only and private (model and session files).
# Every .cpp in this folder belongs to the library (one file per job; globbed so that adding a
# file needs no edit here).
file(GLOB hst_core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hst_core STATIC ${hst_core_sources})
target_include_directories(hst_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hst_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
hst_target_defaults(hst_core)

# the mixture pass (EM's inner loop) is compiled once per instruction set and chosen at run time
# (core/mixture_pass.cpp), so one binary is fast on new CPUs and still runs on old ones;
# -ffp-contract=fast lets those files use fused multiply-adds
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(mixture_pass_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=fast")
  set_source_files_properties(mixture_pass_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mfma;-ffp-contract=fast")
endif()

# DTW's distance kernel vectorises std::sqrt only without errno (nothing in core reads errno)
set_source_files_properties(dtw.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
