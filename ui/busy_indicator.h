// The status bar's progress indication for the long jobs: a busy bar with what runs and
// a Cancel button, shown while the document exports a calibration in the background or
// runs a fit that chooses (Best model, Auto, a part changed), after a short delay so
// that the slider's live preview (a few ms a step) does not flicker it. The bar is
// determinate once core reports how much work the choice is (polled from the job's
// JobProgress, so the pool thread never waits on the GUI), with the step just done as its
// tool tip. Cancel stops the export (nothing is written) or the choice (the model goes
// back to the shown one) at core's next unit of work.
#pragma once

#include <QTimer>
#include <QWidget>

class QLabel;
class QProgressBar;
class QToolButton;

namespace fieldcal::ui {

class Document;

class BusyIndicator : public QWidget {
  Q_OBJECT

 public:
  explicit BusyIndicator(Document* document, QWidget* parent = nullptr);

  QToolButton* cancelButton() const { return cancel_; }
  QLabel* label() const { return label_; }
  QProgressBar* bar() const { return bar_; }
  static constexpr int kPollMs = 100;
  // What the indicator would show now (for tests): empty when nothing long runs.
  QString activity() const;
  static constexpr int kShowDelayMs = 250;

 private:
  void update();
  void cancel();
  void showProgress();

  Document* doc_;
  QLabel* label_;
  QProgressBar* bar_;
  QToolButton* cancel_;
  QTimer delay_;
  QTimer poll_;
};

}  // namespace fieldcal::ui
