// Hostile files and names in a workspace: names that are paths, control characters or not UTF-8;
// symbolic links that lead out of the workspace; files far too large; JSON nested 100000 deep or
// with huge arrays; CSV lines with hundreds of thousands of fields. Each is refused with an
// InputError (or a problem of the listing) naming the file, and a sentinel folder outside the
// workspace, which the links point at, is never read into a result, written, or changed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/confined_path.h"
#include "core/csv_io.h"
#include "core/error.h"
#include "core/gesture.h"
#include "core/hmm_io.h"
#include "core/model_io.h"
#include "core/skill_lookup.h"
#include "core/trainee_history.h"
#include "core/trainee_store.h"
#include "core/workspace.h"
#include "tests/support/sentinel_folder.h"

namespace hst::core {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDemoCsv = "t,x,y,z\n0,0,0,0\n0.5,0.01,0.02,0.03\n1,0.02,0.04,0.06\n";

class HostileFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string tag = std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    root_ = fs::temp_directory_path() / ("hst_hostile_ws_" + tag);
    fs::remove_all(root_);
    fs::create_directories(root_ / "skills");
    fs::create_directories(root_ / "trainees");
    outside_ = std::make_unique<test::SentinelFolder>(fs::temp_directory_path() / ("hst_hostile_outside_" + tag));
  }
  void TearDown() override {
    // the one promise every test here checks: nothing outside the workspace changed
    EXPECT_EQ(outside_->Changes(), "") << "the sentinel folder outside the workspace was touched";
    outside_.reset();
    fs::remove_all(root_);
  }

  std::string Root() const { return root_.string(); }
  std::string At(const std::string& relative) const { return (root_ / relative).string(); }
  static void Write(const std::string& path, const std::string& text) {
    fs::create_directories(fs::path(path).parent_path());
    std::ofstream(path, std::ios::binary) << text;
  }
  static void Link(const std::string& target, const std::string& link) {
    fs::create_directories(fs::path(link).parent_path());
    fs::create_symlink(target, link);
  }
  // a sparse file of `bytes` (instant, takes no disk): only its size says it is huge
  static void Sparse(const std::string& path, off_t bytes) {
    fs::create_directories(fs::path(path).parent_path());
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, bytes), 0);
    ::close(fd);
  }
  // a skill with one good demo
  void GoodSkill(const std::string& name) const { Write(At("skills/" + name + "/demos/demo_01.csv"), kDemoCsv); }

  static SkillModel TinyModel() {
    SkillModel m;
    m.features = {"t", "x", "y", "z"};
    m.gmm.weights = Eigen::VectorXd::Constant(2, 0.5);
    m.gmm.means = Eigen::MatrixXd::Zero(2, 4);
    m.gmm.means(1, 0) = 1.0;
    m.gmm.covariances = {Eigen::MatrixXd::Identity(4, 4) * 0.01, Eigen::MatrixXd::Identity(4, 4) * 0.02};
    return m;
  }
  static SessionPlan Plan(const std::string& skill) {
    SessionPlan p;
    p.skill = skill;
    p.trials = 2;
    return p;
  }

  fs::path root_;
  std::unique_ptr<test::SentinelFolder> outside_;
};

// the message of the InputError `action` throws (a failure when it throws none or another kind)
std::string Rejection(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "accepted";
  return {};
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

bool Printable(const std::string& text) {
  for (const char c : text)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) return false;
  return true;
}

//---------------- names ----------------

const std::vector<std::string>& HostileNames() {
  static const std::vector<std::string> names = {
      "", ".", "..", "../x", "../../etc/passwd", "a/b", "a\\b", "/etc", "/tmp/outside", std::string(65, 'a'),
      std::string(4096, 'x'), "caf\xc3\xa9",  // UTF-8, but not ASCII
      "\xff\xfe", "bad\x80name",              // not UTF-8
      "a\nb", "tab\there", "esc\x1b[31m", std::string("nul\0byte", 8), "del\x7f",
      "CON", "nul", "Com1", "LPT9.txt", "aux.json", " lead", "trail ", "trail.", "-dash", ".hidden", "a*b", "a:b"};
  return names;
}

