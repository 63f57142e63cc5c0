# Tests mirror the source folders: tests/core/*_test.cpp -> hst_core_tests, and so on.
# Every test file in a folder is part of that folder's test program (globbed, like the libraries).
find_package(GTest REQUIRED)
include(GoogleTest)

# hst_add_test_program(name DIR folder LIBS libs... [LABELS labels...])
function(hst_add_test_program name)
  cmake_parse_arguments(ARG "" "DIR" "LIBS;LABELS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_DIR}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    HST_ASSETS_DIR="${HST_ASSETS_DIR}"
    HST_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    HST_CLI_PATH="$<TARGET_FILE:skilltrainer-cli>")
  hst_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

hst_add_test_program(hst_core_tests DIR core LIBS hst_core nlohmann_json::nlohmann_json LABELS core)
if(TARGET hst_devices)
  hst_add_test_program(hst_devices_tests DIR devices LIBS hst_devices LABELS devices)
endif()
# UI logic without GL (imgui + stb only, no renderer): widgets clicked by automation name, plot math,
# camera and mesh geometry
hst_add_test_program(hst_ui_tests DIR ui LIBS hst_ui LABELS ui)
hst_add_test_program(hst_cli_tests DIR cli LIBS hst_core nlohmann_json::nlohmann_json LABELS cli)

if(HST_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
