#include "headless.h"

#include <QApplication>
#include <QStringList>
#include <QTimer>

#include <cstdio>

#include "document.h"
#include "main_window.h"

namespace fieldcal::gui {

namespace {
// Long enough for the cross-validated choice on the largest snapshot a site measures.
constexpr int kFitTimeoutMs = 600000;
}  // namespace

int writeScreenshot(ui::MainWindow& window, const QString& size, const QString& path) {
  const QStringList wh = size.split(QLatin1Char('x'));
  const int w = wh.size() == 2 ? wh[0].toInt() : 1280, h = wh.size() == 2 ? wh[1].toInt() : 860;
  window.resize(w > 0 ? w : 1280, h > 0 ? h : 860);
  window.show();
  window.document()->waitForIdle(60000);
  // Let layouts settle and the GL view paint once at its final size.
  for (int i = 0; i < 5; ++i) {
    QApplication::processEvents();
    QTimer t;
    t.start(20);
    while (t.isActive() && t.remainingTime() > 0) QApplication::processEvents(QEventLoop::AllEvents, 5);
  }
  if (!window.exportWindowScreenshot(path)) return 1;
  std::printf("%s\n", path.toLocal8Bit().constData());
  return 0;
}

int writeCalibration(ui::MainWindow& window, const QString& path) {
  ui::Document* doc = window.document();
  // Exported as the menu would once the fit is shown; if it were still running, the
  // export fits the same request itself (Document::makeCurrentCalibration).
  doc->waitForIdle(kFitTimeoutMs);
  // The fit's notes (do no harm, the planar tail), as fieldcal-cli fit prints them.
  if (doc->fitIsCurrent() && doc->fitState()->recommended)
    for (const std::string& note : doc->fitState()->recommended->notes)
      std::fprintf(stderr, "fieldcal: note: %s\n", note.c_str());
  QString error;
  if (!doc->exportCalibration(path, &error)) {
    std::fprintf(stderr, "fieldcal: cannot export the calibration to %s: %s\n", path.toLocal8Bit().constData(),
                 error.toLocal8Bit().constData());
    return 1;
  }
  std::printf("%s\n", path.toLocal8Bit().constData());
  return 0;
}

}  // namespace fieldcal::gui
