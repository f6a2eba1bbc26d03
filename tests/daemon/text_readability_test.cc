// Readability at 2-3 m (issue #21), measured on the frames the renderer draws, in every shipped
// language: the instruction's capitals at least 5 % of the screen's height, the score's at least
// 8 %, and every text at least 7:1 against what is behind it (WCAG 2 AAA contrast, relative
// luminance of sRGB). Every text fits on the screen and every character has a glyph in the font.
//
// How it is measured: each scene is drawn twice at the kiosk's 1280x720, once with its texts
// and once with their ink transparent (panels kept), so the difference is the ink and the second
// frame is the background behind it. The layout's quads (render/glyph_atlas.h, the renderer's
// own layout) say where each glyph is. A glyph's drawn height is its rows with at least half
// the text's full ink; the cap height is the lower quartile of the glyphs standing on the baseline
// that are at least 85 % as tall as the tall ones (the 90th percentile, so that an accented
// capital does not set it): capitals, digits and ascenders, not x-height letters. Contrast is taken
// at every fully inked pixel against the background pixel under it, and the worst 1 % must still
// pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "config/message_catalogue.h"
#include "config/patient_profile_file.h"
#include "daemon/core/screen_scene.h"
#include "render/exercise_scene.h"
#include "render/glyph_atlas.h"
#include "render/renderer.h"
#include "render/status_scene.h"
#include "session_fixture.h"
#include "test_paths.h"

