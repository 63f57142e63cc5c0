// skilltrainer-cli record: demonstrations from a device through the 1 kHz servo loop and the
// recorder, one 1 kHz CSV per demo (t,x,y,z,vx,vy,vz,fx,fy,fz,buttons), and optionally the set
// as one demonstration file (demo,t,x,y,z) at a lower rate: how the bundled skills are made
// (scripts/record-example-skills).
//
// Who performs: the scripted expert (sim:expert:<gesture>) performs demo i on command; a scripted
// novice makes unguided attempts; a replay plays its file once; on a real Falcon the person holds
// the centre button while demonstrating. Every press-and-release of that button is one demo.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/cli/device_cli.h"
#include "core/csv_io.h"
#include "core/error.h"
#include "devices/replay_device.h"
#include "devices/simulated_falcon.h"

namespace hst::cli::device {

namespace {

// clang-format off
struct RecordOptions {
  DeviceOptions device;
  int demos = 5;                         // demonstrations to record
  std::string out;                       // folder of demo_NN.csv
  std::string set;                       // also write the demos as one set here (empty: no)
  double set_rate_Hz = 100.0;            // sampling rate of the set
  int decimals = -1;                     // digits in the set (-1: exact)
  double cap_N = 4.0;                    // user force cap during the recording
  double timeout_s = 120.0;              // longest wait for one demo (loop time)
  bool json = false;
};
// clang-format on

enum class Performer { kScripted, kReplay, kPerson };

Performer PerformerOf(const dev::HapticDevice& device, const std::string& spec) {
  if (dynamic_cast<const dev::ReplayDevice*>(&device)) return Performer::kReplay;
  if (const auto* sim = dynamic_cast<const dev::SimulatedFalcon*>(&device)) {
    const dev::Hand* hand = sim->hand();
    const std::string kind = hand ? hand->kind() : "";
    if (kind == "expert" || kind == "novice") return Performer::kScripted;
    throw core::InputError("device '" + spec + "': nobody performs on it by itself (" +
                           (hand ? "the mouse hand waits for the UI" : "no hand holds the grip") +
                           "); record from sim:expert:<gesture>, sim:novice:<profile>, replay:<file> or a real Falcon");
  }
  return Performer::kPerson;
}

struct RecordedDemo {
  std::string file;
  int samples = 0;
  double duration_s = 0.0;
};

void RunRecord(const RecordOptions& o) {
  const auto wall_start = std::chrono::steady_clock::now();
  if (!(o.set_rate_Hz > 0.0 && o.set_rate_Hz <= 1000.0)) UsageError("--set-rate", "must be in (0, 1000] Hz");
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec || !std::filesystem::is_directory(o.out)) {
    throw core::InputError(o.out + ": cannot create the output folder (" + ec.message() + ")");
  }
  std::unique_ptr<dev::HapticDevice> device = OpenDevice(o.device, o.demos);
  const Performer performer = PerformerOf(*device, o.device.spec);
  if (performer == Performer::kReplay && o.demos != 1) {
    throw core::InputError("device '" + o.device.spec + "': a replay performs once; use --demos 1");
  }
  const bool realtime = RunsInRealTime(*device, o.device);

  dev::RecorderOptions ro;
  ro.writer_thread = realtime;
  dev::Recorder recorder(ro);
  dev::ServoConfig config;
  config.safety.user_cap_N = o.cap_N;
  dev::ServoLoop loop(*device, config);
  loop.AttachRecorder(&recorder);
  recorder.ArmButton(o.out, 1);

  std::vector<RecordedDemo> recorded;
  std::vector<dev::ServoSnapshot> ticks;
  Progress progress("record");
  {
    LoopDriver driver(loop, &recorder, realtime);
    driver.Idle(0.1);  // the hand takes hold of the grip before anything starts
    for (int i = 0; i < o.demos; ++i) {
      if (performer == Performer::kScripted) {
        dev::OperatorCommand perform;
        perform.type = dev::OperatorCommandType::kPerform;
        perform.index = i;
        loop.Send(dev::ServoCommand::Operator(perform));
      } else if (performer == Performer::kPerson) {
        std::fprintf(stderr, "demo %d of %d: hold the centre button while you demonstrate, release it at the end\n",
                     i + 1, o.demos);
      }
      const double begin_s = driver.latest().t_s;
      while (recorder.counters().files_completed + recorder.counters().files_failed <= i) {
        driver.Advance(&ticks);
        const dev::ServoSnapshot& s = driver.latest();
        if (s.safety.fault != dev::ServoFault::kNone) {
          throw std::runtime_error("the servo loop stopped the force during demo " + std::to_string(i + 1) + ": " +
                                   dev::ServoFaultName(s.safety.fault) + " (" + s.safety.reason + ")");
        }
        if (s.t_s - begin_s > o.timeout_s) {
          throw std::runtime_error("demo " + std::to_string(i + 1) + " did not end within " + Fixed(o.timeout_s, 0) +
                                   " s (--timeout)");
        }
        if (!realtime && s.tick % 100 == 0) recorder.Pump();
        progress.Show("demo " + std::to_string(i + 1) + "/" + std::to_string(o.demos) + ", " + Fixed(s.t_s, 1) + " s");
      }
      const std::string error = recorder.TakeError();
      if (!error.empty()) throw std::runtime_error("recording demo " + std::to_string(i + 1) + ": " + error);
      recorded.push_back({recorder.last_file(), 0, 0.0});
      if (performer == Performer::kScripted) driver.Idle(0.3);  // the hand rests before the next demo
    }
    recorder.DisarmButton();
  }
  recorder.StopWriterThread();
  recorder.Pump();
  const dev::ServoSnapshot last = [&] {
    dev::ServoSnapshot s;
    loop.Latest(&s);
    return s;
  }();
  device->Close();

