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
  # tests that run real threads (servo thread, recorder writer, SPSC exchange): the tsan preset
  # runs the tests labelled `threads` (and `ui`, below)
  hst_add_test_program(hst_threads_tests DIR threads LIBS hst_devices LABELS threads)
  # crash consistency (random SIGKILLs of a recording, saving, training process) and disk-full /
  # read-only folders; they run the CLI, so it is built first
  hst_add_test_program(hst_crash_tests DIR crash LIBS hst_devices nlohmann_json::nlohmann_json LABELS crash)
  if(TARGET hst_crash_tests)
    add_dependencies(hst_crash_tests skilltrainer-cli)
  endif()
endif()
# the hand-spinning experiment on MuJoCo; the rendering tests make their own OSMesa context
if(TARGET hst_spin)
  hst_add_test_program(hst_spin_tests DIR spinning LIBS hst_spin hst_osmesa LABELS spinning)
  # the panel's simulation service: MuJoCo jobs on a worker thread polled by the UI thread
  hst_add_test_program(hst_app_threads_tests DIR threads_app LIBS hst_headless LABELS threads)
endif()
# UI logic without GL (imgui + stb only, no renderer): widgets clicked by automation name, plot math,
# camera and mesh geometry. The tsan preset runs these too: the teacher and trainee tests run the
# device session's servo loop and the fit and session workers against the UI thread.
hst_add_test_program(hst_ui_tests DIR ui LIBS hst_ui LABELS ui)
# screenshot tests: the real UI off-screen (OSMesa) against goldens in tests/golden, the comparator's
# own tests, the GL linkage rule, and the real window under Xvfb against the off-screen render.
# Extra sources and libraries, so not hst_add_test_program.
file(GLOB hst_screens_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/screens/*_test.cpp)
add_executable(hst_screens_tests ${hst_screens_sources} screens/image_compare.cpp screens/golden.cpp)
target_include_directories(hst_screens_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hst_screens_tests PRIVATE hst_headless opencv_core opencv_imgproc opencv_imgcodecs
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(hst_screens_tests PRIVATE
  HST_ASSETS_DIR="${HST_ASSETS_DIR}"
  HST_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  HST_CLI_PATH="$<TARGET_FILE:skilltrainer-cli>"
  HST_APP_PATH="$<TARGET_FILE:skilltrainer>"
  HST_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")
hst_target_defaults(hst_screens_tests)
# RenderFigure under a window's context (GLFW + libGL), run under Xvfb by screens/window_figure_test.cpp
add_executable(hst_window_figure screens/window_figure_main.cpp)
target_include_directories(hst_window_figure PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hst_window_figure PRIVATE hst_ui glfw OpenGL::GL)
hst_target_defaults(hst_window_figure)
target_compile_definitions(hst_screens_tests PRIVATE HST_WINDOW_FIGURE_PATH="$<TARGET_FILE:hst_window_figure>")
add_dependencies(hst_screens_tests skilltrainer skilltrainer-cli hst_window_figure)
# Mesa's own leaks under ASan are suppressed by the ci test preset (tests/lsan.supp)
gtest_discover_tests(hst_screens_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS screens)

# stb decodes the PNGs the CLI writes (study figures)
hst_add_test_program(hst_cli_tests DIR cli LIBS hst_core nlohmann_json::nlohmann_json ${HST_STB_LIBRARY} LABELS cli)

if(HST_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
