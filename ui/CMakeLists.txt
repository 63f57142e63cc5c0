# hst_ui: ImGui panels, the plot widget and the 3-D renderer. Calls gl* directly (GL_GLEXT_PROTOTYPES
# + <GL/gl.h>) and links no GL library: each executable in app/ picks libGL (window) or libOSMesa
# (headless), and whichever it names owns gl*. Archive members are pulled only when referenced, so
# programs that never create the GL renderer (the UI logic tests) need no GL at all.
file(GLOB hst_ui_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hst_ui STATIC ${hst_ui_sources})
target_include_directories(hst_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hst_ui PUBLIC hst_core hst::imgui)
if(TARGET hst_devices)
  target_link_libraries(hst_ui PUBLIC hst_devices)
endif()
target_compile_definitions(hst_ui PRIVATE HST_DEFAULT_FONT="/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")
hst_target_defaults(hst_ui)
# panels configure widgets with designated initializers (plot::Begin("##bic", size, {.x = {...}}));
# GCC 12 wrongly reports omitted class-type members there as missing (GCC PR 96868, fixed in 13)
target_compile_options(hst_ui PUBLIC -Wno-missing-field-initializers)
