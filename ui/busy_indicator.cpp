#include "busy_indicator.h"

#include <algorithm>

#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QToolButton>

#include "document.h"

namespace fieldcal::ui {

BusyIndicator::BusyIndicator(Document* document, QWidget* parent) : QWidget(parent), doc_(document) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  label_ = new QLabel(this);
  bar_ = new QProgressBar(this);
  bar_->setRange(0, 0);  // busy until core reports how much work there is
  bar_->setMaximumWidth(120);
  bar_->setMaximumHeight(14);
  bar_->setTextVisible(false);
  cancel_ = new QToolButton(this);
  cancel_->setObjectName(QStringLiteral("cancelLongJob"));
  cancel_->setText(tr("Cancel"));
  cancel_->setToolTip(tr("Stop: an export writes nothing, a model choice goes back to the shown model"));
  layout->addWidget(label_);
  layout->addWidget(bar_);
  layout->addWidget(cancel_);
  setVisible(false);
  delay_.setSingleShot(true);
  delay_.setInterval(kShowDelayMs);
  connect(&delay_, &QTimer::timeout, this, [this] { setVisible(!activity().isEmpty()); });
  connect(cancel_, &QToolButton::clicked, this, &BusyIndicator::cancel);
  poll_.setInterval(kPollMs);
  connect(&poll_, &QTimer::timeout, this, &BusyIndicator::showProgress);
  connect(doc_, &Document::busyChanged, this, &BusyIndicator::update);
  connect(doc_, &Document::exportStarted, this, &BusyIndicator::update);
  connect(doc_, &Document::exportFinished, this, &BusyIndicator::update);
  connect(doc_, &Document::fitStarted, this, &BusyIndicator::update);
  connect(doc_, &Document::fitFinished, this, &BusyIndicator::update);
}

QString BusyIndicator::activity() const {
  if (doc_->exportRunning()) return tr("Exporting the calibration…");
  if (doc_->choosing()) return tr("Choosing the model…");
  return {};
}

void BusyIndicator::update() {
  const QString what = activity();
  label_->setText(what);
  if (what.isEmpty()) {
    delay_.stop();
    poll_.stop();
    setVisible(false);
  } else {
    if (!isVisible() && !delay_.isActive()) delay_.start();
    if (!poll_.isActive()) poll_.start();
  }
  showProgress();
}

void BusyIndicator::showProgress() {
  const bool exporting = doc_->exportRunning();
  if (!exporting && !doc_->choosing()) {
    bar_->setRange(0, 0);
    bar_->setToolTip(QString());
    return;
  }
  const JobProgress::State p = exporting ? doc_->exportProgress() : doc_->fitProgress();
  if (p.total == 0) {
    bar_->setRange(0, 0);
    bar_->setToolTip(QString());
    return;
  }
  bar_->setRange(0, int(p.total));
  bar_->setValue(int(std::min(p.done, p.total)));
  bar_->setToolTip(tr("%1 of %2: %3").arg(p.done).arg(p.total).arg(p.what));
}

void BusyIndicator::cancel() {
  if (doc_->exportRunning()) doc_->cancelExport();
  else doc_->cancelFit();
  update();
}

}  // namespace fieldcal::ui
