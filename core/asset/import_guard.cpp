#include "import_guard.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "asset_load.hpp"

namespace lobefx {
namespace {

// The process's address space now, bytes (0 if unknown).
std::size_t address_space_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0;
  if (!(statm >> pages)) return 0;
  return pages * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

void write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t w = write(fd, s.data() + done, s.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    done += static_cast<std::size_t>(w);
  }
}

[[noreturn]] void child(int fd, const std::string& path, unsigned flags) {
  // What the child says goes through the pipe; an allocator's report of the
  // limit (a sanitizer's, say) is not the caller's output.
  if (const int null = open("/dev/null", O_WRONLY); null >= 0) dup2(null, STDERR_FILENO);
  const std::size_t base = address_space_bytes();
  if (base > 0) {
    const rlimit as{base + AssetLimits::kImportMemoryBytes, base + AssetLimits::kImportMemoryBytes};
    setrlimit(RLIMIT_AS, &as);
  }
  const rlimit cpu{AssetLimits::kImportCpuSeconds, AssetLimits::kImportCpuSeconds + 1};
  setrlimit(RLIMIT_CPU, &cpu);
  alarm(2 * AssetLimits::kImportCpuSeconds);  // a read that blocks
  std::string msg;
  try {
    Assimp::Importer imp;
    imp.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    if (!imp.ReadFile(path, flags)) msg = imp.GetErrorString();
    if (msg.empty() && !imp.GetScene()) msg = "Assimp returned no scene";
  } catch (const std::exception& e) {
    msg = e.what();
  }
  if (msg.find("bad_alloc") != std::string::npos)
    msg += " (out of memory: the reader asked for more than " + std::to_string(AssetLimits::kImportMemoryBytes >> 30) +
           " GiB)";
  write_all(fd, msg);
  _exit(msg.empty() ? 0 : 1);
}

}  // namespace

std::string trial_import(const std::string& path, unsigned flags) {
  int fds[2];
  if (pipe(fds) != 0) return std::string("cannot create a pipe: ") + std::strerror(errno);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return std::string("cannot fork: ") + std::strerror(errno);
  }
  if (pid == 0) {
    close(fds[0]);
    child(fds[1], path, flags);
  }
  close(fds[1]);
  std::string msg;
  char buf[4096];
  for (;;) {
    const ssize_t r = read(fds[0], buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    if (msg.size() < 4096) msg.append(buf, static_cast<std::size_t>(r));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  if (!msg.empty()) return msg;
  const std::string limits = "Assimp stopped before it finished reading (over " +
                             std::to_string(AssetLimits::kImportMemoryBytes >> 30) + " GiB of memory or " +
                             std::to_string(AssetLimits::kImportCpuSeconds) + " s of CPU";
  if (WIFSIGNALED(status)) return limits + ": signal " + std::to_string(WTERMSIG(status)) + ")";
  return limits + ": exit status " + std::to_string(WEXITSTATUS(status)) + ")";
}

}  // namespace lobefx
