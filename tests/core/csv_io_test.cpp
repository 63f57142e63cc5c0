#include "core/csv_io.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/error.h"

namespace hst::core {
namespace {

namespace fs = std::filesystem;

// a fresh folder under the system temp folder, removed at the end of the test
class TempFolder {
 public:
  TempFolder() {
    path_ = fs::temp_directory_path() /
            ("hst_csv_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempFolder() { fs::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// read options with one change, e.g. With([](CsvReadOptions& o) { o.min_samples = 4; })
template <typename Change>
CsvReadOptions With(Change change) {
  CsvReadOptions o;
  change(o);
  return o;
}

DemoSet TwoDemos() {
  DemoSet set;
  set.input_name = "t";
  set.channels = {"x", "y"};
  Demonstration a;
  a.input = Eigen::Vector3d(0.0, 0.1, 0.2);
  a.values = (Eigen::MatrixXd(3, 2) << 0.1, -1.0 / 3.0, 1e-300, 2.0, 12345.678901234567, -0.0).finished();
  Demonstration b;
  b.input = Eigen::Vector2d(1.5, 1.75);
  b.values = (Eigen::MatrixXd(2, 2) << std::nextafter(1.0, 2.0), 3.0, 4.0, -5.5e-7).finished();
  set.demos = {a, b};
  return set;
}

void ExpectBitIdentical(const DemoSet& a, const DemoSet& b) {
  ASSERT_EQ(a.input_name, b.input_name);
  ASSERT_EQ(a.channels, b.channels);
  ASSERT_EQ(a.demo_count(), b.demo_count());
  for (int m = 0; m < a.demo_count(); ++m) {
    ASSERT_EQ(a.demos[m].samples(), b.demos[m].samples());
    for (int i = 0; i < a.demos[m].samples(); ++i) {
      EXPECT_EQ(a.demos[m].input(i), b.demos[m].input(i));
      for (int c = 0; c < a.channel_count(); ++c) EXPECT_EQ(a.demos[m].values(i, c), b.demos[m].values(i, c)) << m << " " << i;
    }
  }
}

//---------------- round trips ----------------

TEST(CsvIo, OneFileRoundTripIsBitIdentical) {
  TempFolder dir;
  const DemoSet set = TwoDemos();
  WriteDemoSetCsv(dir.File("demos.csv"), set);
  std::vector<DemoSource> sources;
  const DemoSet back = ReadDemoSet(dir.File("demos.csv"), {}, &sources);
  ExpectBitIdentical(set, back);
  ASSERT_EQ(sources.size(), 2u);
  EXPECT_EQ(sources[1].label, "demos/2");
  EXPECT_EQ(sources[1].first_line, 5);
}

TEST(CsvIo, FolderRoundTripIsBitIdenticalAndSortedByName) {
  TempFolder dir;
  const DemoSet set = TwoDemos();
  WriteDemoSetFolder(dir.File("demos"), set);
  EXPECT_TRUE(fs::exists(dir.File("demos/demo_01.csv")));
  EXPECT_TRUE(fs::exists(dir.File("demos/demo_02.csv")));
  // junk that the reader must ignore: hidden files and other extensions
  WriteText(dir.File("demos/.demo_00.csv.tmp"), "garbage");
  WriteText(dir.File("demos/notes.txt"), "garbage");
  std::vector<DemoSource> sources;
  ExpectBitIdentical(set, ReadDemoSet(dir.File("demos"), {}, &sources));
  EXPECT_EQ(sources[0].label, "demo_01");
}

TEST(CsvIo, FixedDecimalsRoundToThatManyDigits) {
  const std::string text = FormatDemoSetCsv(TwoDemos(), {.decimals = 3, .demo_column = false});
  EXPECT_EQ(text.substr(0, text.find('\n', text.find('\n') + 1)), "t,x,y\n0.000,0.100,-0.333");
  EXPECT_EQ(FormatNumber(-0.0001, 3), "0.000");  // no negative zero
  EXPECT_EQ(FormatNumber(0.1), "0.1");
}

TEST(CsvIo, ChoosesInputAndChannelsByName) {
  const std::string text = "demo,x,t,note,y\n1,10,0,hello,20\n1,11,1,world,21\n";
  const DemoSet set = ParseDemoSetCsv(text, "mem.csv", With([](CsvReadOptions& o) {
    o.input_column = "t";
    o.channels = {"y", "t", "x"};
  }));
  EXPECT_EQ(set.input_name, "t");
  EXPECT_EQ(set.channels, (std::vector<std::string>{"y", "x"}));  // the input in the list is skipped
  EXPECT_EQ(set.demos[0].input(1), 1.0);
  EXPECT_EQ(set.demos[0].values(1, 0), 21.0);
  EXPECT_EQ(set.demos[0].values(1, 1), 11.0);
}

TEST(CsvIo, DefaultInputIsTheFirstColumnThatIsNotTheDemoId) {
  const DemoSet set = ParseDemoSetCsv("Demo_ID,step,a\nx,1,5\nx,2,6\ny,1,7\ny,3,8\n", "mem.csv");
  EXPECT_EQ(set.input_name, "step");
  EXPECT_EQ(set.channels, (std::vector<std::string>{"a"}));
  ASSERT_EQ(set.demo_count(), 2);
  EXPECT_EQ(set.demos[1].input(1), 3.0);
}

TEST(CsvIo, ToleratesBomCrlfQuotesCommentsBlanksAndSpaces) {
  const std::string text =
      "\xEF\xBB\xBF# recorded on a Falcon\r\n\r\n \"t\" , \"x\"\"1\" ,y\r\n# a comment\r\n0, 1.5 ,\"2\"\r\n\r\n+1,-2e-3,  3\t\r\n";
  const DemoSet set = ParseDemoSetCsv(text, "mem.csv");
  EXPECT_EQ(set.channels, (std::vector<std::string>{"x\"1", "y"}));
  ASSERT_EQ(set.demo_count(), 1);
  ASSERT_EQ(set.demos[0].samples(), 2);
  EXPECT_EQ(set.demos[0].values(0, 1), 2.0);
  EXPECT_EQ(set.demos[0].values(1, 0), -2e-3);
  EXPECT_EQ(set.demos[0].input(1), 1.0);
}

//---------------- every bad input names file, line and column ----------------

struct BadCase {
  const char* name;
  std::string text;
  CsvReadOptions options;
  long line;
  long column;
  const char* message;  // a part of the message
};

class CsvBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(CsvBadInput, NamesFileLineColumnAndCause) {
  const BadCase& c = GetParam();
  try {
    ParseDemoSetCsv(c.text, "bad.csv", c.options);
    FAIL() << "no error for " << c.name;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.csv");
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.column(), c.column) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    const std::string prefix = "bad.csv" + (c.line ? ":" + std::to_string(c.line) : std::string()) +
                               (c.line && c.column ? ":" + std::to_string(c.column) : std::string()) + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  }
}

std::string Huge() { return "t,x\n0," + std::string(2000, '1') + "\n"; }

INSTANTIATE_TEST_SUITE_P(
    EveryError, CsvBadInput,
    ::testing::Values(
        BadCase{"non_numeric", "t,x\n0,1\n1,abc\n", {}, 3, 2, "not a number: 'abc'"},
        BadCase{"hex", "t,x\n0,0x10\n1,2\n", {}, 2, 2, "not a number: '0x10'"},
        BadCase{"nan", "t,x\n0,nan\n1,1\n", {}, 2, 2, "'nan' is not a finite number"},
        BadCase{"inf", "t,x\n0,1\n1,-inf\n", {}, 3, 2, "is not a finite number"},
        BadCase{"overflow", "t,x\n0,1e999\n1,1\n", {}, 2, 2, "out of the range of a double"},
        BadCase{"empty_cell", "t,x\n0,\n1,1\n", {}, 2, 2, "empty cell"},
        BadCase{"ragged_short", "t,x,y\n0,1,2\n1,2\n", {}, 3, 3, "ragged row: 2 fields where the header has 3"},
        BadCase{"ragged_long", "t,x\n0,1\n1,2,3\n", {}, 3, 3, "ragged row: 3 fields where the header has 2"},
        BadCase{"time_repeats", "t,x\n0,1\n0,2\n", {}, 3, 1, "column 't' does not increase: 0 after 0"},
        BadCase{"time_decreases_in_demo_2", "demo,t,x\n1,0,1\n1,1,1\n2,5,1\n2,4,1\n", {}, 5, 2, "does not increase"},
        BadCase{"too_few_samples", "demo,t,x\n1,0,1\n1,1,2\n2,0,1\n", {}, 4, 0, "demo '2' has 1 sample; at least 2"},
        BadCase{"too_few_single", "t,x\n0,1\n", {}, 2, 0, "the file has 1 sample"},
        BadCase{"min_samples", "t,x\n0,1\n1,1\n2,2\n", With([](CsvReadOptions& o) { o.min_samples = 4; }), 2, 0, "at least 4"},
        BadCase{"unknown_feature", "t,x\n0,1\n1,2\n", With([](CsvReadOptions& o) { o.channels = {"q"}; }), 1, 0, "unknown feature column 'q' (columns: t, x)"},
        BadCase{"unknown_input", "t,x\n0,1\n1,2\n", With([](CsvReadOptions& o) { o.input_column = "time"; }), 1, 0, "unknown input column 'time'"},
        BadCase{"feature_twice", "t,x\n0,1\n1,2\n", With([](CsvReadOptions& o) { o.channels = {"x", "x"}; }), 1, 2, "selected twice"},
        BadCase{"missing_header", "0,1\n1,2\n", {}, 1, 1, "missing header row"},
        BadCase{"duplicate_column", "t,x,x\n0,1,2\n", {}, 1, 3, "duplicate column name 'x' (also column 2)"},
        BadCase{"empty_column_name", "t,,x\n0,1,2\n", {}, 1, 2, "empty column name"},
        BadCase{"two_demo_columns", "demo,t,demo_id,x\n", {}, 1, 3, "two demo id columns"},
        BadCase{"empty_file", "", {}, 0, 0, "empty file"},
        BadCase{"only_comments", "# nothing\n\n  \n", {}, 0, 0, "empty file"},
        BadCase{"header_only", "t,x\n", {}, 1, 0, "no data rows"},
        BadCase{"only_input", "t\n0\n1\n", {}, 1, 0, "no channels"},
        BadCase{"nul_byte", std::string("t,x\n0,1\x00\x02\n", 10), {}, 2, 2, "NUL byte"},
        BadCase{"control_char", "t,x\n0,\x01\n", {}, 2, 2, "control character '\\x01'"},
        BadCase{"huge_line", Huge(), With([](CsvReadOptions& o) { o.max_line_bytes = 1000; }), 2, 0, "longer than 1000 bytes"},
        BadCase{"utf16", "\xFF\xFEt\0,\0", {}, 1, 1, "UTF-16"},
        BadCase{"semicolons", "t;x\n0;1\n", {}, 1, 1, "only comma-separated"},
        BadCase{"unterminated_quote", "t,x\n0,\"1\n1,2\n", {}, 2, 2, "unterminated quoted field"},
        BadCase{"stray_quote", "t,x\n0,1\"2\n", {}, 2, 2, "stray double quote"},
        BadCase{"text_after_quote", "t,x\n0,\"1\"2\n", {}, 2, 2, "text after the closing quote"},
        BadCase{"demo_not_contiguous", "demo,t,x\na,0,1\na,1,1\nb,0,1\nb,1,1\na,2,1\n", {}, 6, 1, "must be contiguous"},
        BadCase{"empty_demo_id", "demo,t,x\n,0,1\n", {}, 2, 1, "empty demo id"},
        BadCase{"text_in_default_channel", "t,x,note\n0,1,hi\n", {}, 2, 3, "(choose the columns to read with --features)"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

TEST(CsvIo, FileErrorsNameThePath) {
  TempFolder dir;
  try {
    ReadDemoSet(dir.File("missing.csv"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.csv: cannot open: no such file"), std::string::npos) << e.what();
  }
  // a real file on disk reports its own path
  WriteText(dir.File("bad.csv"), "t,x\n0,1\n1,oops\n");
  try {
    ReadDemoSet(dir.File("bad.csv"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.File("bad.csv"));
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.column(), 2);
  }
  // a file larger than the limit is refused before parsing
  try {
    ReadDemoSet(dir.File("bad.csv"), With([](CsvReadOptions& o) { o.max_file_bytes = 4; }));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the limit"), std::string::npos) << e.what();
  }
}

TEST(CsvIo, FolderErrorsNameTheFolderOrTheOddFile) {
  TempFolder dir;
  fs::create_directories(dir.File("empty"));
  EXPECT_THROW(
      {
        try {
          ReadDemoSet(dir.File("empty"));
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("holds no .csv files"), std::string::npos);
          throw;
        }
      },
      InputError);

  fs::create_directories(dir.File("mixed"));
  WriteText(dir.File("mixed/a.csv"), "t,x,y\n0,1,2\n1,2,3\n");
  WriteText(dir.File("mixed/b.csv"), "t,x\n0,1\n1,2\n");
  try {
    ReadDemoSet(dir.File("mixed"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.File("mixed/b.csv"));
    EXPECT_NE(std::string(e.what()).find("differ from those of"), std::string::npos) << e.what();
  }
}

// hostile input: random bytes and mangled CSV either parse or give an InputError, never a crash
TEST(CsvIo, RandomJunkNeverCrashes) {
  std::mt19937 rng(7);
  const std::string alphabet = "t,x,y\n\r\"#.e+-0123456789 \tabc\xEF\xBB\xBF\xFF";
  int parsed = 0, rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = trial % 3 == 0 ? "t,x,y\n0,1,2\n1,2,3\n" : "";
    const int n = static_cast<int>(rng() % 200);
    for (int i = 0; i < n; ++i) {
      const unsigned r = rng();
      text.insert(text.empty() ? 0 : r % text.size(),
                  1, (r >> 8) % 5 == 0 ? static_cast<char>(r >> 16) : alphabet[(r >> 16) % alphabet.size()]);
    }
    try {
      const DemoSet set = ParseDemoSetCsv(text, "junk.csv", With([](CsvReadOptions& o) { o.min_samples = 1; }));
      for (const Demonstration& d : set.demos) {
        EXPECT_TRUE(d.values.allFinite());
        EXPECT_EQ(d.values.cols(), set.channel_count());
      }
      ++parsed;
    } catch (const InputError&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 0);
  EXPECT_GT(parsed, 0);
}

TEST(CsvIo, ReadsTheInputColumnAlone) {
  const DemoSet set = ParseDemoSetCsv("demo,step,x\n1,1,5\n1,2,zz\n2,1,7\n2,2,8\n", "mem.csv",
                                      With([](CsvReadOptions& o) { o.input_only = true; }));
  ASSERT_EQ(set.demo_count(), 2);
  EXPECT_EQ(set.channel_count(), 0);
  EXPECT_EQ(set.demos[0].values.cols(), 0);
  EXPECT_EQ(set.demos[0].values.rows(), 2);
  EXPECT_EQ(set.demos[1].input(1), 2.0);
  EXPECT_NO_THROW(ParseDemoSetCsv("t\n0\n1\n", "mem.csv", With([](CsvReadOptions& o) { o.input_only = true; })));
}

TEST(CsvIo, ReadsTheHeaderAlone) {
  TempFolder dir;
  WriteText(dir.File("h.csv"), "\xEF\xBB\xBF# note\ndemo,t,x\n1,0,1\n");
  EXPECT_EQ(ReadCsvHeader(dir.File("h.csv")), (std::vector<std::string>{"demo", "t", "x"}));
}

}  // namespace
}  // namespace hst::core
