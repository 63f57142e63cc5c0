// RenderFigure on an OSMesa context: the pixels a person would see (the line along its path, the
// reference line at its value), the requested size, and the caller's GL and ImGui state untouched.
#include <gtest/gtest.h>

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/osmesa.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "app/osmesa_context.h"
#include "tests/screens/sample_figure.h"
#include "ui/figure_render.h"
#include "ui/imgui_setup.h"

namespace hst::ui {
namespace {

constexpr ImU32 kMagenta = test::kSampleLineColor;
constexpr ImU32 kCyan = test::kSampleReferenceColor;
constexpr ImU32 kRed = IM_COL32(255, 0, 0, 255);

struct Rgb {
  int r, g, b;
};
Rgb Of(ImU32 c) { return {int(c & 0xff), int((c >> 8) & 0xff), int((c >> 16) & 0xff)}; }

bool Near(const Image& im, int x, int y, Rgb c, int tol = 40) {
  const std::uint8_t* p = &im.rgba[(static_cast<std::size_t>(y) * im.width + x) * 4];
  return std::abs(p[0] - c.r) <= tol && std::abs(p[1] - c.g) <= tol && std::abs(p[2] - c.b) <= tol;
}

int CountInRow(const Image& im, int y, Rgb c) {
  int n = 0;
  for (int x = 0; x < im.width; ++x) n += Near(im, x, y, c);
  return n;
}

FigureSpec Diagonal() { return test::SampleFigure(); }

class FigureRender : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(gl_.Create(320, 240, &error)) << error;
  }
  app::OsmesaContext gl_;
};

TEST_F(FigureRender, DrawsTheLineAlongItsPathAndTheReferenceAtItsValue) {
  const Image im = RenderFigure(Diagonal(), 641, 401);
  ASSERT_EQ(im.width, 641);
  ASSERT_EQ(im.height, 401);
  ASSERT_EQ(im.rgba.size(), 641u * 401u * 4u);

  // the reference line: the row with the most cyan, spanning most of the width
  int ref_row = -1, best = 0;
  for (int y = 0; y < im.height; ++y)
    if (const int n = CountInRow(im, y, Of(kCyan)); n > best) best = n, ref_row = y;
  ASSERT_GT(best, im.width / 2) << "no reference line across the plot";

  // the diagonal: per column, the mean row of its magenta pixels
  std::vector<double> cols, rows;
  for (int x = 0; x < im.width; ++x) {
    double sum = 0;
    int n = 0;
    for (int y = 0; y < im.height; ++y)
      if (Near(im, x, y, Of(kMagenta))) sum += y, ++n;
    if (n > 0) cols.push_back(x), rows.push_back(sum / n);
  }
  ASSERT_GT(cols.size(), static_cast<std::size_t>(im.width / 2)) << "the line covers too few columns";
  const double x0 = cols.front(), x1 = cols.back();
  // the line and the reference span the same data area; the reference line is half way up it
  const double y_top = rows.back(), y_bottom = rows.front();  // y = 10 at the right, y = 0 at the left
  EXPECT_LT(y_top, y_bottom) << "larger y must be drawn higher";
  EXPECT_NEAR(ref_row, 0.5 * (y_top + y_bottom), 2.0);
  // every column of the line lies on the straight path between its ends
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const double expected = y_bottom + (y_top - y_bottom) * (cols[i] - x0) / (x1 - x0);
    EXPECT_NEAR(rows[i], expected, 3.0) << "column " << cols[i];
  }
  // the line crosses the reference where x = 5, half way across
  const auto mid = std::min_element(rows.begin(), rows.end(), [&](double a, double b) {
    return std::abs(a - ref_row) < std::abs(b - ref_row);
  });
  EXPECT_NEAR(cols[static_cast<std::size_t>(mid - rows.begin())], 0.5 * (x0 + x1), 3.0);
  // opaque, and not magenta away from the line (the top-left corner is chrome)
  EXPECT_EQ(im.rgba[3], 255);
  EXPECT_FALSE(Near(im, 2, 2, Of(kMagenta)));
}