  // read every file back: that it is a valid recording is part of the job
  core::DemoSet set;
  set.input_name = "t";
  set.channels = {"x", "y", "z"};
  core::CsvReadOptions read;
  read.input_column = "t";
  read.channels = set.channels;
  const int stride = std::max(1, static_cast<int>(std::lround(1000.0 / o.set_rate_Hz)));
  for (RecordedDemo& d : recorded) {
    const core::DemoSet one = core::ReadDemoSet(d.file, read);
    const core::Demonstration& demo = one.demos.front();
    d.samples = demo.samples();
    d.duration_s = demo.input[demo.samples() - 1] - demo.input[0];
    const Eigen::Index n = (demo.samples() + stride - 1) / stride;
    core::Demonstration thinned{Eigen::VectorXd(n), Eigen::MatrixXd(n, 3)};
    for (Eigen::Index k = 0; k < n; ++k) {
      thinned.input[k] = demo.input[k * stride];
      thinned.values.row(k) = demo.values.row(k * stride);
    }
    set.demos.push_back(std::move(thinned));
  }
  if (!o.set.empty()) {
    core::CsvWriteOptions write;
    write.decimals = o.decimals;
    core::WriteDemoSetCsv(o.set, set, write);
  }
  const dev::RecorderCounters counters = recorder.counters();
  const bool fifo = loop.realtime_scheduling();
  const double wall_s = SecondsSince(wall_start);

  if (o.json) {
    Json demos = Json::array();
    for (const RecordedDemo& d : recorded) {
      demos.push_back({{"file", d.file}, {"samples", d.samples}, {"duration_s", d.duration_s}});
    }
    PrintJson({{"device", o.device.spec},
               {"device_name", loop.spec().name},
               {"demos", demos},
               {"set", o.set.empty() ? Json(nullptr) : Json(o.set)},
               {"set_rate_Hz", 1000.0 / stride},
               {"samples_written", counters.samples_written},
               {"samples_dropped", counters.samples_dropped},
               {"loop", LoopJson(last, realtime, fifo)},
               {"seconds", wall_s}});
    return;
  }
  std::printf("recorded %zu demos from %s (%s) in %s s\n", recorded.size(), o.device.spec.c_str(),
              loop.spec().name.c_str(), Fixed(wall_s, 2).c_str());
  for (const RecordedDemo& d : recorded) {
    std::printf("  %s  %d samples  %s s\n", d.file.c_str(), d.samples, Fixed(d.duration_s, 3).c_str());
  }
  if (!o.set.empty()) {
    std::printf("set: %s (%zu demos, demo,t,x,y,z at %s Hz)\n", o.set.c_str(), recorded.size(),
                Fixed(1000.0 / stride, 1).c_str());
  }
  if (counters.samples_dropped > 0) {
    std::printf("warning: %llu samples dropped (the writer fell behind)\n",
                static_cast<unsigned long long>(counters.samples_dropped));
  }
  std::printf("%s\n", LoopLine(last, realtime, fifo).c_str());
}

}  // namespace

void RegisterRecordCommand(CLI::App& app) {
  auto o = std::make_shared<RecordOptions>();
  CLI::App* r = app.add_subcommand(
      "record", "record demonstrations from a device through the 1 kHz servo loop (one CSV per demo, streamed to disk)");
  AddDeviceOptions(r, &o->device);
  r->add_option("--demos", o->demos, "demonstrations to record")->check(CLI::Range(1, 1000))->capture_default_str();
  r->add_option("--out", o->out, "folder for demo_01.csv, demo_02.csv, ... (t,x,y,z,vx,vy,vz,fx,fy,fz,buttons)")
      ->required();
  r->add_option("--set", o->set, "also write the demos as one demonstration set (demo,t,x,y,z)");
  r->add_option("--set-rate", o->set_rate_Hz, "sampling rate of --set, Hz (every k-th 1 kHz sample)")
      ->capture_default_str();
  r->add_option("--decimals", o->decimals, "digits after the point in --set (default: exact)")->check(CLI::Range(0, 17));
  r->add_option("--cap", o->cap_N, "force cap during the recording, N (walls only; clamped to the device)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  r->add_option("--timeout", o->timeout_s, "longest wait for one demo, s")->check(CLI::Range(1.0, 86400.0))->capture_default_str();
  r->add_flag("--json", o->json, "print one JSON object");
  r->callback([o] { RunRecord(*o); });
}

}  // namespace hst::cli::device
