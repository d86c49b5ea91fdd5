#pragma once
// lobefx run's report directory (and lobefx vectors' folder): the files are
// written into a fresh directory beside DIR (DIR.tmp-<pid>-XXXXXX, one
// filesystem, so that publishing is a rename) and published only when the
// job succeeded, so that DIR always holds one whole run and nothing of an
// earlier one; a failed run's reports go to DIR.failed/, the error in its
// error.txt, and DIR stays as it was. A DIR.tmp-<pid>-* whose process is gone
// (killed) is removed by the next job on DIR (stale_dirs.hpp).
#include <filesystem>
#include <functional>
#include <set>
#include <string>

namespace lobefx::cli {

// What lobefx run writes into a report directory. A directory holding
// anything else is not replaced (it is not a report, or not ours).
const std::set<std::string>& report_entries();

// What a published directory is: its name in messages, what it may hold
// (an existing DIR holding anything else is refused, not replaced), and
// whether a failed job keeps its files in DIR.failed.
struct DirKind {
  std::string what;                              // "a lobefx run report" (one of its files)
  std::string folder;                            // "a report directory"
  std::function<bool(const std::string&)> holds;  // a file name the job writes
  bool keeps_failed = true;
};
const DirKind& run_report_kind();

// Moves directory `from` to `to`, replacing `to` (a report directory) if it
// exists, as atomically as the filesystem allows: one renameat2 exchange
// where it is supported, else `to` renamed aside, `from` renamed in, the old
// one removed. Either way `to` names a whole directory at every moment but
// the one between the two renames of the fallback.
void replace_dir(const std::filesystem::path& from, const std::filesystem::path& to);

// --out DIR: the temporary directory the run writes into, DIR and
// DIR.failed. Paths shown to the user keep the form given.
class ReportDir {
 public:
  explicit ReportDir(const std::string& out, const DirKind& kind = run_report_kind());
  ~ReportDir();
  ReportDir(const ReportDir&) = delete;
  ReportDir& operator=(const ReportDir&) = delete;

  const std::filesystem::path& tmp() const { return tmp_; }
  const std::string& shown() const { return shown_; }
  std::string failed_shown() const { return shown_ + ".failed"; }
  bool existed() const { return existed_; }  // DIR was there before the run

  // msg with the temporary directory's path as `where` (shown(), failed_shown()):
  // a file named in an error, where it would have been or now is.
  std::string with_tmp_as(std::string msg, const std::string& where) const;

  void publish();
  // The partial reports and the error (in error.txt) to DIR.failed.
  void keep_failed(const std::string& error);
  void leave() { done_ = true; }  // keep the temporary directory as it is

 private:
  // An existing p must be a directory with nothing but kind's files in it.
  void check_replaceable(const std::filesystem::path& p, const std::string& shown) const;

  const DirKind& kind_;
  std::string shown_;
  std::filesystem::path final_, failed_, tmp_;
  bool existed_ = false, done_ = false;
};

// Runs cmd with /bin/sh; true when it exits 0. Not std::system, which
// ignores SIGINT in the caller while the command runs.
bool shell_ok(const std::string& cmd);

}  // namespace lobefx::cli