TEST_F(HostileFilesTest, HostileNamesAreRefusedEverywhereWithAPrintableMessage) {
  Workspace ws(Root());
  TraineeStore store(Root());
  // one more, whose escape would be seen next to the workspace
  const std::string escape = "hst-escaped-" + std::to_string(::getpid());
  std::vector<std::string> names = HostileNames();
  names.push_back("../" + escape);
  names.push_back("../../" + escape);
  for (const std::string& name : names) {
    SCOPED_TRACE("name of " + std::to_string(name.size()) + " bytes");
    EXPECT_TRUE(NameProblem(name).has_value());
    const std::string skill = Rejection([&] { ws.CreateSkill(name); });
    EXPECT_TRUE(Contains(skill, "skill name")) << skill;
    EXPECT_TRUE(Printable(skill)) << "control or non-ASCII bytes are shown escaped";
    EXPECT_LT(skill.size(), 300u) << "a long name is shown shortened";
    EXPECT_TRUE(Contains(Rejection([&] { ws.CreateTrainee(name); }), "trainee name"));
    EXPECT_TRUE(Contains(Rejection([&] { store.CreateTrainee(name); }), "trainee name"));
    EXPECT_TRUE(Contains(Rejection([&] { store.LoadTrainee(name); }), "trainee name"));
    EXPECT_TRUE(Contains(Rejection([&] { ws.LoadSkill(name); }), "skill name"));
    EXPECT_TRUE(Contains(Rejection([&] { ws.SaveModel(name, TinyModel()); }), "skill name"));
    EXPECT_TRUE(Contains(Rejection([&] { LocateSkill(Root(), name); }), "skill name"));
    EXPECT_TRUE(Contains(Rejection([&] { store.CreateSession("ann", Plan(name), TinyModel()); }), "skill name"));
  }
  // nothing was created for any of them: the workspace holds what SetUp made and ann's profile
  // (CreateSession validates the skill before it creates the trainee)
  std::vector<std::string> entries;
  for (const auto& e : fs::recursive_directory_iterator(root_)) entries.push_back(fs::relative(e.path(), root_).string());
  std::sort(entries.begin(), entries.end());
  EXPECT_EQ(entries, (std::vector<std::string>{"skills", "trainees"}));
  EXPECT_FALSE(fs::exists(root_.parent_path() / escape));
  EXPECT_FALSE(fs::exists(root_ / "skills" / ".." / escape));
}

TEST_F(HostileFilesTest, ReservedAndNonAsciiNamesSayWhy) {
  EXPECT_TRUE(Contains(*NameProblem("CON"), "reserved device name"));
  EXPECT_TRUE(Contains(*NameProblem("lpt3.csv"), "reserved device name"));
  EXPECT_TRUE(Contains(*NameProblem("caf\xc3\xa9"), "ASCII"));
  EXPECT_TRUE(Contains(*NameProblem("a\tb"), "control characters"));
  EXPECT_TRUE(Contains(*NameProblem("../x"), "not a path"));
  // near misses are ordinary names
  for (const char* good : {"console", "COM10", "LPT0", "auxiliary", "con-artist", "nul 2"})
    EXPECT_FALSE(NameProblem(good)) << good;
}

TEST_F(HostileFilesTest, DemoFilesWithHostileNamesAreReportedNotRead) {
  GoodSkill("s");
  Write(At("skills/s/demos/d\xff\x01mo.csv"), kDemoCsv);
  Write(At("skills/s/demos/CON.csv"), kDemoCsv);
  Write(At("skills/s/demos/.editor-backup.csv"), kDemoCsv);  // hidden: neither a demo nor a problem
  const SkillContents c = Workspace(Root()).LoadSkill("s");
  EXPECT_EQ(c.demos.demo_count(), 1);
  ASSERT_EQ(c.problems.size(), 2u);
  for (const std::string& p : c.problems) {
    EXPECT_TRUE(Contains(p, "not a valid demo name")) << p;
    EXPECT_TRUE(Printable(p)) << p;
  }
  EXPECT_TRUE(Contains(c.problems[0] + c.problems[1], "d\\xff\\x01mo.csv"));
}

