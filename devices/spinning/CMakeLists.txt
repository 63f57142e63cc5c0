# hst_spin: the hand-spinning experiment on MuJoCo (physics, rendering) and OpenCV (aruco vision,
# report figures). The pure math (kinematics, eq. 4.1, eq. 5.1, ILC, the expert's plan, the
# learners' wiring) is in hst_core; this library only binds it to the simulator and the camera.
# It links no GL library: mjr_* calls use whatever context the executable made current (OSMesa
# in skilltrainer-cli and the rendering tests, see /work/shared/docs/headless.md).
file(GLOB hst_spin_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hst_spin STATIC ${hst_spin_sources})
target_include_directories(hst_spin PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hst_spin
  PUBLIC hst_core
  PRIVATE mujoco::mujoco opencv_core opencv_imgproc opencv_imgcodecs opencv_aruco
          nlohmann_json::nlohmann_json)
target_compile_definitions(hst_spin PRIVATE HST_ASSETS_DIR="${HST_ASSETS_DIR}")
hst_target_defaults(hst_spin)
