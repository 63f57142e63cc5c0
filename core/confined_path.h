// Paths that must stay inside one folder (the workspace).
//
// A workspace may be a copy someone sent or unpacked, and a symbolic link in it (skills/x ->
// /home/me, demos/a.csv -> ~/.ssh/id_rsa, model.json -> /etc/passwd, trainees/x/sessions ->
// /tmp) must not make the app read, write or move anything outside it. Every path the workspace
// and the trainee store build is checked here before it is used: links that stay inside the
// folder are followed as usual, links that lead out of it are refused with an InputError naming
// the path and where it leads. Links that point nowhere yet count by their target, so a dangling
// link cannot be used to create a file outside either. (A check, not a sandbox: a process that
// swaps a link between the check and the open is outside what this guards against.)
#pragma once

#include <filesystem>
#include <string>

namespace hst::core {

// where `path` leads once every symbolic link on the way is followed (relative to the current
// folder when relative); the part that does not exist is kept as written, normalised
std::filesystem::path ResolvedPath(const std::filesystem::path& path);

// whether `path`, with its links followed, lies in `root` (with its links followed) or is root
bool LeadsInside(const std::string& root, const std::string& path);

// `path` itself when LeadsInside(root, path); else throws InputError naming `path`
std::string ConfinedPath(const std::string& root, const std::string& path);

}  // namespace hst::core