TEST_F(HostileFilesTest, TextThatIsNotUtf8IsRefusedBeforeAnythingIsStored) {
  TraineeStore store(Root());
  EXPECT_TRUE(Contains(Rejection([&] { store.CreateTrainee("ann", "notes \xff\xfe"); }), "not valid UTF-8"));
  EXPECT_FALSE(fs::exists(At("trainees/ann")));
  store.CreateTrainee("ann");
  SessionPlan plan = Plan("s");
  plan.device = "sim:\xc3(";
  EXPECT_TRUE(Contains(Rejection([&] { store.CreateSession("ann", plan, TinyModel()); }), "not valid UTF-8"));
  EXPECT_TRUE(fs::is_empty(At("trainees/ann/sessions"))) << "no half-made session folder";
}

//---------------- symbolic links ----------------

TEST_F(HostileFilesTest, ASkillFolderLinkedOutsideIsNeitherReadNorWritten) {
  Link(outside_->path().string(), At("skills/evil"));
  Workspace ws(Root());
  const std::string load = Rejection([&] { ws.LoadSkill("evil"); });
  EXPECT_TRUE(Contains(load, "outside the workspace")) << load;
  EXPECT_TRUE(Contains(load, At("skills/evil"))) << load;
  EXPECT_TRUE(Contains(Rejection([&] { ws.SaveModel("evil", TinyModel()); }), "outside the workspace"));
  EXPECT_TRUE(Contains(Rejection([&] { ws.SaveNotes("evil", "x"); }), "outside the workspace"));
  EXPECT_TRUE(Contains(Rejection([&] { ws.NextDemoPath("evil"); }), "outside the workspace"));
  EXPECT_TRUE(Contains(Rejection([&] { ws.DiscardDemo("evil", "demo_01"); }), "outside the workspace"));
  EXPECT_TRUE(Contains(Rejection([&] { ws.RenameDemo("evil", "demo_01", "d2"); }), "outside the workspace"));
  EXPECT_TRUE(Contains(Rejection([&] { LocateSkill(Root(), "evil"); }), "outside the workspace"));
  // a trainee session cannot be scored against it either
  EXPECT_TRUE(Contains(Rejection([&] { LocateSkill(Root(), "evil", std::string(HST_ASSETS_DIR) + "/skills"); }),
                       "outside the workspace"));
}

TEST_F(HostileFilesTest, ADemoLinkedOutsideIsSkippedAndTheRestLoads) {
  GoodSkill("s");
  Link(*outside_ / "demos/demo_01.csv", At("skills/s/demos/demo_02.csv"));
  Workspace ws(Root());
  const SkillContents c = ws.LoadSkill("s");
  EXPECT_EQ(c.demos.demo_count(), 1);
  ASSERT_EQ(c.problems.size(), 1u);
  EXPECT_TRUE(Contains(c.problems[0], "demo_02.csv") && Contains(c.problems[0], "outside the workspace")) << c.problems[0];
  // moving or renaming it is refused too (the link itself stays where it is)
  EXPECT_TRUE(Contains(Rejection([&] { ws.DiscardDemo("s", "demo_02"); }), "outside the workspace"));
  EXPECT_TRUE(Contains(Rejection([&] { ws.RenameDemo("s", "demo_02", "mine"); }), "outside the workspace"));
  EXPECT_TRUE(fs::is_symlink(At("skills/s/demos/demo_02.csv")));
}

TEST_F(HostileFilesTest, AModelLinkedToEtcPasswdIsNotReadAndNotOverwritten) {
  GoodSkill("s");
  Link("/etc/passwd", At("skills/s/model.json"));
  GoodSkill("t");
  Link(*outside_ / "model.json", At("skills/t/model.json"));
  Workspace ws(Root());
  const SkillContents c = ws.LoadSkill("s");
  EXPECT_FALSE(c.model.has_value());
  ASSERT_EQ(c.problems.size(), 1u);
  EXPECT_TRUE(Contains(c.problems[0], "model not loaded") && Contains(c.problems[0], "outside the workspace") &&
              Contains(c.problems[0], "/etc/passwd"))
      << c.problems[0];
  // saving would replace the link, not write through it; it is refused all the same, so the user
  // sees why instead of the link silently turning into a file
  EXPECT_TRUE(Contains(Rejection([&] { ws.SaveModel("t", TinyModel()); }), "outside the workspace"));
  EXPECT_TRUE(fs::is_symlink(At("skills/t/model.json")));
}

