# hst_devices: haptic device backends (simulated Falcon, real Falcon over libusb, replay) and the
# 1 kHz servo loop. Uses hst_core.
file(GLOB hst_devices_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(hst_devices_sources)
  add_library(hst_devices STATIC ${hst_devices_sources})
  target_include_directories(hst_devices PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(hst_devices PUBLIC hst_core PRIVATE PkgConfig::LIBUSB)
  hst_target_defaults(hst_devices)
endif()

# the hand-spinning experiment (MuJoCo + OpenCV), its own target
add_subdirectory(spinning)
