#include "ui/app_state.h"

#include <cstdio>

namespace hst::ui {

const char* ScreenName(Screen s) {
  switch (s) {
    case Screen::kTeacher: return "teacher";
    case Screen::kTrainee: return "trainee";
    case Screen::kDevice: return "device";
    case Screen::kHandSpin: return "handspin";
    case Screen::kGallery: return "gallery";
  }
  return "?";
}

const char* ScreenTitle(Screen s) {
  switch (s) {
    case Screen::kTeacher: return "Teacher";
    case Screen::kTrainee: return "Trainee";
    case Screen::kDevice: return "Device";
    case Screen::kHandSpin: return "Hand spinning";
    case Screen::kGallery: return "Gallery";
  }
  return "?";
}

std::optional<Screen> ParseScreen(std::string_view name) {
  for (Screen s : kAllScreens)
    if (name == ScreenName(s)) return s;
  return std::nullopt;
}

void Intents::Merge(const Intents& other) {
  if (other.show_screen) show_screen = other.show_screen;
  force_off = force_off || other.force_off;
  enable_forces = enable_forces || other.enable_forces;
  quit = quit || other.quit;
  if (other.status) status = other.status;
  if (other.gallery.tab) gallery.tab = other.gallery.tab;
  if (other.gallery.chosen_k) gallery.chosen_k = other.gallery.chosen_k;
  if (other.gallery.expected_loglik) gallery.expected_loglik = other.gallery.expected_loglik;
  if (other.gallery.show_band) gallery.show_band = other.gallery.show_band;
  if (other.gallery.force_N) gallery.force_N = other.gallery.force_N;
  MergeInto(&device, other.device);
  MergeInto(&teacher, other.teacher);
  MergeInto(&trainee, other.trainee);
  MergeSpinIntents(other.spin, &spin);
}

void ApplyIntents(const Intents& in, AppState* state) {
  if (in.show_screen) state->screen = *in.show_screen;
  if (in.status) {
    state->status = *in.status;
    state->status.posted_s = state->time_s;
  }
  // safety first: an emergency stop in the same frame as "enable" leaves forces off
  if (in.enable_forces && !in.force_off && !state->forces_enabled) {
    state->forces_enabled = true;
    state->status = {"Forces enabled", Severity::kInfo, state->time_s};
  }
  if (in.force_off) {
    state->forces_enabled = false;
    state->status = {"Emergency force-off: all forces are zero until you enable them again",
                     Severity::kWarning, state->time_s};
  }
  if (in.quit) state->quit_requested = true;
  GalleryState& g = state->gallery;
  if (in.gallery.tab) g.tab = *in.gallery.tab;
  if (in.gallery.chosen_k) g.chosen_k = *in.gallery.chosen_k;
  if (in.gallery.expected_loglik) g.expected_loglik = *in.gallery.expected_loglik;
  if (in.gallery.show_band) g.show_band = *in.gallery.show_band;
  if (in.gallery.force_N) g.force_N = *in.gallery.force_N;
  ApplySpinIntents(in.spin, &state->spin);
}

namespace {

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::vector<std::string> StateKeys() {
  std::vector<std::string> keys = {"screen", "forces", "status", "frame", "quit", "gallery.tab", "gallery.chosen_k",
                                   "gallery.expected_loglik", "gallery.show_band", "gallery.force_N", "spin.busy",
                                   "spin.method", "spin.target_deg", "spin.profiles"};
  for (std::string& k : TeacherStateKeys()) keys.push_back(std::move(k));
  for (std::string& k : TraineeStateKeys()) keys.push_back(std::move(k));
  return keys;
}

std::optional<std::string> StateValue(const AppState& s, std::string_view key) {
  if (key == "screen") return ScreenName(s.screen);
  if (key == "forces") return s.forces_enabled ? "on" : "off";
  if (key == "status") return s.status.text;
  if (key == "frame") return std::to_string(s.frame);
  if (key == "quit") return s.quit_requested ? "true" : "false";
  if (key == "gallery.tab") return s.gallery.tab == GalleryTab::kPlots ? "plots" : "scene";
  if (key == "gallery.chosen_k") return std::to_string(s.gallery.chosen_k);
  if (key == "gallery.expected_loglik") return Number(s.gallery.expected_loglik);
  if (key == "gallery.show_band") return s.gallery.show_band ? "true" : "false";
  if (key == "gallery.force_N") return Number(s.gallery.force_N);
  if (key == "spin.busy") return s.spin.running ? "true" : "false";
  if (key == "spin.method") return kSpinMethods[s.spin.settings.method];
  if (key == "spin.target_deg") return Number(s.spin.settings.target_deg);
  if (key == "spin.profiles") return std::to_string(s.spin.session ? s.spin.session->profiles.size() : 0);
  if (key.starts_with("trainee.")) return TraineeStateValue(s.trainee, key);
  return TeacherStateValue(s.teacher, s.device, key);
}

}  // namespace hst::ui
