cmake_minimum_required(VERSION 3.25)
project(vtherapist VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(VT_WERROR "Treat warnings in the project's own code as errors" ON)
option(VT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VT_BUILD_TESTS "Build the tests" ON)
option(VT_BUILD_BENCHMARKS "Build the benchmarks in tests/bench" ON)
option(VT_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang; ASan and UBSan)" OFF)
option(VT_CCACHE "Compile through ccache when it is installed (scripts/install-deps installs it)" ON)

# ccache, set so that a new clone in another folder reuses the objects of an old one (CI builds a
# fresh clone each time): base_dir makes the paths under the tree relative before they are hashed,
# and hash_dir=false keeps the build folder out of the hash (it only names the debug info's
# compilation folder). Depend mode takes the headers from the compiler's -MD list instead of
# running the preprocessor a second time, which a cold build would pay on every source.
# No source's command line may hold an absolute path of the tree for this to work: the paths the
# tests and the CLI need are compiled into one generated source each (tests/test_paths.h,
# daemon/cli/shipped_config_dir.h). The cache is ccache's own (~/.cache/ccache), outside the tree.
if(VT_CCACHE)
  find_program(VT_CCACHE_PROGRAM ccache)
  if(VT_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER
        ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=true
        CCACHE_DEPEND=true ${VT_CCACHE_PROGRAM})
  else()
    message(STATUS "ccache not found: compiling without it")
  endif()
endif()

# The sanitizer and fuzz builds carry line tables only (-g1): all that a report needs to name the
# file and line of each frame, for a third less compile time than full debug information. The
# sanitizer build is -O1, as AddressSanitizer's documentation advises: its job is to catch memory
# and undefined-behaviour errors, the normal build covers -O2, and -O1 compiles a third faster
# under the instrumentation (BENCHMARKS.md, "Build and CI"). The later option wins over
# RelWithDebInfo's -O2 -g.
if(VT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
                      -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every library gets libFuzzer's coverage counters and both sanitizers; only the harnesses link
# libFuzzer itself (tests/fuzz/CMakeLists.txt).
if(VT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VT_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# Warnings for the project's own targets (not for the libraries they include).
function(vt_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wconversion -Wno-sign-conversion)
  if(VT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Paths the tests and the main job read: the shared real recordings and the shipped config.
set(VT_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Real recordings (shared/data)")
set(VT_CONFIG_DIR "${CMAKE_SOURCE_DIR}/config" CACHE PATH "Shipped configuration and exercise library")
set(VT_BODIES_DIR "${CMAKE_SOURCE_DIR}/../shared/assets/human" CACHE PATH
    "Skinned human bodies (*_hires.glb) for synthetic depth (shared/assets/human)")

# Dependencies point one way: daemon -> {hal, render, config} -> motion.
find_package(PkgConfig REQUIRED)
add_subdirectory(base)
add_subdirectory(motion)
add_subdirectory(vision)
foreach(module config hal render)
  file(GLOB module_sources ${CMAKE_SOURCE_DIR}/${module}/*.cc)
  if(module_sources)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(daemon)

if(VT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# `cmake --install`: the two programs, the shipped configuration (the service reads
# /etc/vtherapist/vtherapist.toml; relative paths in it resolve against that folder), the unit and
# the udev rule that gives the service's group the GPIO chips.
if(TARGET vtherapistd)
  install(TARGETS vtherapistd vtherapist RUNTIME DESTINATION bin)
  install(DIRECTORY config/ DESTINATION /etc/vtherapist
          PATTERN "*.cc" EXCLUDE PATTERN "*.h" EXCLUDE PATTERN "CMakeLists.txt" EXCLUDE)
  install(FILES systemd/vtherapistd.service DESTINATION lib/systemd/system)
  install(FILES systemd/60-vtherapist-gpio.rules DESTINATION lib/udev/rules.d)
  # The kiosk session (systemd/README.md): its unit, its PAM stack and the static user it needs.
  install(FILES systemd/vtherapist-kiosk.service DESTINATION lib/systemd/system)
  install(FILES systemd/vtherapist-kiosk.pam DESTINATION /etc/pam.d RENAME vtherapist-kiosk)
  install(FILES systemd/vtherapist.sysusers DESTINATION lib/sysusers.d RENAME vtherapist.conf)
endif()
