// The plot area: the distortion histogram (paper figure 6), the R^2 objective curves
// with the current value marked, and, in compare mode, the repeatability histogram with
// its statistics (figure 7). Data comes from the core (makeHistogram,
// summarizeDistances, scanLoocv/scanTracks, compareSnapshots).
#pragma once

#include <QWidget>

namespace fieldcal::ui {

class Document;
class PlotWidget;

class PlotPanel : public QWidget {
  Q_OBJECT

 public:
  explicit PlotPanel(Document* document, QWidget* parent = nullptr);

  PlotWidget* distortionPlot() const { return distortion_; }
  PlotWidget* objectivePlot() const { return objective_; }
  PlotWidget* repeatabilityPlot() const { return repeatability_; }

 private slots:
  void updateDistortion();
  void updateObjective();
  void updateMarker();
  void updateRepeatability();

 private:
  Document* doc_;
  PlotWidget* distortion_;
  PlotWidget* objective_;
  PlotWidget* repeatability_;
};

}  // namespace fieldcal::ui
