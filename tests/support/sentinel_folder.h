// A folder outside the workspace that hostile-file tests point links at: its entries, their
// contents and every modification time (the folders' too, so a created or deleted entry shows)
// are recorded before the test and compared after it.
#pragma once

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace hst::test {

class SentinelFolder {
 public:
  // creates `path` holding a file, a demo CSV, a model-like JSON and a subfolder with a file
  explicit SentinelFolder(std::filesystem::path path) : path_(std::move(path)) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_ / "demos");
    Write(path_ / "secret.txt", "do not touch\n");
    Write(path_ / "demos" / "demo_01.csv", "t,x,y,z\n0,0,0,0\n0.5,0.01,0.02,0.03\n1,0.02,0.04,0.06\n");
    Write(path_ / "model.json", "{\"not\": \"a model\"}\n");
    before_ = Snapshot();
  }
  ~SentinelFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  SentinelFolder(const SentinelFolder&) = delete;
  SentinelFolder& operator=(const SentinelFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& relative) const { return (path_ / relative).string(); }

  // what changed since construction (empty when nothing did): one line per entry
  std::string Changes() const {
    const auto now = Snapshot();
    std::string out;
    for (const auto& [name, state] : before_) {
      const auto it = now.find(name);
      if (it == now.end()) out += "removed " + name + "\n";
      else if (it->second != state) out += "changed " + name + "\n";
    }
    for (const auto& [name, state] : now)
      if (!before_.count(name)) out += "created " + name + "\n";
    return out;
  }

 private:
  static void Write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

  // relative name -> "kind size mtime_ns contents"
  std::map<std::string, std::string> Snapshot() const {
    std::map<std::string, std::string> entries;
    const auto record = [&](const std::filesystem::path& p, const std::string& name) {
      struct stat info {};
      if (::lstat(p.c_str(), &info) != 0) return;
      std::ostringstream s;
      s << (S_ISDIR(info.st_mode) ? "dir " : "file ") << info.st_size << " " << info.st_mtim.tv_sec << "."
        << info.st_mtim.tv_nsec << " ";
      if (S_ISREG(info.st_mode)) s << std::ifstream(p, std::ios::binary).rdbuf();
      entries[name] = s.str();
    };
    record(path_, ".");
    for (const auto& entry : std::filesystem::recursive_directory_iterator(path_))
      record(entry.path(), std::filesystem::relative(entry.path(), path_).string());
    return entries;
  }

  std::filesystem::path path_;
  std::map<std::string, std::string> before_;
};

}  // namespace hst::test
