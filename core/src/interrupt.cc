#include "asv/core/interrupt.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <map>
#include <mutex>
#include <system_error>
#include <thread>

namespace asv {

namespace fs = std::filesystem;

namespace {

// Process-wide by nature: signals are process-wide.
struct InterruptState {
  std::atomic<int> signal{0};
  std::atomic<bool> polled{false};
  std::mutex mu;
  std::map<fs::path, fs::path> staging;  // staging folder -> outermost created parent
};

InterruptState& State() {
  static InterruptState* s = new InterruptState();  // never destroyed: the watcher may outlive main
  return *s;
}

void RemoveAllStaging() {
  InterruptState& s = State();
  std::lock_guard<std::mutex> lock(s.mu);
  for (const auto& [dir, root] : s.staging) {
    std::error_code ec;
    fs::remove_all(dir, ec);
    RemoveCreatedParents(dir.parent_path(), root);
  }
  s.staging.clear();
}

void Watch(sigset_t set) {
  for (;;) {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) continue;
    InterruptState& s = State();
    const bool first = s.signal.exchange(sig) == 0;
    if (first && s.polled.load()) continue;  // the command stops at its next check
    RemoveAllStaging();
    _exit(128 + sig);
  }
}

}  // namespace

void InstallInterruptHandling() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // inherited by every thread started later
  State();
  std::thread(Watch, set).detach();
}

bool InterruptRequested() { return State().signal.load() != 0; }
int InterruptSignal() { return State().signal.load(); }
void SetInterruptPolled(bool polled) { State().polled.store(polled); }

void RegisterStagingFolder(const fs::path& staging, const fs::path& created_root) {
  InterruptState& s = State();
  std::lock_guard<std::mutex> lock(s.mu);
  s.staging[staging] = created_root;
}

void UnregisterStagingFolder(const fs::path& staging) {
  InterruptState& s = State();
  std::lock_guard<std::mutex> lock(s.mu);
  s.staging.erase(staging);
}

void RemoveCreatedParents(const fs::path& dir, const fs::path& created_root) {
  if (created_root.empty()) return;
  const auto [root_end, dir_it] = std::mismatch(created_root.begin(), created_root.end(), dir.begin(), dir.end());
  if (root_end != created_root.end()) return;  // not an ancestor
  for (fs::path p = dir;; p = p.parent_path()) {
    std::error_code ec;
    if (!fs::remove(p, ec) || ec) return;  // not empty (or gone): stop
    if (p == created_root || p == p.parent_path()) return;
  }
}

}  // namespace asv
