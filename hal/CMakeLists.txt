# hal: hardware behind small interfaces that speak motion/ types (DESIGN.md). Every .cc in this
# folder belongs to it; no vendor header leaks out of a backend.
pkg_check_modules(LIBGPIOD REQUIRED IMPORTED_TARGET libgpiod)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
# Spoken guidance (speech_synthesis.cc): Debian's libespeak-ng-dev ships espeak-ng.pc.
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
# Its playback (speech_output.cc): Debian's libasound2-dev ships alsa.pc.
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)
# Debian's libopenni2-dev ships libopenni2.pc; elsewhere find the header and library by hand.
pkg_check_modules(OPENNI2 IMPORTED_TARGET libopenni2)
if(NOT OPENNI2_FOUND)
  find_path(OPENNI2_INCLUDE_DIR OpenNI.h PATH_SUFFIXES openni2 REQUIRED)
  find_library(OPENNI2_LIBRARY OpenNI2 REQUIRED)
  add_library(vt_openni2 INTERFACE)
  target_include_directories(vt_openni2 INTERFACE ${OPENNI2_INCLUDE_DIR})
  target_link_libraries(vt_openni2 INTERFACE ${OPENNI2_LIBRARY})
  set(VT_OPENNI2_TARGET vt_openni2)
else()
  set(VT_OPENNI2_TARGET PkgConfig::OPENNI2)
endif()
file(GLOB hal_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(hal ${hal_sources})
# The vendor libraries are private: only gpiod_buttons.cc includes <gpiod.h>, only openni_*.cc
# include <OpenNI.h>, only usb_*.cc include <libusb.h>, only speech_synthesis.cc includes
# <espeak-ng/speak_lib.h>, only speech_output.cc includes <alsa/asoundlib.h>.
target_link_libraries(hal PUBLIC motion vision PRIVATE PkgConfig::LIBGPIOD PkgConfig::LIBUSB
                                                PkgConfig::ESPEAK_NG PkgConfig::ALSA
                                                ${VT_OPENNI2_TARGET})
# OpenNI2's headers are not -Wpedantic/-Wshadow clean: include them as system headers.
get_target_property(vt_openni2_includes ${VT_OPENNI2_TARGET} INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(hal SYSTEM PRIVATE ${vt_openni2_includes})
vt_warnings(hal)
