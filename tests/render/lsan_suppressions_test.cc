// LeakSanitizer suppressions for render_tests under VT_SANITIZE=ON.
//
// Mesa 22.3 leaks inside itself: libOSMesa keeps its framebuffer bookkeeping from
// OSMesaMakeCurrent past OSMesaDestroyContext, and the DRI driver behind EGL (swrast_dri.so,
// libgallium) keeps llvmpipe's shader state. Only frames in those libraries are suppressed. The
// hook is the sanitizer runtime's documented entry point (the reserved name is the runtime's);
// without a sanitizer it is never called.
extern "C" const char* __lsan_default_suppressions();  // NOLINT(bugprone-reserved-identifier)
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\nleak:swrast_dri.so\nleak:libgallium\nleak:libLLVM\n";
}
