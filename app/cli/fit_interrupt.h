// Ctrl-C and SIGTERM during `fieldcal-cli fit`: they stop the choice, and nothing is written.
#pragma once

#include <atomic>
#include <csignal>
#include <string>

#include "fieldcal/io/calibration.h"

namespace fieldcal::cli {

// Installs the handlers for the command's lifetime. SIGINT and SIGTERM set cancelFlag()
// (recommendFit stops between units of work and throws FitCancelled); the command then
// exits 128 + the signal and writes nothing. No file exists until the write, so a second
// signal while the choice still runs ends the process at once; during the write (the
// temporary file exists) signals are only recorded, and the temporary is removed unless
// the write is committed.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  // The flag the core polls (RecommendOptions::cancel).
  static const std::atomic<bool>* cancelFlag();
  static bool interrupted();
  static int exitCode();

 private:
  struct sigaction oldInt_ {}, oldTerm_ {};
};

// The calibration written atomically (io_util.h AtomicFile): false, with nothing left
// behind, when a signal came before the commit.
bool writeUnlessInterrupted(const Calibration& cal, const std::string& path);

}  // namespace fieldcal::cli
