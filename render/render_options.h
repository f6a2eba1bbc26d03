// The renderer's options that the configuration chooses, vendor-free (no GL header): the one
// place their values, names and defaults are defined. config/ fills its [render] table with
// these types directly; render/ uses them.
#pragma once

#include <string_view>

namespace vt::render {

// Which library and platform makes the GL context.
enum class GlBackend {
  kAuto,            // kEglDevice, then kEglSurfaceless, then kOsMesa: the first that works
  kEglDevice,       // EGL_EXT_platform_device: a GPU (or llvmpipe's software device), no display
  kEglSurfaceless,  // EGL_MESA_platform_surfaceless
  kOsMesa,          // libOSMesa (loaded at run time), Mesa's software rasteriser in memory
  // EGL_KHR_platform_wayland: a window on the compositor (the wayland sink's own context; not a
  // [render] backend choice, since only a window sink can make one).
  kEglWayland,
  // EGL_KHR_platform_gbm: the scanout buffers of the kms sink's card (its own context, likewise
  // not a [render] choice).
  kEglGbm,
};

// "auto", "egl-device", "egl-surfaceless", "osmesa", as configuration files spell it, and
// "egl-wayland", "egl-gbm".
constexpr std::string_view GlBackendName(GlBackend backend) {
  switch (backend) {
    case GlBackend::kAuto:
      return "auto";
    case GlBackend::kEglDevice:
      return "egl-device";
    case GlBackend::kEglSurfaceless:
      return "egl-surfaceless";
    case GlBackend::kOsMesa:
      return "osmesa";
    case GlBackend::kEglWayland:
      return "egl-wayland";
    case GlBackend::kEglGbm:
      return "egl-gbm";
  }
  return "unknown";
}

// Where the patient's figure stands.
enum class FigureLayout {
  kSideBySide,    // "side-by-side": therapist on the screen's left, patient on its right
  kSuperimposed,  // "superimposed": the patient's figure over the therapist's, pelvis on pelvis
};

// "side-by-side" or "superimposed".
constexpr std::string_view FigureLayoutName(FigureLayout layout) {
  return layout == FigureLayout::kSuperimposed ? "superimposed" : "side-by-side";
}

// What the therapist and the patient are drawn as ([render] figure).
enum class FigureStyle {
  kHuman,     // "human": skinned human bodies (render/avatar.h)
  kCapsules,  // "capsules": spheres at the joints and capsules along the bones
};

constexpr std::string_view FigureStyleName(FigureStyle style) {
  return style == FigureStyle::kCapsules ? "capsules" : "human";
}

// The avatars' skin tones, light to dark (five steps of the range of human skin, sRGB).
enum class SkinTone { kLight, kMediumLight, kMedium, kMediumDark, kDark };
inline constexpr SkinTone kSkinTones[] = {SkinTone::kLight, SkinTone::kMediumLight,
                                          SkinTone::kMedium, SkinTone::kMediumDark,
                                          SkinTone::kDark};

// "light", "medium-light", "medium", "medium-dark", "dark".
constexpr std::string_view SkinToneName(SkinTone tone) {
  switch (tone) {
    case SkinTone::kLight:
      return "light";
    case SkinTone::kMediumLight:
      return "medium-light";
    case SkinTone::kMedium:
      return "medium";
    case SkinTone::kMediumDark:
      return "medium-dark";
    case SkinTone::kDark:
      return "dark";
  }
  return "unknown";
}

// The avatars' bodies when the configuration names none (issue #20): the therapist
// female_average, the patient male_average unless the patient's program names one.
inline constexpr std::string_view kDefaultTherapistBody = "female_average";
inline constexpr std::string_view kDefaultPatientBody = "male_average";

// The kiosk's resolution (issue #6: 1280x720, read from 2 m).
inline constexpr int kKioskWidth = 1280;
inline constexpr int kKioskHeight = 720;

// Multisample anti-aliasing samples. The kiosk renders without (4x triples a frame's cost on a
// software rasteriser, BENCHMARKS.md; a kiosk with a GPU sets 4); offline pictures (the
// renderer's own default, `vtherapist render`) use 4.
inline constexpr int kKioskSamples = 0;
inline constexpr int kPictureSamples = 4;

}  // namespace vt::render
