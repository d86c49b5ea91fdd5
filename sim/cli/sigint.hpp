#pragma once
// SIGINT and SIGTERM during lobefx run (and vectors): the handler only sets a
// flag (async-signal-safe); the job polls it between steps and inside its
// long loops and fails like any error, so that its temporary directory is
// removed and DIR.failed/error.txt says what stopped it. SA_RESETHAND: a
// second signal of the kind kills as usual. A signal ignored on entry (a
// background job's SIGINT) stays ignored.
#include <csignal>
#include <string>

namespace lobefx::cli {

// True once SIGINT or SIGTERM arrived while a SigintGuard was installed.
bool interrupted();
// The signal that arrived (SIGINT or SIGTERM), 0 none.
int interrupt_signal();
// "SIGINT" or "SIGTERM", for the messages.
std::string interrupt_name();
// The exit code of a job stopped by it: 128 + the signal, as a shell shows it.
inline int interrupt_exit_code() { return 128 + interrupt_signal(); }

class SigintGuard {
 public:
  SigintGuard();
  ~SigintGuard();
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
  bool int_installed_ = false, term_installed_ = false;
};

}  // namespace lobefx::cli
