#include "core/confined_path.h"

#include <algorithm>
#include <system_error>

#include "core/error.h"

namespace hst::core {

namespace fs = std::filesystem;

namespace {

// the kernel gives up after 40 links on one lookup (ELOOP); so do we
constexpr int kMaxLinks = 40;

fs::path Resolve(const fs::path& path, int* links) {
  std::error_code ec;
  const fs::path absolute = (path.is_absolute() ? path : fs::current_path(ec) / path).lexically_normal();
  fs::path done = absolute.root_path();
  for (const fs::path& part : absolute.relative_path()) {
    if (part.empty() || part == ".") continue;
    if (part == "..") {
      // `done` has no links left in it, so its parent is where ".." leads
      done = done.parent_path();
      continue;
    }
    const fs::path next = done / part;
    const fs::file_status status = fs::symlink_status(next, ec);
    if (ec || !fs::is_symlink(status)) {
      done = next;
      continue;
    }
    if (++*links > kMaxLinks) throw InputError(next.string(), 0, 0, "too many levels of symbolic links");
    const fs::path target = fs::read_symlink(next, ec);
    if (ec) throw InputError(next.string(), 0, 0, "cannot read the symbolic link: " + ec.message());
    done = Resolve(target.is_absolute() ? target : done / target, links);
  }
  return done;
}

}  // namespace

fs::path ResolvedPath(const fs::path& path) {
  int links = 0;
  return Resolve(path, &links);
}

bool LeadsInside(const std::string& root, const std::string& path) {
  const fs::path outer = ResolvedPath(root), inner = ResolvedPath(path);
  // component by component, so /work/ws2 is not inside /work/ws
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end(); ++o, ++i)
    if (i == inner.end() || *o != *i) return false;
  return true;
}

std::string ConfinedPath(const std::string& root, const std::string& path) {
  if (!LeadsInside(root, path))
    throw InputError(path, 0, 0,
                     "leads outside the workspace " + root + " (to " + ResolvedPath(path).string() +
                         ") through a symbolic link; refusing to use it");
  return path;
}

}  // namespace hst::core
