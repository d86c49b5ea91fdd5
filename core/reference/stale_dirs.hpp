#pragma once
// Directories a process names after itself while it works in them,
// <prefix><pid>-<anything> (a run's DIR.tmp-<pid>-XXXXXX, the verilation
// cache's .build-<pid>-<n>): once that process is gone (killed, the machine
// reset) nobody will finish or remove them, so the next process to use the
// place removes them. A live process's are kept, and so is anything not
// named that way.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace lobefx {

// prefix + this process's pid + "-": the start of a name remove_stale_dirs knows.
std::string own_dir_prefix(const std::string& prefix);

// Removes every entry of dir named <prefix><pid>-... (for one of prefixes)
// whose pid is no running process; returns how many it removed.
std::size_t remove_stale_dirs(const std::filesystem::path& dir, const std::vector<std::string>& prefixes);

}  // namespace lobefx
