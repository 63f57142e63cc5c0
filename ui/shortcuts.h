// The keyboard shortcut table: one place that says which chord does what, read by the shortcut
// handler, shown in the sidebar and in the README. Panels add their actions here.
#pragma once

#include <span>

#include "ui/app_state.h"
#include "ui/keys.h"

namespace hst::ui {

enum class Action {
  kShowTeacher,
  kShowTrainee,
  kShowDevice,
  kShowHandSpin,
  kShowGallery,
  kForceOff,
  kQuit,
  kRecord,     // teacher: start the countdown / stop the recording
  kFitModel,   // teacher: fit the selected skill
  kSaveModel,  // teacher: save the fitted model
};

// clang-format off
struct Shortcut {
  Chord chord;
  Action action;
  const char* description;                   // what the user reads in the help
  bool while_typing;                         // also fires while a text field has the keyboard
};
// clang-format on

std::span<const Shortcut> Shortcuts();
// the chord of an action ("F5"), empty when it has none
std::string ShortcutLabel(Action action);

// the intents of every shortcut pressed this frame (call between NewFrame and Render); the
// emergency force-off works even while typing, everything else waits until the field lets go
Intents ReadShortcuts();

// what an action asks for (the same for a shortcut and for its button)
void RequestAction(Action action, Intents* intents);

}  // namespace hst::ui
