// Figures as pictures: a FigureSpec (ui/figure.h) drawn by the app's own plot widget into an
// off-screen framebuffer and read back, for "Export PNG" in the app and the study report's PNGs.
//
// Works with whatever OpenGL context is current (the window's GLFW/libGL context or an OSMesa one;
// at least GL 3.0 or ARB_framebuffer_object for the framebuffer object). Each call runs a
// temporary ImGui context of its own with the app's fonts and style and the OpenGL2 renderer
// backend (whose data is per ImGui context), so it may be called in the middle of the app's frame,
// e.g. from a button handler -- but not between plot::Begin and plot::End. Afterwards the previous
// ImGui context and the GL framebuffer bindings, viewport, scissor box, clear colour and pack
// alignment are as they were, so the app's next frame is unchanged.
#pragma once

#include <stdexcept>
#include <vector>

#include "ui/figure.h"
#include "ui/image.h"

namespace hst::ui {

// why a figure could not be rendered: no current GL context, no framebuffer objects, a size the
// context cannot allocate, a malformed FigureSpec or a GL error; the message says which
class FigureRenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// the figure as an opaque RGBA image of exactly width_px x height_px (rows top-down)
Image RenderFigure(const FigureSpec& figure, int width_px, int height_px);

// several figures stacked top to bottom in one image, each an equal share of the height (one
// panel per axis of a trajectory, say); panels must not be empty
Image RenderFigurePanels(const std::vector<FigureSpec>& panels, int width_px, int height_px);

}  // namespace hst::ui
