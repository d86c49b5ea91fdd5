#pragma once
// SIGINT during lobefx run: the handler only sets a flag (async-signal-safe);
// the job polls it between steps and inside its long loops and fails the run
// like any error. SA_RESETHAND: a second SIGINT kills as usual. A SIGINT
// ignored on entry (a background job) stays ignored.
#include <csignal>

namespace lobefx::cli {

// True once SIGINT arrived while a SigintGuard was installed.
bool interrupted();

class SigintGuard {
 public:
  SigintGuard();
  ~SigintGuard();
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;

 private:
  struct sigaction old_ {};
  bool installed_ = false;
};

}  // namespace lobefx::cli
