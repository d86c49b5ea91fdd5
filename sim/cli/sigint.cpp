#include "sigint.hpp"

namespace lobefx::cli {

namespace {
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) {
  if (g_signal == 0) g_signal = sig;
}

// Installs on_signal for sig unless it is ignored; true when installed.
bool install(int sig, struct sigaction& old) {
  if (sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) return false;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_RESTART;
  return sigaction(sig, &sa, &old) == 0;
}
}  // namespace

bool interrupted() { return g_signal != 0; }
int interrupt_signal() { return g_signal; }
std::string interrupt_name() {
  return g_signal == SIGTERM ? "SIGTERM" : g_signal == SIGINT ? "SIGINT" : "signal " + std::to_string(g_signal);
}

SigintGuard::SigintGuard() {
  g_signal = 0;
  int_installed_ = install(SIGINT, old_int_);
  term_installed_ = install(SIGTERM, old_term_);
}

SigintGuard::~SigintGuard() {
  if (int_installed_) sigaction(SIGINT, &old_int_, nullptr);
  if (term_installed_) sigaction(SIGTERM, &old_term_, nullptr);
}

}  // namespace lobefx::cli
