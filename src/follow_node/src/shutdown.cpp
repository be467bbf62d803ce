#include "follow_node/shutdown.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <string>

namespace follow::node {
namespace {
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }
}  // namespace

void install_shutdown_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  if (const char* parent = std::getenv("FOLLOW_PARENT_PID")) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    // The parent may have died before the request: then we are someone else's child now.
    if (std::to_string(getppid()) != parent) g_signal = SIGTERM;
  }
}

bool shutdown_requested() { return g_signal != 0; }

int shutdown_signal() { return g_signal; }

}  // namespace follow::node
