# hst_ui: ImGui panels, the plot widget and the 3-D renderer. Calls gl* directly and links no GL
# library: each executable in app/ picks libGL (window) or libOSMesa (headless).
file(GLOB hst_ui_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(hst_ui_sources)
  add_library(hst_ui STATIC ${hst_ui_sources})
  target_include_directories(hst_ui PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(hst_ui PUBLIC hst_core hst_devices)
  hst_target_defaults(hst_ui)
endif()
