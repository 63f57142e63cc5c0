#include "ui/shortcuts.h"

#include <imgui.h>

namespace hst::ui {

namespace {

constexpr Shortcut kShortcuts[] = {
    {{Key::kF1}, Action::kShowTeacher, "Teacher mode", false},
    {{Key::kF2}, Action::kShowTrainee, "Trainee mode", false},
    {{Key::kF3}, Action::kShowDevice, "Device", false},
    {{Key::kF4}, Action::kShowHandSpin, "Hand spinning", false},
    {{Key::kF5}, Action::kShowGallery, "Widget gallery", false},
    {{Key::kEscape}, Action::kForceOff, "Emergency force-off", true},
    {{Key::kQ, true}, Action::kQuit, "Quit", false},
    {{Key::kR}, Action::kRecord, "Record a demonstration (3-2-1) / stop recording", false},
    {{Key::kF}, Action::kFitModel, "Fit the model of the selected skill", false},
    {{Key::kS, true}, Action::kSaveModel, "Save the fitted model", false},
};

}  // namespace

std::span<const Shortcut> Shortcuts() { return kShortcuts; }

std::string ShortcutLabel(Action action) {
  for (const Shortcut& s : kShortcuts)
    if (s.action == action) return ChordName(s.chord);
  return "";
}

void RequestAction(Action action, Intents* intents) {
  switch (action) {
    case Action::kShowTeacher: intents->show_screen = Screen::kTeacher; break;
    case Action::kShowTrainee: intents->show_screen = Screen::kTrainee; break;
    case Action::kShowDevice: intents->show_screen = Screen::kDevice; break;
    case Action::kShowHandSpin: intents->show_screen = Screen::kHandSpin; break;
    case Action::kShowGallery: intents->show_screen = Screen::kGallery; break;
    case Action::kForceOff: intents->force_off = true; break;
    case Action::kQuit: intents->quit = true; break;
    case Action::kRecord: intents->teacher.record = true; break;
    case Action::kFitModel: intents->teacher.fit = true; break;
    case Action::kSaveModel: intents->teacher.save_model = true; break;
  }
}

Intents ReadShortcuts() {
  Intents intents;
  const bool typing = ImGui::GetIO().WantTextInput;
  for (const Shortcut& s : kShortcuts) {
    if (typing && !s.while_typing) continue;
    if (ChordPressed(s.chord)) RequestAction(s.action, &intents);
  }
  return intents;
}

}  // namespace hst::ui
