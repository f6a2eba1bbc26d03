# daemon: the executables and what they share.
# - daemon/core: `daemon_core`, the service's parts (session store, systemd notification, signals,
#   loop, session, the kiosk's screen) as a library, so tests link the same code the service runs.
# - daemon/report: `daemon_report`, the clinician's report (reading the store read-only,
#   summaries, JSON, SVG plots, HTML), a library so its tests need no process.
# - daemon/cli: `vtherapist`, the offline command-line tool.
# - daemon/vtherapistd: `vtherapistd`, the service.
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cc)
if(core_sources)
  pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
  pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
  add_library(daemon_core ${core_sources})
  target_include_directories(daemon_core PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(daemon_core PUBLIC motion nlohmann_json::nlohmann_json
                                     PRIVATE PkgConfig::SQLITE3 PkgConfig::LIBSYSTEMD)
  foreach(module config hal render)
    if(TARGET ${module})
      target_link_libraries(daemon_core PUBLIC ${module})
    endif()
  endforeach()
  vt_warnings(daemon_core)
endif()

file(GLOB report_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cc)
if(report_sources AND TARGET daemon_core)
  add_library(daemon_report ${report_sources})
  target_link_libraries(daemon_report PUBLIC daemon_core motion nlohmann_json::nlohmann_json
                                       PRIVATE PkgConfig::SQLITE3)
  vt_warnings(daemon_report)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cc)
  file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
  add_executable(vtherapist ${cli_sources})
  target_link_libraries(vtherapist PRIVATE motion CLI11::CLI11 nlohmann_json::nlohmann_json)
  foreach(module config hal render daemon_core daemon_report)
    if(TARGET ${module})
      target_link_libraries(vtherapist PRIVATE ${module})
    endif()
  endforeach()
  target_compile_definitions(vtherapist PRIVATE VT_VERSION="${PROJECT_VERSION}"
                                                VT_CONFIG_DIR="${VT_CONFIG_DIR}")
  vt_warnings(vtherapist)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vtherapistd/main.cc)
  file(GLOB service_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vtherapistd/*.cc)
  add_executable(vtherapistd ${service_sources})
  target_link_libraries(vtherapistd PRIVATE daemon_core CLI11::CLI11)
  target_compile_definitions(vtherapistd PRIVATE VT_VERSION="${PROJECT_VERSION}")
  vt_warnings(vtherapistd)
endif()
