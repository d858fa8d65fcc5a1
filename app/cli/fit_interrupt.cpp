// Ctrl-C and SIGTERM during `fieldcal-cli fit` (fit_interrupt.h).
#include "fit_interrupt.h"

#include <unistd.h>

#include "fieldcal/base/io_util.h"

namespace fieldcal::cli {

namespace {
std::atomic<bool> gCancel{false};
volatile std::sig_atomic_t gSignal = 0;
volatile std::sig_atomic_t gWriting = 0;

extern "C" void onFitSignal(int sig) {
  if (gSignal != 0 && !gWriting) ::_exit(128 + gSignal);
  if (gSignal == 0) gSignal = sig;
  gCancel.store(true);
}
}  // namespace

InterruptGuard::InterruptGuard() {
  struct sigaction sa {};
  sa.sa_handler = onFitSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  ::sigaction(SIGINT, &sa, &oldInt_);
  ::sigaction(SIGTERM, &sa, &oldTerm_);
}

InterruptGuard::~InterruptGuard() {
  ::sigaction(SIGINT, &oldInt_, nullptr);
  ::sigaction(SIGTERM, &oldTerm_, nullptr);
}

const std::atomic<bool>* InterruptGuard::cancelFlag() { return &gCancel; }
bool InterruptGuard::interrupted() { return gCancel.load(); }
int InterruptGuard::exitCode() { return 128 + (gSignal != 0 ? int(gSignal) : SIGINT); }

bool writeUnlessInterrupted(const Calibration& cal, const std::string& path) {
  if (InterruptGuard::interrupted()) return false;
  const std::string text = calibrationToJson(cal);
  gWriting = 1;
  AtomicFile file(path);  // an uncommitted one removes its temporary when destroyed
  file.write(text);       // a signal here (tests/cli/interrupt.sh injects one) is only recorded
  if (InterruptGuard::interrupted()) {
    gWriting = 0;
    return false;
  }
  file.commit();  // the rename: from here on the job is done, and a late signal too late
  gWriting = 0;
  return true;
}

}  // namespace fieldcal::cli