namespace vt::daemon {
namespace {

constexpr int kWidth = 1280;
constexpr int kHeight = 720;
constexpr double kMinInstructionCap = 0.05;  // issue #21
constexpr double kMinScoreCap = 0.08;
constexpr double kMinContrast = 7.0;  // WCAG 2.x, success criterion 1.4.6 (AAA)

// WCAG 2.x relative luminance of an 8-bit sRGB pixel.
double Luminance(const uint8_t* p) {
  auto linear = [](uint8_t c) {
    const double s = c / 255.0;
    return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
  };
  return 0.2126 * linear(p[0]) + 0.7152 * linear(p[1]) + 0.0722 * linear(p[2]);
}

double Contrast(const uint8_t* a, const uint8_t* b) {
  const double la = Luminance(a), lb = Luminance(b);
  return (std::max(la, lb) + 0.05) / (std::min(la, lb) + 0.05);
}

int InkOf(const render::Image& with, const render::Image& without, int x, int y) {
  const uint8_t* a = with.Pixel(x, y);
  const uint8_t* b = without.Pixel(x, y);
  return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

struct TextMeasure {
  double cap_fraction = 0;    // cap height / screen height
  double worst_contrast = 0;  // the 1st percentile over fully inked pixels
  bool fits = false;          // inside the screen
  bool every_glyph = false;   // no character fell back to the font's .notdef
  int ink_pixels = 0;
};

class TextReadabilityTest : public SessionTest {
 protected:
  void SetUp() override {
    SessionTest::SetUp();
    render::RendererOptions options;
    options.width = kWidth;
    options.height = kHeight;
    options.samples = config_.render.samples;  // as the kiosk draws
    auto renderer = render::Renderer::TryCreate(options);
    ASSERT_TRUE(renderer.ok()) << renderer.error().Message();
    renderer_ = std::make_unique<render::Renderer>(std::move(*renderer));
    catalogue_ = std::make_shared<const config::MessageCatalogue>(
        config::LoadMessageCatalogue(vt::test::ConfigDir() + "/messages", nullptr));
  }

  // A session of the bent-elbow patient in `language`, one repetition scored and a reminder
  // showing (the exercise screen with every kind of text on it).
  render::Scene ExerciseScreen(const std::string& language) {
    auto profile = config::LoadPatientProfile(vt::test::ConfigDir() + "/patients/bent-elbow.toml");
    EXPECT_TRUE(profile.ok());
    config_.program.language = language;
    UsePatient(*profile);
    session_->SetCatalogue(catalogue_);
    Tick({Press(hal::Button::kStart)});
    RunUntil(SessionState::kExercise);
    for (int i = 0; i < 30 * 60 && session_->runner() != nullptr; ++i) {
      Tick();
      const ExerciseRunner* runner = session_->runner();
      if (runner->completed() >= 1 && session_->state() == SessionState::kExercise &&
          runner->feedback().reminders != 0) {
        break;
      }
    }
    PatientView patient{source_->joint_names(), frame_.positions, frame_.tracked};
    return BuildScreenScene(*session_, patient, render::FigureLayout::kSideBySide,
                            static_cast<double>(kWidth) / kHeight);
  }

  render::Scene StatusScreen(const config::Messages& m, render::StatusScreen screen) {
    using config::MessageId;
    switch (screen) {
      case render::StatusScreen::kPressStart:
        return render::BuildStatusScene(
            screen, {m.Text(MessageId::kPressStartTitle), m.Text(MessageId::kPressStartHint), {}});
      case render::StatusScreen::kStepIntoView:
        return render::BuildStatusScene(
            screen,
            {m.Text(MessageId::kStepIntoViewTitle), m.Text(MessageId::kStepIntoViewHint), {}});
      case render::StatusScreen::kSensorDisconnected:
        return render::BuildStatusScene(
            screen, {m.Text(MessageId::kSensorLostTitle), m.Text(MessageId::kSensorLostHint), {}});
      case render::StatusScreen::kWellDone:
        break;
    }
    score_ = m.Format(MessageId::kScore, {{"score", "100"}});  // the widest score
    return render::BuildStatusScene(
        screen, {m.Text(MessageId::kWellDoneTitle), m.Text(MessageId::kWellDoneHint), score_});
  }

  // Every text of `scene` measured on its drawn frame.
  std::vector<TextMeasure> Measure(const render::Scene& scene) {
    render::Image with, without;
    EXPECT_TRUE(renderer_->Draw(scene, &with).ok());
    render::Scene blank = scene;
    for (render::TextDrawable& text : blank.texts) text.colour.a = 0.0f;
    EXPECT_TRUE(renderer_->Draw(blank, &without).ok());
    std::vector<TextMeasure> out;
    for (const render::TextDrawable& text : scene.texts) {
      out.push_back(MeasureText(text, with, without));
    }
    return out;
  }

  TextMeasure MeasureText(const render::TextDrawable& text, const render::Image& with,
                          const render::Image& without) {
    const int line_px = static_cast<int>(std::lround(text.height * kHeight));
    auto atlas =
        render::BuildGlyphAtlas(text.bold ? render::kDejaVuSansBold : render::kDejaVuSans, line_px);
    EXPECT_TRUE(atlas.ok());
    std::vector<render::GlyphQuad> quads;
    const render::TextExtent extent =
        render::LayoutText(*atlas, text.text, text.x * kWidth, text.y * kHeight, text.align, &quads,
                           text.max_width * kWidth);
    TextMeasure m;
    m.fits = extent.left >= 0 && extent.right <= kWidth &&
             extent.top + extent.lines * line_px <= kHeight;
    const auto& shaped = atlas->Shape(text.text);
    m.every_glyph = std::none_of(shaped.begin(), shaped.end(),
                                 [](const render::ShapedGlyph& g) { return g.glyph_id == 0; });
    // The text's full ink: the largest difference under its quads.
    auto clamp_x = [](float v) { return std::clamp(static_cast<int>(v), 0, kWidth); };
    auto clamp_y = [](float v) { return std::clamp(static_cast<int>(v), 0, kHeight); };
    int full = 0;
    for (const render::GlyphQuad& q : quads) {
      for (int y = clamp_y(q.y0); y < clamp_y(q.y1); ++y) {
        for (int x = clamp_x(q.x0); x < clamp_x(q.x1); ++x) {
          full = std::max(full, InkOf(with, without, x, y));
        }
      }
    }
    std::vector<double> contrasts;
    std::vector<int> heights;
    for (const render::GlyphQuad& q : quads) {
      int top = kHeight, bottom = -1;
      for (int y = clamp_y(q.y0); y < clamp_y(q.y1); ++y) {
        for (int x = clamp_x(q.x0); x < clamp_x(q.x1); ++x) {
          const int ink = InkOf(with, without, x, y);
          if (2 * ink >= full) {
            top = std::min(top, y);
            bottom = std::max(bottom, y);
            ++m.ink_pixels;
          }
          if (ink >= full - 2) contrasts.push_back(Contrast(with.Pixel(x, y), without.Pixel(x, y)));
        }
      }
      if (bottom < 0) continue;
      // Standing on its line's baseline (the line whose baseline is nearest under the glyph).
      const double line = std::floor((bottom - extent.top) / line_px);
      const double baseline = extent.top + line * line_px + atlas->ascender();
      if (std::abs(bottom + 1 - baseline) <= 1.0) heights.push_back(bottom + 1 - top);
    }
    if (!heights.empty()) {
      std::sort(heights.begin(), heights.end());
      const int tall_one = heights[(heights.size() - 1) * 9 / 10];
      std::vector<int> tall;
      for (int h : heights) {
        if (h >= 0.85 * tall_one) tall.push_back(h);
      }
      std::sort(tall.begin(), tall.end());
      m.cap_fraction = static_cast<double>(tall[tall.size() / 4]) / kHeight;
    }
    if (!contrasts.empty()) {
      std::sort(contrasts.begin(), contrasts.end());
      m.worst_contrast = contrasts[contrasts.size() / 100];
    }
    return m;
  }

  std::unique_ptr<render::Renderer> renderer_;
  std::shared_ptr<const config::MessageCatalogue> catalogue_;
  std::string score_;
};

void ExpectReadable(const render::TextDrawable& text, const TextMeasure& m, double min_cap) {
  SCOPED_TRACE(text.text);
  EXPECT_GT(m.ink_pixels, 50) << "the text was drawn";
  EXPECT_TRUE(m.fits);
  EXPECT_TRUE(m.every_glyph);
  EXPECT_GE(m.worst_contrast, kMinContrast);
  EXPECT_GE(m.cap_fraction, min_cap);
  std::printf("  %-62.62s cap %4.1f %%  contrast %5.1f:1\n", text.text.c_str(),
              100 * m.cap_fraction, m.worst_contrast);
}

TEST_F(TextReadabilityTest, TheExerciseScreenInEveryLanguage) {
  for (const std::string language : {"en", "de", "es", "fr"}) {
    SCOPED_TRACE(language);
    std::printf("%s, exercise screen:\n", language.c_str());
    const render::Scene scene = ExerciseScreen(language);
    const config::Messages& m = *catalogue_->ForLanguage(language);
    const std::string instruction =
        config::ExerciseTitle(config_.program.exercises[0].entry, language);
    const std::string score = m.Format(config::MessageId::kScore,
                                       {{"score", config::WholeNumber(session_->last_score())}});
    const std::vector<TextMeasure> measured = Measure(scene);
    bool saw_instruction = false, saw_score = false;
    for (size_t i = 0; i < scene.texts.size(); ++i) {
      const render::TextDrawable& text = scene.texts[i];
      const bool is_instruction = text.text == instruction;
      const bool is_score = text.text == score;
      saw_instruction |= is_instruction;
      saw_score |= is_score;
      ExpectReadable(text, measured[i],
                     is_score         ? kMinScoreCap
                     : is_instruction ? kMinInstructionCap
                                      : 0);
    }
    EXPECT_TRUE(saw_instruction);
    EXPECT_TRUE(saw_score);
    EXPECT_GE(scene.texts.size(), 4u) << "instruction, repetition, score and its detail";
  }
}

TEST_F(TextReadabilityTest, TheStatusScreensInEveryLanguage) {
  for (const std::string language : {"en", "de", "es", "fr"}) {
    SCOPED_TRACE(language);
    std::printf("%s, status screens:\n", language.c_str());
    const config::Messages& m = *catalogue_->ForLanguage(language);
    for (render::StatusScreen screen :
         {render::StatusScreen::kPressStart, render::StatusScreen::kStepIntoView,
          render::StatusScreen::kSensorDisconnected, render::StatusScreen::kWellDone}) {
      const render::Scene scene = StatusScreen(m, screen);
      const std::vector<TextMeasure> measured = Measure(scene);
      for (size_t i = 0; i < scene.texts.size(); ++i) {
        // The title and the line under it tell the patient what to do; the score is a score.
        const bool is_score = screen == render::StatusScreen::kWellDone && i == 1;
        ExpectReadable(scene.texts[i], measured[i], is_score ? kMinScoreCap : kMinInstructionCap);
      }
    }
  }
}

TEST_F(TextReadabilityTest, TheMeasureFailsTextThatIsTooSmallOrTooFaint) {
  // The checks can fail: a small grey line on the background is caught by both.
  render::Scene scene;
  scene.texts.push_back(render::CentredLine("Keep your elbow straight", 0.4, 0.05, false,
                                            render::Rgba{0.55f, 0.57f, 0.60f, 1.0f}));
  const TextMeasure m = Measure(scene)[0];
  EXPECT_GT(m.ink_pixels, 50);
  EXPECT_LT(m.cap_fraction, kMinInstructionCap);
  EXPECT_GT(m.cap_fraction, 0.025);  // 0.63 of a 0.05 line
  EXPECT_LT(m.worst_contrast, 4.0);
  EXPECT_GT(m.worst_contrast, 2.0);
}

}  // namespace
}  // namespace vt::daemon
