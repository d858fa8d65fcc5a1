// A small 2D plot drawn with QPainter: histogram bars and/or polylines, optional log
// axes, a vertical marker and a few lines of annotation. Used for the distortion and
// repeatability histograms and the R^2 objective curve.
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
  void setNotes(const QStringList& notes);
  void setEmptyText(const QString& text);
  void clear();

  const QString& title() const { return title_; }
  const Bars& bars() const { return bars_; }
  const QVector<Series>& series() const { return series_; }
  std::optional<double> marker() const { return marker_; }
  const QStringList& notes() const { return notes_; }

  QSize sizeHint() const override { return {360, 220}; }
  QSize minimumSizeHint() const override { return {200, 140}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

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
  void drawLegend(QPainter& p, const QRectF& plot, const QFontMetrics& fm) const;

  QString title_, xLabel_, yLabel_, emptyText_;
  bool logX_ = false, logY_ = false;
  Bars bars_;
  QVector<Series> series_;
  std::optional<double> marker_;
  QString markerLabel_;
  QStringList notes_;
};

}  // namespace fieldcal::ui
