// The app's logic through its real panels, with no renderer: clicks by automation name, keys,
// typing, and what they do to the app state.
#include <gtest/gtest.h>
#include <link.h>

#include <string>

#include "tests/ui/null_host.h"
#include "ui/app_state.h"
#include "ui/shortcuts.h"
#include "ui/widget_plot.h"

namespace hst::ui {
namespace {

using test::NullHost;

TEST(UiLogic, RunsWithoutAnyGlLibrary) {
  // the UI library calls gl* only from the GL scene renderer, which this program never creates
  std::string gl_libs;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* out) {
        const std::string name = info->dlpi_name ? info->dlpi_name : "";
        if (name.find("libGL.so") != std::string::npos || name.find("libOSMesa") != std::string::npos ||
            name.find("libGLX") != std::string::npos)
          *static_cast<std::string*>(out) += name + " ";
        return 0;
      },
      &gl_libs);
  EXPECT_EQ(gl_libs, "");
}

TEST(UiLogic, LoadsDejaVuSans) {
  NullHost host;
  EXPECT_FALSE(host.fonts().fallback) << host.fonts().notice;
  EXPECT_NE(host.fonts().path.find("DejaVuSans.ttf"), std::string::npos);
  EXPECT_NE(host.fonts().digest, 0u);
}

TEST(UiLogic, MissingFontFallsBackToTheBuiltInOneWithANotice) {
  UiOptions options;
  options.font_path = "/nonexistent/font.ttf";
  FontReport report;
  ImGuiContext* ctx = CreateUiContext(options, &report);
  EXPECT_TRUE(report.fallback);
  EXPECT_NE(report.notice.find("/nonexistent/font.ttf"), std::string::npos);
  EXPECT_TRUE(ImGui::GetIO().Fonts->IsBuilt());
  DestroyUiContext(ctx);
}

TEST(UiLogic, ACorruptFontFileIsRejectedBeforeImGuiSeesIt) {
  // ImGui asserts (aborts) on a TTF it cannot parse; the setup must catch it first
  const std::string path = testing::TempDir() + "/not_a_font.ttf";
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fputs("this is not a TrueType font, just text of some length", f);
  std::fclose(f);
  UiOptions options;
  options.font_path = path;
  FontReport report;
  ImGuiContext* ctx = CreateUiContext(options, &report);
  EXPECT_TRUE(report.fallback);
  DestroyUiContext(ctx);
}

TEST(UiLogic, SidebarSwitchesScreens) {
  NullHost host;
  EXPECT_EQ(host.state().screen, Screen::kTeacher);
  EXPECT_TRUE(host.driver().Exists("screen.teacher"));
  host.driver().Click("nav.gallery");
  EXPECT_EQ(host.state().screen, Screen::kGallery);
  EXPECT_TRUE(host.driver().Exists("screen.gallery"));
  EXPECT_FALSE(host.driver().Exists("screen.teacher"));
  EXPECT_TRUE(host.driver().Item("gallery.xyz").visible);
  host.driver().Click("nav.device");
  EXPECT_EQ(host.state().screen, Screen::kDevice);
  EXPECT_FALSE(host.driver().Exists("gallery.xyz"));
}

TEST(UiLogic, ButtonFiresExactlyOncePerClick) {
  NullHost host;
  host.driver().Click("safety.force_off");
  EXPECT_FALSE(host.state().forces_enabled);
  // the same spot now holds "Enable forces"; clicking it once turns forces back on, and the
  // second click (a separate click, not a double click) turns them off again
  host.driver().Click("safety.enable_forces");
  EXPECT_TRUE(host.state().forces_enabled);
  host.driver().Click("safety.force_off");
  EXPECT_FALSE(host.state().forces_enabled);
}

TEST(UiLogic, FunctionKeysSwitchScreensAndCtrlQQuits) {
  NullHost host;
  host.driver().Press({Key::kF5});
  EXPECT_EQ(host.state().screen, Screen::kGallery);
  host.driver().Press({Key::kF2});
  EXPECT_EQ(host.state().screen, Screen::kTrainee);
  host.driver().Press({Key::kQ});  // Q without Ctrl is not the shortcut
  EXPECT_FALSE(host.state().quit_requested);
  host.driver().Press({Key::kQ, true});
  EXPECT_TRUE(host.state().quit_requested);
}

