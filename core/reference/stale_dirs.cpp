#include "stale_dirs.hpp"

#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <limits>

namespace lobefx {

namespace fs = std::filesystem;

std::string own_dir_prefix(const std::string& prefix) { return prefix + std::to_string(getpid()) + "-"; }

std::size_t remove_stale_dirs(const fs::path& dir, const std::vector<std::string>& prefixes) {
  std::size_t removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    for (const std::string& prefix : prefixes) {
      if (name.rfind(prefix, 0) != 0) continue;
      const std::string rest = name.substr(prefix.size());
      const auto dash = rest.find('-');
      if (dash == 0 || dash == std::string::npos || dash > 9 || rest.find_first_not_of("0123456789") != dash) continue;
      const long long pid = std::stoll(rest.substr(0, dash));  // at most 9 digits
      if (pid <= 0 || pid > std::numeric_limits<pid_t>::max() || pid == getpid()) continue;
      // Only a directory whose process is gone: a live one may still be working in it.
      if (kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) {
        std::error_code rec;
        fs::remove_all(it->path(), rec);
        if (!rec) ++removed;
      }
    }
  }
  return removed;
}

}  // namespace lobefx