TEST_F(HostileFilesTest, ADanglingLinkCannotCreateAFileOutside) {
  GoodSkill("s");
  const std::string target = *outside_ / "created-by-the-app.json";
  Link(target, At("skills/s/model.json"));
  Link(*outside_ / "new-folder", At("skills/s/trash"));
  Workspace ws(Root());
  EXPECT_TRUE(Contains(Rejection([&] { ws.SaveModel("s", TinyModel()); }), "outside the workspace"));
  EXPECT_TRUE(Contains(Rejection([&] { ws.DiscardDemo("s", "demo_01"); }), "outside the workspace"));
  EXPECT_TRUE(fs::exists(At("skills/s/demos/demo_01.csv"))) << "the demo stays where it was";
  EXPECT_FALSE(fs::exists(target));
}

TEST_F(HostileFilesTest, ATraineesSessionsLinkedOutsideAreRefused) {
  TraineeStore store(Root());
  store.CreateTrainee("ann");
  fs::remove_all(At("trainees/ann/sessions"));
  Link(outside_->path().string(), At("trainees/ann/sessions"));
  const std::string create = Rejection([&] { store.CreateSession("ann", Plan("s"), TinyModel()); });
  EXPECT_TRUE(Contains(create, "outside the workspace") && Contains(create, At("trainees/ann/sessions"))) << create;
  EXPECT_TRUE(Contains(Rejection([&] { store.ListSessions("ann"); }), "outside the workspace"));
  EXPECT_TRUE(Contains(Rejection([&] { LoadTraineeHistory(store, "ann"); }), "outside the workspace"));
  EXPECT_TRUE(Contains(Rejection([&] { store.LoadSession("ann", "demos"); }), "outside the workspace"));
}

TEST_F(HostileFilesTest, ATraineeFolderOrTrialLinkedOutsideIsReportedAndSkipped) {
  TraineeStore store(Root());
  // a trainee folder that is a link out of the workspace
  Link(outside_->path().string(), At("trainees/mallory"));
  std::vector<std::string> problems;
  EXPECT_TRUE(store.TraineeNames(&problems).empty());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_TRUE(Contains(problems[0], "outside the workspace")) << problems[0];
  EXPECT_TRUE(Contains(Rejection([&] { store.EnsureTrainee("mallory"); }), "outside the workspace"));

  // a trial record inside a real session that is a link to a file outside
  const SessionRecord s = store.CreateSession("ann", Plan("s"), TinyModel());
  Link(*outside_ / "secret.txt", store.SessionDir("ann", s.id) + "/trial_001.json");
  const SessionRecord loaded = store.LoadSession("ann", s.id);
  EXPECT_TRUE(loaded.trials.empty());
  ASSERT_EQ(loaded.problems.size(), 1u);
  EXPECT_TRUE(Contains(loaded.problems[0], "trial_001.json") && Contains(loaded.problems[0], "outside the workspace"))
      << loaded.problems[0];
  // and appending that trial does not write through the link
  Demonstration d;
  d.input = Eigen::VectorXd::LinSpaced(3, 0.0, 1.0);
  d.values = Eigen::MatrixXd::Zero(3, 3);
  TrialRecord t;
  t.index = 0;
  EXPECT_TRUE(Contains(Rejection([&] { store.AppendTrial("ann", s.id, t, d); }), "outside the workspace"));
}

TEST_F(HostileFilesTest, LinksThatStayInsideTheWorkspaceAreFollowed) {
  GoodSkill("real");
  Link("real", At("skills/alias"));  // relative, inside skills/
  Write(At("shared/demo.csv"), kDemoCsv);
  Link("../../../shared/demo.csv", At("skills/real/demos/demo_02.csv"));
  Workspace ws(Root());
  const SkillContents c = ws.LoadSkill("alias");
  EXPECT_EQ(c.demos.demo_count(), 2);
  EXPECT_TRUE(c.problems.empty()) << c.problems[0];
  ws.SaveModel("alias", TinyModel());
  EXPECT_TRUE(fs::exists(At("skills/real/model.json")));
  // and a workspace that is itself reached through a link works as usual
  const fs::path via = fs::temp_directory_path() / ("hst_hostile_via_" + std::to_string(::getpid()));
  fs::remove(via);
  fs::create_symlink(root_, via);
  EXPECT_EQ(Workspace(via.string()).LoadSkill("real").demos.demo_count(), 2);
  EXPECT_TRUE(LeadsInside(via.string(), via.string() + "/skills/alias/model.json"));
  EXPECT_FALSE(LeadsInside(Root(), Root() + "2"));  // a sibling whose name starts the same
  fs::remove(via);
}