TEST(UiLogic, TypingIntoAFieldCommitsOnEnterAndMovesTheLine) {
  AppState initial;
  initial.screen = Screen::kGallery;
  NullHost host(initial);
  const float y_before = host.driver().Item("gallery.scores.series.expected").min.y;
  host.driver().Click("gallery.expected_loglik");
  // while the field has the keyboard, F-keys do not switch screens...
  host.driver().Press({Key::kA, true});  // select all
  host.driver().Type("-15.5");
  host.driver().Press({Key::kF1});
  EXPECT_EQ(host.state().screen, Screen::kGallery);
  EXPECT_DOUBLE_EQ(host.state().gallery.expected_loglik, -9.0);  // not committed yet
  host.driver().Press({Key::kEnter});
  EXPECT_DOUBLE_EQ(host.state().gallery.expected_loglik, -15.5);
  // ...and the expected-likelihood line is drawn lower in the score plot (y grows downward)
  host.driver().Frames(1);
  EXPECT_GT(host.driver().Item("gallery.scores.series.expected").min.y, y_before + 20);
}

TEST(UiLogic, EmergencyForceOffWorksEvenWhileTyping) {
  AppState initial;
  initial.screen = Screen::kGallery;
  NullHost host(initial);
  host.driver().Click("gallery.expected_loglik");
  host.driver().Type("12");
  host.driver().Press({Key::kEscape});
  EXPECT_FALSE(host.state().forces_enabled);
  EXPECT_NE(host.state().status.text.find("force-off"), std::string::npos);
  EXPECT_DOUBLE_EQ(host.state().gallery.expected_loglik, -9.0);  // Escape also cancelled the edit
}

TEST(UiLogic, LegendClickTogglesASeriesWithoutMovingTheAxes) {
  AppState initial;
  initial.screen = Screen::kGallery;
  NullHost host(initial);
  Driver& d = host.driver();
  ASSERT_TRUE(d.Exists("gallery.xyz.series.x"));
  const ExposedItem plot = d.Item("gallery.xyz");
  const ExposedItem y_before = d.Item("gallery.xyz.series.y");
  d.Click("gallery.xyz.legend.x");
  EXPECT_FALSE(d.Exists("gallery.xyz.series.x"));
  EXPECT_TRUE(d.Exists("gallery.xyz.legend.x"));  // the entry stays, dimmed
  // the other series did not move
  EXPECT_EQ(d.Item("gallery.xyz.series.y").min.y, y_before.min.y);
  EXPECT_EQ(d.Item("gallery.xyz.series.y").max.y, y_before.max.y);
  d.Click("gallery.xyz.legend.x");
  EXPECT_TRUE(d.Exists("gallery.xyz.series.x"));
  // every series lies inside its plot
  for (const char* s : {"gallery.xyz.series.x", "gallery.xyz.series.y", "gallery.xyz.series.z"}) {
    const ExposedItem& item = d.Item(s);
    EXPECT_GE(item.min.x, plot.min.x) << s;
    EXPECT_LE(item.max.x, plot.max.x) << s;
    EXPECT_GE(item.min.y, plot.min.y) << s;
    EXPECT_LE(item.max.y, plot.max.y) << s;
  }
}

TEST(UiLogic, CheckboxAndSliderGoThroughIntents) {
  AppState initial;
  initial.screen = Screen::kGallery;
  NullHost host(initial);
  const float band_top = host.driver().Item("gallery.xyz.series.x").min.y;
  host.driver().Click("gallery.show_band");
  EXPECT_FALSE(host.state().gallery.show_band);
  // without its +-2 sigma band, series x reaches less far up
  EXPECT_GT(host.driver().Item("gallery.xyz.series.x").min.y, band_top);
  // dragging the K slider to its right end selects K = 8
  host.driver().Drag("gallery.chosen_k", ImVec2(400, 0));
  EXPECT_EQ(host.state().gallery.chosen_k, 8);
  EXPECT_EQ(host.app().last_intents().gallery.chosen_k, std::nullopt);  // no intent once released
}

TEST(UiLogic, SceneViewOrbitsZoomsAndResets) {
  AppState initial;
  initial.screen = Screen::kGallery;
  NullHost host(initial);
  host.driver().Click("gallery.tab.scene");
  EXPECT_EQ(host.state().gallery.tab, GalleryTab::kScene);
  ASSERT_TRUE(host.driver().Item("gallery.scene").visible);
  const OrbitCamera start = host.app().ui().gallery.scene.camera;
  host.driver().Drag("gallery.scene", ImVec2(100, 0));
  const OrbitCamera dragged = host.app().ui().gallery.scene.camera;
  EXPECT_NEAR(dragged.yaw_rad, start.yaw_rad - 1.0f, 1e-4f);  // 100 px at 0.01 rad/px
  EXPECT_FLOAT_EQ(dragged.pitch_rad, start.pitch_rad);
  host.driver().Scroll("gallery.scene", 2);
  EXPECT_NEAR(host.app().ui().gallery.scene.camera.distance_m, start.distance_m * 0.81f, 1e-5f);
  host.driver().DoubleClick("gallery.scene");
  EXPECT_FLOAT_EQ(host.app().ui().gallery.scene.camera.yaw_rad, start.yaw_rad);
  EXPECT_FLOAT_EQ(host.app().ui().gallery.scene.camera.distance_m, start.distance_m);
  // back to the plots tab by a click, and the state follows
  host.driver().Click("gallery.tab.plots");
  EXPECT_EQ(host.state().gallery.tab, GalleryTab::kPlots);
}

