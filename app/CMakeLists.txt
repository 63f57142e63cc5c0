# executables. The GL rule: an executable links exactly one of OSMesa (headless) and libGL
# (window); libraries of the project link neither.
#   skilltrainer-cli   learning, devices, headless UI on OSMesa
file(GLOB hst_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(skilltrainer-cli ${hst_cli_sources} osmesa_context.cpp)
target_include_directories(skilltrainer-cli PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(skilltrainer-cli PRIVATE hst_core hst_devices hst_spin CLI11::CLI11 nlohmann_json::nlohmann_json PkgConfig::OSMESA)
target_compile_definitions(skilltrainer-cli PRIVATE HST_ASSETS_DIR="${HST_ASSETS_DIR}")
hst_target_defaults(skilltrainer-cli)
