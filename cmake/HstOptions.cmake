# compiler warnings and sanitizers shared by every target of the project

add_library(hst_warnings INTERFACE)
target_compile_options(hst_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(HST_WARNINGS_AS_ERRORS)
  target_compile_options(hst_warnings INTERFACE -Werror)
endif()

if(HST_SANITIZE AND HST_SANITIZE_THREAD)
  message(FATAL_ERROR "HST_SANITIZE and HST_SANITIZE_THREAD cannot be combined")
endif()
if((HST_SANITIZE OR HST_SANITIZE_THREAD) AND HST_BUILD_FUZZERS)
  message(FATAL_ERROR "HST_BUILD_FUZZERS brings its own sanitizers; build it in its own preset (fuzz)")
endif()
if(HST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HST_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# fuzzing: every object gets libFuzzer's coverage instrumentation plus ASan and UBSan; only the
# fuzz executables link libFuzzer's main (-fsanitize=fuzzer, tests/fuzz/CMakeLists.txt)
if(HST_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HST_BUILD_FUZZERS needs clang (libFuzzer); use the fuzz preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# hst_target_defaults(target): C++20, project warnings, project include root
function(hst_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PRIVATE hst_warnings)
endfunction()
