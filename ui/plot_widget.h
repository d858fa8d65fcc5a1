// A small 2D plot drawn with QPainter: histogram bars and/or polylines, optional log
// axes, a vertical marker (the current value) and guides (e.g. the automatic choice),
// crosses where a scanned value failed, and a few lines of annotation. Used for the
// distortion and repeatability histograms and the objective curves of the slider's
// parameter, where a click on the plot reports its x (clickedAt) to set the parameter.
#pragma once

#include <QColor>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <QStringList>
#include <QVector>
#include <QWidget>

#include <optional>

class QFontMetrics;
class QMouseEvent;
class QPainter;

namespace fieldcal::ui {

class PlotWidget : public QWidget {
  Q_OBJECT

 public:
  struct Series {
    QString name;
    QVector<QPointF> points;  // non-finite values are skipped
    QColor color;
    Qt::PenStyle style = Qt::SolidLine;
  };
  // A labelled vertical line at x (drawn under the marker).
  struct Guide {
    double x = 0.0;
    QString label;
    QColor color;
    Qt::PenStyle style = Qt::DotLine;
  };
  struct Bars {
    QVector<double> edges;  // counts.size() + 1
    QVector<double> counts;
    QColor color;
  };

  explicit PlotWidget(QWidget* parent = nullptr);

  void setTitle(const QString& title);
  void setAxisLabels(const QString& x, const QString& y);
  void setLogX(bool on);
  void setLogY(bool on);
  void setBars(const Bars& bars);
  void setSeries(const QVector<Series>& series);
  void setMarker(std::optional<double> x, const QString& label = {});
  void setGuides(const QVector<Guide>& guides);
  // x values where the plotted quantity could not be computed (a failed fit): crosses on
  // the x axis, with `label` in the legend.
  void setFailedX(const QVector<double>& xs, const QString& label = {});
  // Clicks inside the plot emit clickedAt(x in data units); the cursor becomes a cross.
  void setClickable(bool on);
  void setNotes(const QStringList& notes);
  void setEmptyText(const QString& text);
  void clear();

  const QString& title() const { return title_; }
  const Bars& bars() const { return bars_; }
  const QVector<Series>& series() const { return series_; }
  std::optional<double> marker() const { return marker_; }
  const QStringList& notes() const { return notes_; }
  const QVector<Guide>& guides() const { return guides_; }
  const QVector<double>& failedX() const { return failedX_; }
  const QString& xLabel() const { return xLabel_; }
  const QString& yLabel() const { return yLabel_; }
  // The data x under widget position `px` as last painted (nullopt outside the plot or
  // before the first paint with data).
  std::optional<double> xAt(const QPoint& px) const;
  // The widget position of data x (as last painted), for tests that click the plot.
  std::optional<QPoint> positionOf(double x) const;

 signals:
  void clickedAt(double x);

 public:
  QSize sizeHint() const override { return {360, 220}; }
  QSize minimumSizeHint() const override { return {200, 140}; }

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;

 private:
  // Data coordinates to pixels inside the plot rectangle (log or linear per axis).
  struct Mapping {
    QRectF plot;
    double x0, x1, y0, y1;
    bool logX, logY;
    double x(double v) const;
    double y(double v) const;
  };

  bool hasData() const;
  void dataRange(double& x0, double& x1, double& y0, double& y1) const;
  void drawTitle(QPainter& p, int th) const;
  void drawGrid(QPainter& p, const Mapping& m, int th) const;
  void drawData(QPainter& p, const Mapping& m, int th) const;
  void drawFrame(QPainter& p, const QRectF& plot, int th) const;
  void drawGuides(QPainter& p, const Mapping& m, int th) const;
  void drawFailed(QPainter& p, const Mapping& m) const;
  void drawLegend(QPainter& p, const QRectF& plot, const QFontMetrics& fm) const;

  QString title_, xLabel_, yLabel_, emptyText_;
  bool logX_ = false, logY_ = false;
  Bars bars_;
  QVector<Series> series_;
  std::optional<double> marker_;
  QString markerLabel_;
  QStringList notes_;
  QVector<Guide> guides_;
  QVector<double> failedX_;
  QString failedLabel_;
  bool clickable_ = false;
  std::optional<Mapping> painted_;  // the last paint's mapping (clicks invert it)
};

}  // namespace fieldcal::ui
