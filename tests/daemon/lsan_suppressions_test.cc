// LeakSanitizer suppressions for daemon_tests under VT_SANITIZE=ON: the service opens the depth
// sensor's body source (OpenNI2, never shut down, see hal/openni_depth_reader.cc) and draws the
// kiosk's screen (Mesa). Only frames in those libraries are suppressed, as in tests/hal and
// tests/render; the runtime calls this hook, nothing else does.
extern "C" const char* __lsan_default_suppressions();  // NOLINT(bugprone-reserved-identifier)
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOniFile\nleak:libPSLink\nleak:libPS1080\nleak:libOpenNI2\nleak:libDummyDevice\n"
         "leak:libOSMesa.so\nleak:swrast_dri.so\nleak:libgallium\nleak:libLLVM\n";
}
