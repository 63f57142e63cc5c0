// Time per full UI frame off-screen at 1280x800 (OSMesa llvmpipe): panels, the 3-D scene's FBO
// passes, ImGui's OpenGL2 rendering and glFinish. Target: <= 100 ms per frame. The teacher case
// also runs the servo loop in real time on its own thread (as the window app does) and reports
// its period error while the UI renders. Target: p99 <= 100 us.
//   ui_frame_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>
#include <imgui.h>

#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "app/ui_host.h"
#include "app/ui_screens.h"

namespace {

std::unique_ptr<hst::app::UiHost> Host(const std::string& screen,
                                       const std::function<void(hst::ui::AppState*)>& setup = {}) {
  hst::app::HostOptions options;
  options.platform.width = 1280;
  options.platform.height = 800;
  options.scale = 1.0f;
  options.initial = *hst::app::InitialStateFor(screen);
  if (setup) setup(&options.initial);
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

void Frame(benchmark::State& state, const std::string& screen, bool readback,
           const std::function<void(hst::ui::AppState*)>& setup = {}) {
  auto host = Host(screen, setup);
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
  const hst::ui::DeviceView& d = host->app().state().device;
  if (d.connected) {
    state.counters["servo_rate_Hz"] = d.rate_Hz;
    state.counters["servo_p99_us"] = d.period_error_p99_s * 1e6;
    state.counters["servo_max_us"] = d.period_error_max_s * 1e6;
  }
}

// teacher mode on a bundled skill with its demonstrations, the simulated Falcon held by the mouse
// hand and the servo loop on its own real-time thread
void BM_UiFrame_TeacherWithServoLoop(benchmark::State& s) {
  const std::filesystem::path ws =
      std::filesystem::temp_directory_path() / ("hst_ui_frame_bench_" + std::to_string(::getpid()));
  std::filesystem::remove_all(ws);
  Frame(s, "teacher", false, [&](hst::ui::AppState* a) {
    a->workspace_dir = ws.string();
    a->assets_dir = HST_ASSETS_DIR;
    a->start_device = "sim:mouse";
    a->realtime_devices = true;
  });
  std::filesystem::remove_all(ws);
}

void BM_UiFrame_GalleryPlots(benchmark::State& s) { Frame(s, "gallery", false); }
void BM_UiFrame_GalleryScene(benchmark::State& s) { Frame(s, "gallery-scene", false); }
void BM_UiFrame_GalleryScene_Readback(benchmark::State& s) { Frame(s, "gallery-scene", true); }
void BM_UiFrame_PendingScreen(benchmark::State& s) { Frame(s, "trainee", false); }

// llvmpipe rasterises on its own threads: wall time is what the user waits for
BENCHMARK(BM_UiFrame_GalleryPlots)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_UiFrame_GalleryScene)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_UiFrame_GalleryScene_Readback)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_UiFrame_PendingScreen)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_UiFrame_TeacherWithServoLoop)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
