// The control panel (the paper's interactive program, figures 3 and 4): R^2 on a
// log-scale slider with a numeric field in the file's units and R/h beside it, the
// kernel, target and polynomial choices, the automatic choices, and the straight-line
// deviation per line and overall, updating as the slider moves.
#pragma once

#include <QWidget>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;
class QTableWidget;

namespace fieldcal::ui {

class Document;

class ControlPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ControlPanel(Document* document, QWidget* parent = nullptr);

  static constexpr int kSliderSteps = 1000;
  // Slider position <-> R^2 on the log scale of the current range.
  double sliderToR2(int position) const;
  int r2ToSlider(double r2) const;

  QSlider* r2Slider() const { return slider_; }
  QDoubleSpinBox* r2SpinBox() const { return spin_; }
  QTableWidget* deviationTable() const { return table_; }
  QLabel* overallLabel() const { return overall_; }
  QLabel* trustLabel() const { return trust_; }
  QLabel* fitStatusLabel() const { return status_; }
  QLabel* nodeLabel() const { return node_; }
  QPushButton* methodButton(const QString& method) const;

 public slots:
  void showNode(int index);

 private slots:
  void syncFromDocument();
  void showFit();
  void onSlider(int position);
  void onSpin(double value);
  void onChoices();

 private:
  Document* doc_;
  QSlider* slider_;
  QDoubleSpinBox* spin_;
  QLabel* unitLabel_;
  QLabel* ratio_;
  QComboBox* kernel_;
  QComboBox* target_;
  QComboBox* poly_;
  QDoubleSpinBox* smoothing_;
  QPushButton* franke_;
  QPushButton* loocv_;
  QPushButton* tracks_;
  QPushButton* auto_;
  QPushButton* model_;
  QLabel* status_;
  QLabel* selection_;
  QTableWidget* table_;
  QLabel* overall_;
  QLabel* trust_;
  QLabel* node_;
  double lo_ = 1.0, hi_ = 1.0e4;
  const void* rangeFor_ = nullptr;  // the FitProblem the slider range was computed for
};

}  // namespace fieldcal::ui
