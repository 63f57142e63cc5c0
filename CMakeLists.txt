# Haptic Skill Trainer: learning core, haptic devices, UI and the apps built on them.
#
# Layers (dependencies point inward):
#   hst_core     core/     learning, control, sessions, storage      (Eigen only)
#   hst_devices  devices/  haptic devices and the 1 kHz servo loop   (hst_core, libusb)
#   hst_ui       ui/       ImGui panels, plot widget, 3-D renderer   (calls gl*, links no GL)
#   app/         executables: skilltrainer (GLFW + libGL), skilltrainer-cli (OSMesa)
cmake_minimum_required(VERSION 3.25)
project(HapticSkillTrainer VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "build type" FORCE)
endif()

option(HST_BUILD_TESTS      "build the unit, integration and screenshot tests" ON)
option(HST_BUILD_BENCHMARKS "build the Google Benchmark programs"             ON)
option(HST_WARNINGS_AS_ERRORS "treat compiler warnings as errors"            OFF)
option(HST_SANITIZE         "build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(HST_SANITIZE_THREAD  "build with ThreadSanitizer"                      OFF)
option(HST_BUILD_FUZZERS    "build the libFuzzer targets in tests/fuzz (clang; ASan + UBSan)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HstOptions)
include(HstDependencies)

# where the bundled assets (skills, fonts, models) live when running from the build tree
set(HST_ASSETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/assets)

add_subdirectory(core)
add_subdirectory(devices)
add_subdirectory(ui)
add_subdirectory(app)

if(HST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# fuzzers of every parser of outside data (scripts/fuzz builds and runs them)
if(HST_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
