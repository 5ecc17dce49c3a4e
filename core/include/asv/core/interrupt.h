// SIGINT / SIGTERM for the `asv` program. The program calls
// InstallInterruptHandling() first thing in main, before any thread starts: it
// blocks both signals in every thread and waits for them in one watcher thread
// (no work runs inside a signal handler). On a signal:
// - a command that polls InterruptRequested() (asv run: it stops at the next
//   tick and writes its report with status "interrupted") says so with
//   SetInterruptPolled(true), and the signal only sets the flag;
// - otherwise, or on a second signal, every registered staging folder is
//   removed and the process exits with 128 + the signal number.
// Without InstallInterruptHandling (tests in-process) the signals keep their
// default action and the flag stays false. Thread-safe.
#pragma once

#include <filesystem>

namespace asv {

void InstallInterruptHandling();
// True once SIGINT or SIGTERM arrived (after InstallInterruptHandling).
bool InterruptRequested();
// The signal that arrived (0: none).
int InterruptSignal();
void SetInterruptPolled(bool polled);

// The staging folders to remove on an interrupt (StagedDirectory registers its
// own), with the outermost parent folder created for each (removed when empty).
void RegisterStagingFolder(const std::filesystem::path& staging, const std::filesystem::path& created_root);
void UnregisterStagingFolder(const std::filesystem::path& staging);

// Removes `dir` and then its parents up to and including `created_root`, each
// only while it is empty (other content is never touched). Nothing when
// created_root is empty or not an ancestor of dir.
void RemoveCreatedParents(const std::filesystem::path& dir, const std::filesystem::path& created_root);

}  // namespace asv