TEST(UiLogic, InitialTabComesFromTheState) {
  AppState initial;
  initial.screen = Screen::kGallery;
  initial.gallery.tab = GalleryTab::kScene;
  NullHost host(initial);
  EXPECT_TRUE(host.driver().Exists("gallery.scene"));
  EXPECT_EQ(host.state().gallery.tab, GalleryTab::kScene);
}

TEST(UiLogic, MissingWidgetErrorNamesItsNeighbours) {
  NullHost host;
  try {
    host.driver().Click("nav.galery");
    FAIL() << "a misspelt name must not click anything";
  } catch (const DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("nav.gallery"), std::string::npos) << e.what();
  }
}

TEST(UiLogic, SettleStopsWhenFramesRepeat) {
  AppState initial;
  initial.screen = Screen::kGallery;
  NullHost host(initial);
  EXPECT_LE(host.driver().Settle(), 3);
}

TEST(UiLogic, AFrameLeftHalfBuiltByAnExceptionIsRecovered) {
  NullHost host;
  // what App::Frame does when a panel throws mid-frame: windows, a child and a plot left open
  ImGui::GetIO().DeltaTime = 1.0f / 60.0f;
  ImGui::NewFrame();
  try {
    ImGui::Begin("half-built");
    ImGui::BeginChild("child");
    ASSERT_TRUE(plot::Begin("##plot", ImVec2(200, 100)));
    throw std::runtime_error("a panel failed");
  } catch (const std::runtime_error&) {
    RecoverImGuiStacks();
    plot::AbandonAfterError();
  }
  ImGui::Render();
  // the next frames run normally, plots included
  host.app().host_state().screen = Screen::kGallery;
  host.driver().Frames(3);
  EXPECT_TRUE(host.driver().Exists("gallery.xyz"));
}

TEST(Intents, ForceOffWinsOverEnableInTheSameFrame) {
  AppState s;
  s.forces_enabled = false;
  Intents i;
  i.enable_forces = true;
  i.force_off = true;
  ApplyIntents(i, &s);
  EXPECT_FALSE(s.forces_enabled);
  Intents enable;
  enable.enable_forces = true;
  ApplyIntents(enable, &s);
  EXPECT_TRUE(s.forces_enabled);
}

TEST(Intents, MergeKeepsEveryRequest) {
  Intents a, b;
  a.show_screen = Screen::kDevice;
  a.force_off = true;
  b.gallery.chosen_k = 3;
  a.Merge(b);
  EXPECT_EQ(a.show_screen, Screen::kDevice);
  EXPECT_TRUE(a.force_off);
  EXPECT_EQ(a.gallery.chosen_k, 3);
}

TEST(Shortcuts, EveryChordIsUniqueAndHasAName) {
  const auto table = Shortcuts();
  for (size_t i = 0; i < table.size(); ++i) {
    EXPECT_FALSE(ChordName(table[i].chord).empty());
    for (size_t j = i + 1; j < table.size(); ++j) EXPECT_FALSE(table[i].chord == table[j].chord);
  }
  EXPECT_EQ(ShortcutLabel(Action::kForceOff), "Escape");
}

TEST(Keys, ChordsRoundTripThroughTheirNames) {
  for (const char* s : {"F5", "Escape", "Ctrl+Q", "Ctrl+Shift+S", "Enter", "Alt+F4", "7"}) {
    const auto chord = ParseChord(s);
    ASSERT_TRUE(chord) << s;
    EXPECT_EQ(ChordName(*chord), s);
  }
  EXPECT_EQ(ParseChord("ctrl+q"), (Chord{Key::kQ, true}));
  EXPECT_FALSE(ParseChord("hyper+q"));
  EXPECT_FALSE(ParseChord("F13"));
  // found by the ui_script fuzzer: a function key number beyond int threw std::out_of_range
  EXPECT_FALSE(ParseChord("F0033333003333"));
  EXPECT_FALSE(ParseChord("ctrl+F99999999999999999999"));
  EXPECT_FALSE(ParseChord("F0"));
  EXPECT_EQ(ParseChord("F12"), (Chord{Key::kF12}));
}

}  // namespace
}  // namespace hst::ui
