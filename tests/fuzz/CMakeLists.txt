# libFuzzer targets, one per parser of outside data (HST_BUILD_FUZZERS, the fuzz preset).
# Each <name>_fuzz.cpp is one program hst_fuzz_<name>; its seed corpus is corpus/<name>/.
# scripts/fuzz builds them (target hst_fuzzers) and runs each for a while.

# The file parsers of the learning core and what they call, compiled with the fuzzing
# instrumentation: coverage feedback comes from the code under test only, and the fuzz build takes
# minutes instead of a clang + ASan build of the whole core. A parser that starts calling another
# core file fails to link, naming the symbol: add that file here.
set(hst_fuzz_core_sources atomic_file confined_path csv_io error gaussian gesture guidance hmm hmm_io json_detail
  model_io pid preprocess printable_text reference_trajectory trainee_session trainee_store workspace)
list(TRANSFORM hst_fuzz_core_sources PREPEND ${PROJECT_SOURCE_DIR}/core/)
list(TRANSFORM hst_fuzz_core_sources APPEND .cpp)
add_library(hst_fuzz_parsers STATIC ${hst_fuzz_core_sources})
target_include_directories(hst_fuzz_parsers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hst_fuzz_parsers PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
hst_target_defaults(hst_fuzz_parsers)

# what each fuzzer needs: the core parsers by default; the UI script parser with the app-state
# and key names it checks arguments against (not the UI: no GL, no panels; ImGui only for the key
# enum); the Falcon packet decoder and its FTDI framing are compiled in alone (no libusb, no servo
# loop)
set(hst_fuzz_sources_ui_script ${PROJECT_SOURCE_DIR}/ui/ui_script_parse.cpp ${PROJECT_SOURCE_DIR}/ui/app_state.cpp
  ${PROJECT_SOURCE_DIR}/ui/keys.cpp ${PROJECT_SOURCE_DIR}/ui/teacher_state.cpp ${PROJECT_SOURCE_DIR}/ui/spin_state.cpp
  ${PROJECT_SOURCE_DIR}/ui/trainee_state.cpp)
set(hst_fuzz_libs_ui_script hst_fuzz_parsers hst::imgui)
set(hst_fuzz_sources_falcon_packet ${PROJECT_SOURCE_DIR}/devices/falcon_packet.cpp
  ${PROJECT_SOURCE_DIR}/devices/ftdi_setup.cpp ${PROJECT_SOURCE_DIR}/devices/usb_transport.cpp)
set(hst_fuzz_libs_falcon_packet "")

file(GLOB hst_fuzz_mains CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
add_custom_target(hst_fuzzers)
foreach(source IN LISTS hst_fuzz_mains)
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${stem})
  if(NOT DEFINED hst_fuzz_libs_${name})
    set(hst_fuzz_libs_${name} hst_fuzz_parsers)
  endif()
  add_executable(hst_fuzz_${name} ${source} ${hst_fuzz_sources_${name}})
  target_include_directories(hst_fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(hst_fuzz_${name} PRIVATE ${hst_fuzz_libs_${name}} Eigen3::Eigen)
  target_link_options(hst_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  hst_target_defaults(hst_fuzz_${name})
  add_dependencies(hst_fuzzers hst_fuzz_${name})
endforeach()
