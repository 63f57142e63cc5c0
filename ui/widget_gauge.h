// The force gauge: a horizontal bar for a force magnitude against the device's limit, with the
// value written beside it. Colour by zone (Okabe-Ito): bluish green below 60% of the limit,
// orange up to the limit, vermillion beyond it (the servo loop clamps there).
#pragma once

#include <imgui.h>

namespace hst::ui {

// one gauge item of the given width (<= 0: available width) for |f| = force_N on a 0..limit_N*1.25
// scale; registered as automation_name
void ForceGauge(const char* automation_name, const char* label, double force_N, double limit_N, float width = 0.0f);

// the zone colour of a force relative to the limit
ImU32 ForceZoneColor(double force_N, double limit_N);

}  // namespace hst::ui