TEST_F(HostileFilesTest, ALinkLoopIsAnErrorNotAHang) {
  Link("loop-b", At("skills/loop-a"));
  Link("loop-a", At("skills/loop-b"));
  const std::string e = Rejection([&] { Workspace(Root()).LoadSkill("loop-a"); });
  EXPECT_TRUE(Contains(e, "symbolic links")) << e;
}

TEST_F(HostileFilesTest, InitialiseDoesNotCopyIntoALinkedSkillsFolder) {
  fs::remove_all(root_);
  Link(outside_->path().string(), At("skills"));
  const WorkspaceInit init = Workspace(Root()).Initialise(HST_ASSETS_DIR);
  EXPECT_TRUE(init.copied_skills.empty());
  ASSERT_FALSE(init.problems.empty());
  EXPECT_TRUE(Contains(init.problems[0], "outside the workspace")) << init.problems[0];
}

//---------------- sizes ----------------

TEST_F(HostileFilesTest, HugeFilesAreRefusedBySizeBeforeReading) {
  // sparse: the size is checked with fstat, so none of these is read (or even allocated on disk)
  struct Case {
    std::string file;
    off_t bytes;
    std::function<void(const std::string&)> load;
  };
  const std::vector<Case> cases = {
      {"model.json", 33 << 20, [](const std::string& p) { LoadSkillModel(p); }},
      {"hmm.json", 33 << 20, [](const std::string& p) { LoadHmmSkillModel(p); }},
      {"demos.csv", off_t{300} << 20, [](const std::string& p) { ReadDemoSet(p); }},
      {"gesture.json", 2 << 20, [](const std::string& p) { LoadGesture(p); }},
  };
  for (const Case& c : cases) {
    const std::string path = At(c.file);
    Sparse(path, c.bytes);
    const std::string e = Rejection([&] { c.load(path); });
    EXPECT_TRUE(Contains(e, path) && Contains(e, "larger than the limit")) << e;
  }
  // in the workspace and the trainee store: reported per file
  GoodSkill("s");
  Sparse(At("skills/s/model.json"), 33 << 20);
  Sparse(At("skills/s/notes.txt"), 2 << 20);
  Sparse(At("skills/s/demos/demo_02.csv"), off_t{300} << 20);
  const SkillContents skill = Workspace(Root()).LoadSkill("s");
  EXPECT_EQ(skill.demos.demo_count(), 1);
  ASSERT_EQ(skill.problems.size(), 3u);
  for (const std::string& p : skill.problems) EXPECT_TRUE(Contains(p, "larger than the limit")) << p;

  TraineeStore store(Root());
  const SessionRecord s = store.CreateSession("ann", Plan("s"), TinyModel());
  Sparse(store.SessionDir("ann", s.id) + "/trial_001.json", 2 << 20);
  EXPECT_TRUE(Contains(store.LoadSession("ann", s.id).problems.at(0), "larger than the limit"));
  Sparse(store.SessionDir("ann", s.id) + "/session.json", 2 << 20);
  EXPECT_TRUE(Contains(Rejection([&] { store.LoadSession("ann", s.id); }), "session.json"));
  Sparse(At("trainees/ann/profile.json"), 2 << 20);
  EXPECT_TRUE(Contains(Rejection([&] { store.LoadTrainee("ann"); }), "profile.json: file is larger than the limit"));
}

TEST_F(HostileFilesTest, AnEndlessDeviceIsReadOnlyUpToTheLimit) {
  // /dev/zero has no size to check: the read stops at the limit instead of filling memory
  ModelLimits limits;
  limits.max_file_bytes = 1 << 20;
  const std::string e = Rejection([&] { LoadSkillModel("/dev/zero", limits); });
  EXPECT_TRUE(Contains(e, "/dev/zero") && Contains(e, "larger than the limit")) << e;
}

//---------------- JSON shape ----------------

