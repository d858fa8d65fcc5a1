// The control panel (the paper's interactive program, figures 3 and 4): the model's free
// parameter (R^2 for the multiquadrics, lambda for r and r^3) on a log-scale slider with
// a numeric field in the file's units and R/h or lambda/phi(h) beside it, over the range
// where the objective scan's fits succeeded; the
// model's form, kernel, target, tail and smoothing (each shown with where it came from:
// fixed by you, chosen, or the default), the automatic choices, and the straight-line
// deviation per line and overall, updating as the slider moves; the cross-validated
// model choice's candidates with their held-out figures; the trust map's slice controls.
// Every control edits the document's model specification (Document::setR2, setKernel,
// ...); nothing here chooses a model.
#pragma once

#include <QWidget>

#include <utility>

#include "fieldcal/model/model_spec.h"
#include "fieldcal/select/free_parameter.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QGridLayout;
class QGroupBox;
class QLabel;
class QPushButton;
class QSlider;
class QTableWidget;

namespace fieldcal {
struct DeviationStats;
struct ModelSelection;
}

namespace fieldcal::ui {

class Document;
struct FitState;

class ControlPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ControlPanel(Document* document, QWidget* parent = nullptr);

  static constexpr int kSliderSteps = 1000;
  // Slider position <-> the free parameter's value on the log scale of the current range
  // (for lambda, position 0 is lambda = 0, the interpolant).
  double sliderToR2(int position) const;
  int r2ToSlider(double r2) const;
  // The slider's current range, and the parameter it drives.
  std::pair<double, double> sliderRange() const { return {lo_, hi_}; }
  FreeParameter sliderParameter() const { return param_; }
  QLabel* parameterNameLabel() const { return paramName_; }
  QLabel* parameterRatioLabel() const { return ratio_; }
  QLabel* parameterUnitLabel() const { return unitLabel_; }

  QSlider* r2Slider() const { return slider_; }
  QDoubleSpinBox* r2SpinBox() const { return spin_; }
  QTableWidget* deviationTable() const { return table_; }
  QLabel* overallLabel() const { return overall_; }
  QLabel* trustLabel() const { return trust_; }
  QLabel* fitStatusLabel() const { return status_; }
  QLabel* nodeLabel() const { return node_; }
  QLabel* selectionLabel() const { return selection_; }
  // The button that chooses R^2 by `method` (Franke, Loocv, Tracks, Auto; null for
  // Fixed), and "Best model", which chooses the whole model.
  QPushButton* methodButton(R2Method method) const;
  QPushButton* bestModelButton() const { return model_; }
  // The parts of the model. Form: auto, interpolant, none, rigid, affine (item data:
  // -1 auto, else the ModelForm); tail: none, constant, linear, linear in plane.
  QComboBox* formBox() const { return form_; }
  QComboBox* kernelBox() const { return kernel_; }
  QComboBox* targetBox() const { return target_; }
  QComboBox* tailBox() const { return poly_; }
  QDoubleSpinBox* smoothingBox() const { return smoothing_; }
  // Model selection: one row per candidate (model, R², λ, held-out mean ± se, p95, max,
  // DoF), the chosen one marked and bold; greyed out once the model is changed by hand.
  // The note under it says when the choice fell back to a simple model (do no harm).
  QTableWidget* modelTable() const { return models_; }
  QLabel* modelLabel() const { return modelLabel_; }
  QLabel* modelNoteLabel() const { return modelNote_; }
  // Trust map: show it, the slice's axis and position, and its figures.
  QCheckBox* trustCheckBox() const { return trustCheck_; }
  QComboBox* trustAxisBox() const { return trustAxis_; }
  QComboBox* selectionRuleBox() const { return rule_; }
  QSlider* trustSlider() const { return trustPos_; }
  QLabel* trustMapLabel() const { return trustInfo_; }
  static constexpr int kTrustSliderSteps = 100;
  // Model table: model, R², λ, held-out mean ± se, p95, max, DoF, error (shown only
  // when a candidate could not be fitted).
  static constexpr int kModelColumns = 8;

 public slots:
  void showNode(int index);

 private slots:
  void syncFromDocument();
  void showFit();
  void onSlider(int position);
  void onSpin(double value);
  void showModelSelection();
  void showTrustMap();
  void syncTrustControls();

 private:
  // The constructor's parts (control_panel_boxes.cpp): one builder per group box, top
  // to bottom, each creating its widgets; then the connections.
  QGroupBox* buildFitBox();
  void addR2Rows(QGroupBox* box, QGridLayout* grid);
  QFormLayout* buildPartsForm(QGroupBox* box);
  void createPartBoxes(QGroupBox* box);
  QGridLayout* buildMethodButtons(QGroupBox* box);
  QGroupBox* buildModelBox();
  void buildModelTable(QGroupBox* box);
  QGroupBox* buildTrustBox();
  QGroupBox* buildDeviationBox();
  QGroupBox* buildNodeBox();
  void connectControls();
  void connectDocument();
  void showRunningChoice();  // on fitStarted: what the running fit chooses
  // showFit's parts: the model and the fit, the trust warnings, the deviation table.
  void showFitSummary(const FitState* state, const QString& unit);
  void showTrustWarnings(const FitState* state, const QString& unit);
  void showDeviation(const FitState* state, const QString& unit);
  // syncFromDocument's parts (control_panel_spec.cpp).
  void updateSliderRange(bool hasParameter, double value);
  void narrowToUsableRange();  // on curvesChanged
  bool applyUsableRange();     // whether the range was narrowed now
  void syncR2Controls(const ModelSpec& s, const FitOptions& o, bool hasR2);
  void syncPartControls(const ModelSpec& s, const FitOptions& o, bool simple);
  // showModelSelection's parts (control_panel_models.cpp).
  void setModelTableHeaders(int folds, const QString& unit);
  void fillModelTable(const ModelSelection& ms, bool stale, const QString& unit);
  void showModelChoice(const ModelSelection& ms, bool stale, const QString& unit);
  void setDeviationRow(int row, const QString& name, const QString& axis, const DeviationStats& before,
                       const DeviationStats& after);

  Document* doc_;
  QGroupBox* fitBox_;
  QLabel* paramName_;
  QSlider* slider_;
  QDoubleSpinBox* spin_;
  QLabel* unitLabel_;
  QLabel* ratio_;
  QComboBox* rule_;  // how the cross-validated scores become a choice (spec.rule)
  QComboBox* form_;
  QComboBox* kernel_;
  QComboBox* target_;
  QComboBox* poly_;
  QDoubleSpinBox* smoothing_;
  // The rows' labels, which also say where each part came from.
  QLabel *formLabel_, *kernelLabel_, *targetLabel_, *polyLabel_, *smoothingLabel_;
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
  QTableWidget* models_;
  QLabel* modelLabel_;
  QLabel* modelNote_;
  QCheckBox* trustCheck_;
  QComboBox* trustAxis_;
  QSlider* trustPos_;
  QLabel* trustInfo_;
  double lo_ = 1.0, hi_ = 1.0e4;
  FreeParameter param_ = FreeParameter::R2;
  // What the slider range was computed for: the FitProblem and the kernel (the range is
  // the kernel's parameter's), and whether it was narrowed to the scan's usable range.
  const void* rangeFor_ = nullptr;
  Kernel rangeKernel_;
  bool rangeNarrowed_ = false;
};

}  // namespace fieldcal::ui
