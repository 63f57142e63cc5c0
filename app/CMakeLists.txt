# executables. The GL rule: in one executable whichever of -lGL / -lOSMesa comes first owns gl*, so
# an executable links exactly one of them and the libraries of the project link neither.
#   skilltrainer       the window app: GLFW + OpenGL::GL (GLVND libGL), never OSMesa
#   skilltrainer-cli   learning, devices, and the headless UI on OSMesa, never libGL
#   hst_headless       the headless UI (OSMesa platform + host) for the CLI and the screenshot tests
# tests/screens checks both rules on the built binaries with ldd.

# compiled into both UI executables: the frame sequence, screenshots, --screen names; it calls
# gl* and ImGui's OpenGL2 backend, resolved by whichever GL library the executable links
set(hst_ui_host_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/ui_host.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ui_screens.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/spin_service.cpp)

# the off-screen GL context alone (OSMesa), for every executable that renders without a window
add_library(hst_osmesa STATIC osmesa_context.cpp)
target_include_directories(hst_osmesa PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hst_osmesa PUBLIC PkgConfig::OSMESA)
hst_target_defaults(hst_osmesa)

add_library(hst_headless STATIC ${hst_ui_host_sources} platform_osmesa.cpp)
target_include_directories(hst_headless PUBLIC ${PROJECT_SOURCE_DIR})
# hst_spin (MuJoCo, OpenCV) links no GL library, so both executables may carry the simulation
target_link_libraries(hst_headless PUBLIC hst_ui hst_spin hst_osmesa)
hst_target_defaults(hst_headless)

file(GLOB hst_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(skilltrainer-cli ${hst_cli_sources})
target_include_directories(skilltrainer-cli PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(skilltrainer-cli PRIVATE hst_core hst_devices hst_spin hst_headless CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(skilltrainer-cli PRIVATE HST_ASSETS_DIR="${HST_ASSETS_DIR}")
hst_target_defaults(skilltrainer-cli)

add_executable(skilltrainer main.cpp platform_glfw.cpp ${hst_ui_host_sources})
target_include_directories(skilltrainer PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(skilltrainer PRIVATE hst_ui hst_spin glfw OpenGL::GL CLI11::CLI11)
target_compile_definitions(skilltrainer PRIVATE HST_ASSETS_DIR="${HST_ASSETS_DIR}")
hst_target_defaults(skilltrainer)
