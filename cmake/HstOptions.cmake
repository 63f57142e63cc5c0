# compiler warnings and sanitizers shared by every target of the project

add_library(hst_warnings INTERFACE)
target_compile_options(hst_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(HST_WARNINGS_AS_ERRORS)
  target_compile_options(hst_warnings INTERFACE -Werror)
endif()

if(HST_SANITIZE AND HST_SANITIZE_THREAD)
  message(FATAL_ERROR "HST_SANITIZE and HST_SANITIZE_THREAD cannot be combined")
endif()
if(HST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HST_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# hst_target_defaults(target): C++20, project warnings, project include root
function(hst_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PRIVATE hst_warnings)
endfunction()
