# every dependency comes from a Debian package (scripts/debian-packages.txt); nothing is fetched

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)

# devices: the real Falcon over USB
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)

# UI: Dear ImGui 1.86 as Debian ships it (a static archive with the GLFW and OpenGL2 backends
# inside; it needs stb's rectangle packer and truetype from libstb)
find_library(HST_IMGUI_LIBRARY NAMES libimgui.a imgui REQUIRED)
find_path(HST_IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
find_library(HST_STB_LIBRARY NAMES stb REQUIRED)
add_library(hst::imgui STATIC IMPORTED GLOBAL)
set_target_properties(hst::imgui PROPERTIES
  IMPORTED_LOCATION ${HST_IMGUI_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${HST_IMGUI_INCLUDE_DIR}
  INTERFACE_LINK_LIBRARIES ${HST_STB_LIBRARY})

# the two GL paths: a window (GLFW + GLVND libGL) and off-screen (OSMesa); an executable links
# exactly one of OpenGL::GL and PkgConfig::OSMESA, and no library of the project links either
find_package(glfw3 3.3 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# screenshot comparison and the spinning task's vision (aruco is in opencv-contrib)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco)

# the hand-spinning physics
find_package(mujoco 2.2 REQUIRED)
# Debian 12's mujocoTargets.cmake lists /usr/include/libqhull_r/ (a build-time dependency that
# libmujoco-dev neither installs nor needs in its public headers); CMake refuses a target with
# a missing include folder, so keep only the folders that exist
get_target_property(hst_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(hst_mujoco_existing "")
foreach(dir IN LISTS hst_mujoco_includes)
  if(EXISTS "${dir}")
    list(APPEND hst_mujoco_existing "${dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${hst_mujoco_existing}")
