// Time per full UI frame off-screen at 1280x800 (OSMesa llvmpipe): panels, the 3-D scene's FBO
// passes, ImGui's OpenGL2 rendering and glFinish. Target: <= 100 ms per frame.
//   ui_frame_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>
#include <imgui.h>

#include <ctime>
#include <memory>
#include <string>

#include "app/ui_host.h"
#include "app/ui_screens.h"

namespace {

std::unique_ptr<hst::app::UiHost> Host(const std::string& screen) {
  hst::app::HostOptions options;
  options.platform.width = 1280;
  options.platform.height = 800;
  options.scale = 1.0f;
  options.initial = *hst::app::InitialStateFor(screen);
  auto host = std::make_unique<hst::app::UiHost>();
  std::string error;
  if (!host->Open(options, &error)) return nullptr;
  host->Settle();
  return host;
}

// CPU time of the whole process, llvmpipe's rasteriser threads included: on a shared machine this
// is steadier than the wall time
double ProcessCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

int Vertices() {
  const ImDrawData* d = ImGui::GetDrawData();
  return d ? d->TotalVtxCount : 0;
}

void Frame(benchmark::State& state, const std::string& screen, bool readback) {
  auto host = Host(screen);
  if (!host) {
    state.SkipWithError("no OSMesa context");
    return;
  }
  const hst::ui::FrameInput idle;
  hst::app::Image image;
  const double cpu0 = ProcessCpuMs();
  for (auto _ : state) host->Frame(&idle, 1.0 / 60.0, readback ? &image : nullptr);
  state.counters["process_cpu_ms"] = (ProcessCpuMs() - cpu0) / static_cast<double>(state.iterations());
  state.counters["vertices"] = Vertices();
}

void BM_UiFrame_GalleryPlots(benchmark::State& s) { Frame(s, "gallery", false); }
void BM_UiFrame_GalleryScene(benchmark::State& s) { Frame(s, "gallery-scene", false); }
void BM_UiFrame_GalleryScene_Readback(benchmark::State& s) { Frame(s, "gallery-scene", true); }
void BM_UiFrame_PendingScreen(benchmark::State& s) { Frame(s, "teacher", false); }

// llvmpipe rasterises on its own threads: wall time is what the user waits for
BENCHMARK(BM_UiFrame_GalleryPlots)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_UiFrame_GalleryScene)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_UiFrame_GalleryScene_Readback)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_UiFrame_PendingScreen)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