TEST_F(FigureRender, StacksPanelsTopToBottom) {
  FigureSpec top = Diagonal(), bottom = Diagonal();
  top.title = "top";
  bottom.title = "bottom";
  bottom.lines[0].color = kRed;
  const Image im = RenderFigurePanels({top, bottom}, 400, 500);
  ASSERT_EQ(im.width, 400);
  ASSERT_EQ(im.height, 500);
  int magenta_top = 0, magenta_bottom = 0, red_top = 0, red_bottom = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const bool upper = y < im.height / 2;
      if (Near(im, x, y, Of(kMagenta), 20)) ++(upper ? magenta_top : magenta_bottom);
      if (Near(im, x, y, Of(kRed), 20)) ++(upper ? red_top : red_bottom);
    }
  EXPECT_GT(magenta_top, 200);
  EXPECT_EQ(magenta_bottom, 0);
  EXPECT_GT(red_bottom, 200);
  EXPECT_EQ(red_top, 0);
}

TEST_F(FigureRender, LeavesTheCallersFramebufferViewportAndImGuiContextAsTheyWere) {
  // the caller's state mid-frame: its own ImGui context, a viewport, a clear colour, a scissor box
  ImGuiContext* app_context = CreateUiContext({}, nullptr);
  glViewport(10, 20, 100, 80);
  glScissor(5, 6, 70, 60);
  glEnable(GL_SCISSOR_TEST);
  glClearColor(0.0f, 1.0f, 0.0f, 1.0f);
  glDisable(GL_SCISSOR_TEST);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_SCISSOR_TEST);
  glFinish();
  const std::vector<std::uint8_t> before = gl_.ReadPixelsTopDown();

  const Image im = RenderFigure(Diagonal(), 300, 200);
  EXPECT_EQ(im.width, 300);

  EXPECT_EQ(ImGui::GetCurrentContext(), app_context);
  GLint fbo = -1, viewport[4], scissor[4];
  GLfloat clear[4];
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &fbo);
  glGetIntegerv(GL_VIEWPORT, viewport);
  glGetIntegerv(GL_SCISSOR_BOX, scissor);
  glGetFloatv(GL_COLOR_CLEAR_VALUE, clear);
  EXPECT_EQ(fbo, 0);
  EXPECT_EQ(std::vector<GLint>(viewport, viewport + 4), (std::vector<GLint>{10, 20, 100, 80}));
  EXPECT_EQ(std::vector<GLint>(scissor, scissor + 4), (std::vector<GLint>{5, 6, 70, 60}));
  EXPECT_TRUE(glIsEnabled(GL_SCISSOR_TEST));
  EXPECT_EQ(std::vector<GLfloat>(clear, clear + 4), (std::vector<GLfloat>{0, 1, 0, 1}));
  // the default framebuffer was not drawn into
  EXPECT_EQ(gl_.ReadPixelsTopDown(), before);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  DestroyUiContext(app_context);
}

TEST_F(FigureRender, RestoresAFramebufferObjectTheCallerHadBound) {
  GLuint rb = 0, fbo = 0;
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, 64, 64);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
  RenderFigure(Diagonal(), 200, 150);
  GLint draw = -1, read = -1, bound_rb = -1;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
  glGetIntegerv(GL_RENDERBUFFER_BINDING, &bound_rb);
  EXPECT_EQ(draw, static_cast<GLint>(fbo));
  EXPECT_EQ(read, static_cast<GLint>(fbo));
  EXPECT_EQ(bound_rb, static_cast<GLint>(rb));
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo);
  glDeleteRenderbuffers(1, &rb);
}

TEST_F(FigureRender, TwoRendersOfOneFigureAreIdentical) {
  EXPECT_EQ(RenderFigure(Diagonal(), 256, 160).rgba, RenderFigure(Diagonal(), 256, 160).rgba);
}

TEST_F(FigureRender, RefusesWhatItCannotDrawWithAClearMessage) {
  FigureSpec ragged = Diagonal();
  ragged.lines[0].y.pop_back();
  EXPECT_THROW(RenderFigure(ragged, 300, 200), FigureRenderError);
  EXPECT_THROW(RenderFigure(Diagonal(), 10, 10), FigureRenderError);
  EXPECT_THROW(RenderFigurePanels({}, 300, 200), FigureRenderError);
  try {
    RenderFigure(Diagonal(), 100000, 200);
    ADD_FAILURE() << "an impossible size was accepted";
  } catch (const FigureRenderError& e) {
    EXPECT_NE(std::string(e.what()).find("100000"), std::string::npos) << e.what();
  }
  // and with no GL context at all
  ASSERT_TRUE(OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0));
  try {
    RenderFigure(Diagonal(), 300, 200);
    ADD_FAILURE() << "rendered without a GL context";
  } catch (const FigureRenderError& e) {
    EXPECT_NE(std::string(e.what()).find("no current OpenGL context"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hst::ui
