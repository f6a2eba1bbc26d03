# Fails when a module includes a module it must not (README, "Layout"): the modules point one way,
# daemon -> {config, hal, render} -> vision -> motion -> base, and a lower module never includes a
# higher one. Run as the ctest `module_layers`:
#   cmake -DSOURCE_DIR=<tree> -P tests/layers/module_layers.cmake
cmake_minimum_required(VERSION 3.25)

if(NOT SOURCE_DIR)
  message(FATAL_ERROR "module_layers: pass -DSOURCE_DIR=<source tree>")
endif()

# Each module and the modules its files may include (besides its own).
set(allowed_base "")
set(allowed_motion "base")
set(allowed_vision "base;motion")
set(allowed_config "base;motion")
# ... and single headers of a module it may not include otherwise: config fills hal's and render's
# vendor-free option types directly (README, "Layout"), and checks body names with the one parser
# of them (pure text).
set(allowed_files_config
    "hal/button_debouncer.h;hal/gpio_options.h;render/render_options.h;vision/body_name.h")
set(allowed_hal "base;motion;vision")
set(allowed_render "base;motion;vision")
set(allowed_daemon/store "base;motion")
set(allowed_daemon/fleet "base;motion;daemon/store")
set(allowed_daemon/core "base;motion;vision;config;hal;render;daemon/store;daemon/fleet")
set(allowed_daemon/uplink "base;daemon/store")
set(allowed_daemon/vtherapist_uplink "base;config;daemon/store;daemon/uplink")
set(allowed_daemon/hub "base;daemon/store;daemon/fleet;daemon/uplink")
set(allowed_daemon/vtherapist_hub "base;config;daemon/uplink;daemon/hub")
set(allowed_daemon/report "base;motion;daemon/store;daemon/fleet")
set(allowed_daemon/cli "base;motion;vision;config;hal;render;daemon/store;daemon/core;daemon/report")
set(allowed_daemon/vtherapistd "base;motion;config;hal;render;daemon/store;daemon/core")
set(modules base motion vision config hal render daemon/store daemon/fleet daemon/core daemon/report
            daemon/cli daemon/vtherapistd daemon/uplink daemon/vtherapist_uplink daemon/hub
            daemon/vtherapist_hub)

set(violations "")
foreach(module ${modules})
  file(GLOB sources ${SOURCE_DIR}/${module}/*.h ${SOURCE_DIR}/${module}/*.cc)
  foreach(source ${sources})
    file(STRINGS ${source} includes REGEX "^#include \"")
    foreach(line ${includes})
      string(REGEX REPLACE "^#include \"(.*)/[^/]+\".*$" "\\1" included "${line}")
      string(REGEX REPLACE "^#include \"([^\"]*)\".*$" "\\1" header "${line}")
      if(included STREQUAL line OR included STREQUAL module)
        continue()  # a file beside it, or not a project path
      endif()
      if(NOT included IN_LIST modules)
        continue()  # a generated or third-party header
      endif()
      if(NOT included IN_LIST allowed_${module} AND NOT header IN_LIST allowed_files_${module})
        file(RELATIVE_PATH relative ${SOURCE_DIR} ${source})
        string(REPLACE ";" ", " may "${allowed_${module}}")
        list(APPEND violations "${relative}: ${line} (${module} may include only: ${may})")
      endif()
    endforeach()
  endforeach()
endforeach()

if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "module_layers: includes that point upward:\n  ${text}")
endif()
list(LENGTH modules count)
message(STATUS "module_layers: ${count} modules, every include points downward")
