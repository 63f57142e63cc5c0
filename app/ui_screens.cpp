#include "app/ui_screens.h"

namespace hst::app {

std::optional<ui::AppState> InitialStateFor(const std::string& screen, ui::AppState base) {
  if (screen == "gallery-scene") {
    base.screen = ui::Screen::kGallery;
    base.gallery.tab = ui::GalleryTab::kScene;
    return base;
  }
  const std::optional<ui::Screen> s = ui::ParseScreen(screen);
  if (!s) return std::nullopt;
  base.screen = *s;
  return base;
}

const char* ScreenChoices() { return "teacher, trainee, device, handspin, gallery, gallery-scene"; }

}  // namespace hst::app
