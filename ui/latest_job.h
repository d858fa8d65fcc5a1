// LatestJob<T>: one background job at a time on the thread pool, for the latest request.
#pragma once

#include <QFutureWatcher>
#include <QObject>
#include <QtConcurrent/QtConcurrentRun>

#include <functional>
#include <utility>

namespace fieldcal::ui {

// The Document's fit, objective curves and trust map each run so: requests that come while
// a job runs are not queued one by one; when it ends, its result goes to `done` on the GUI
// thread (the context's), and `done` decides whether to keep it (it may answer a request
// that is no longer the latest) and whether to start() again. start() asks `next`, on the
// GUI thread, for the work that answers the latest request as the document stands then, so
// every request in between is answered by that one job. The work gets its inputs by copy
// or shared_ptr: it never touches the document. Cancelling a stale job early is the
// caller's (core's cancel flag, JobProgress); this only waits for it on destruction.
template <class T>
class LatestJob {
 public:
  using Work = std::function<T()>;
  // `next` returns an empty Work when there is nothing to compute.
  LatestJob(QObject* context, std::function<Work()> next, std::function<void(T)> done)
      : next_(std::move(next)), done_(std::move(done)) {
    QObject::connect(&watcher_, &QFutureWatcherBase::finished, context, [this] {
      running_ = false;
      done_(watcher_.result());
    });
  }
  ~LatestJob() { watcher_.waitForFinished(); }
  LatestJob(const LatestJob&) = delete;
  LatestJob& operator=(const LatestJob&) = delete;

  bool running() const { return running_; }
  // Starts the latest request's work unless a job runs (its `done` then starts again).
  void request() {
    if (!running_) start();
  }
  // Starts the latest request's work now; only while no job runs. running() is already
  // true while `next` builds it (its signals see the job as running).
  void start() {
    running_ = true;
    Work work = next_();
    if (!work) {
      running_ = false;
      return;
    }
    watcher_.setFuture(QtConcurrent::run(std::move(work)));
  }
  void waitForFinished() { watcher_.waitForFinished(); }

 private:
  std::function<Work()> next_;
  std::function<void(T)> done_;
  QFutureWatcher<T> watcher_;
  bool running_ = false;
};

}  // namespace fieldcal::ui
