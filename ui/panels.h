// Every panel of the app: a function of the frame's Snapshot (read only) that returns Intents.
// View-only state a panel keeps between frames (a camera, canned data) is passed in explicitly;
// there is no static UI state. One panel per file (ui/panel_*.cpp).
#pragma once

#include "ui/app_state.h"
#include "ui/gallery_data.h"
#include "ui/scene_description.h"
#include "ui/scene_view.h"
#include "ui/teacher_panels.h"
#include "ui/trainee_panels.h"
#include "ui/spin_panel.h"

namespace hst::ui {

class SceneRenderer;

// clang-format off
struct GalleryView {
  GalleryData data = MakeGalleryData();      // the canned data every gallery widget shows
  SceneViewState scene;                      // the 3-D tab's camera
  bool tab_synced = false;                   // ImGui's selected tab has caught up with the state
};

struct UiState {                             // what the panels keep between frames
  GalleryView gallery;
  TeacherView teacher;                       // teacher_panels.h
  TraineeView trainee;                       // trainee_panels.h
  DeviceScreenView device;
  SpinView spin;                             // ui/spin_panel.h
};
// clang-format on

// left column: the screen switcher and the emergency force-off
Intents DrawSidebar(const Snapshot& s);
// bottom line: the latest status message, the safety state, the frame time
Intents DrawStatusBar(const Snapshot& s);
// a screen whose panels arrive with later work: says what it will hold
Intents DrawPendingScreen(const Snapshot& s, Screen screen);
// the widget gallery: every custom widget with canned data (plots tab, 3-D tab)
Intents DrawGallery(const Snapshot& s, GalleryView* view, SceneRenderer* renderer);

// the gallery's 3-D scene: workspace box, demonstrations, GMM ellipsoids, GMR tube, trainee
// attempt, grip and force arrow
SceneDescription GalleryScene(const GalleryData& data, const GalleryState& state);

}  // namespace hst::ui