TEST_F(HostileFilesTest, DeeplyNestedJsonIsRefusedWithTheLine) {
  const std::string arrays = "\n" + std::string(100000, '[');
  std::string objects = "\n\n";
  for (int i = 0; i < 100000; ++i) objects += "{\"a\":";
  for (const std::string& text : {arrays, objects}) {
    const std::vector<std::function<void()>> parsers = {
        [&] { ParseSkillModel(text, "model.json"); },
        [&] { ParseHmmSkillModel(text, "model.json"); },
        [&] { ParseGesture(text, "model.json"); },
        [&] { ParseTraineeProfile(text, "model.json", "ann"); },
        [&] { ParseSessionRecord(text, "model.json", "ann", "0001-s-training-eyes-open"); },
        [&] { ParseTrialRecord(text, "model.json"); },
    };
    for (const auto& parse : parsers) {
      const std::string e = Rejection(parse);
      EXPECT_TRUE(Contains(e, "nested deeper than 64 levels")) << e;
      EXPECT_TRUE(Contains(e, "model.json:" + std::to_string(text[1] == '\n' ? 3 : 2))) << "the line it happens on: " << e;
    }
  }
  // through the store: the file is named
  TraineeStore store(Root());
  store.CreateTrainee("ann");
  Write(At("trainees/ann/profile.json"), arrays);
  EXPECT_TRUE(Contains(Rejection([&] { store.LoadTrainee("ann"); }), At("trainees/ann/profile.json") + ":2"));
}

TEST_F(HostileFilesTest, EnormousJsonArraysAreRefusedByTheirLimits) {
  // a million weights for a two-component model, and a hundred thousand features
  std::string weights = "[";
  for (int i = 0; i < 1000000; ++i) weights += i ? ",0" : "0";
  weights += "]";
  const std::string many_weights = R"({"features":["t","x"],"weights":)" + weights +
                                   R"(,"means":[[0,0],[1,1]],"covariances":[[[1,0],[0,1]],[[1,0],[0,1]]]})";
  std::string e = Rejection([&] { ParseSkillModel(many_weights, "big.json"); });
  EXPECT_TRUE(Contains(e, "big.json") && Contains(e, "weights")) << e.substr(0, 200);
  std::string features = "[";
  for (int i = 0; i < 100000; ++i) features += (i ? ",\"f" : "\"f") + std::to_string(i) + "\"";
  features += "]";
  e = Rejection([&] { ParseSkillModel(R"({"features":)" + features + R"(,"weights":[1],"means":[[0]],"covariances":[[[1]]]})", "big.json"); });
  EXPECT_TRUE(Contains(e, "big.json: features: 100000 features exceed the limit")) << e.substr(0, 200);
  // a trial record with a huge array where a number belongs
  e = Rejection([&] { ParseTrialRecord(R"({"schema_version":1,"kind":"trainee-trial","index":)" + weights + "}", "trial_001.json"); });
  EXPECT_TRUE(Contains(e, "trial_001.json: index: expected a number")) << e.substr(0, 200);
}

//---------------- CSV shape ----------------

TEST_F(HostileFilesTest, CsvWithMillionsOfColumnsFailsFastNamingTheLine) {
  // three million fields in the header: longer than any CSV line may be
  std::string wide;
  wide.reserve(6 << 20);
  for (int i = 0; i < 3000000; ++i) wide += "a,";
  wide += "a\n0,1\n";
  std::string e = Rejection([&] { ParseDemoSetCsv(wide, "wide.csv"); });
  EXPECT_TRUE(Contains(e, "wide.csv:1") && Contains(e, "longer than")) << e;
  // half a million empty fields fit in a line: the field count limit stops them, on line 3
  const std::string commas = "t,x\n0,1\n" + std::string(500000, ',') + "\n";
  e = Rejection([&] { ParseDemoSetCsv(commas, "commas.csv"); });
  EXPECT_TRUE(Contains(e, "commas.csv:3:10001") && Contains(e, "more than 10000 fields")) << e;
  // and through the workspace, as a skipped demo
  GoodSkill("s");
  Write(At("skills/s/demos/demo_02.csv"), wide);
  const SkillContents c = Workspace(Root()).LoadSkill("s");
  EXPECT_EQ(c.demos.demo_count(), 1);
  ASSERT_EQ(c.problems.size(), 1u);
  EXPECT_TRUE(Contains(c.problems[0], "demo_02.csv:1")) << c.problems[0];
}

}  // namespace
}  // namespace hst::core
