// The app's headless jobs: once every fit has finished, write one file and give the exit
// status (0 written, 1 not written, with a message on stderr). No dialog opens.
#pragma once

#include <QString>

namespace fieldcal::ui {
class MainWindow;
}

namespace fieldcal::gui {

// --screenshot: the whole window at `size` ("WxH"), once every fit and scan has finished.
int writeScreenshot(ui::MainWindow& window, const QString& size, const QString& path);

// --export-calibration: what File > Export Calibration writes (Document::exportCalibration),
// without showing the window.
int writeCalibration(ui::MainWindow& window, const QString& path);

}  // namespace fieldcal::gui
