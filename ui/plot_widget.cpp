#include "plot_widget.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace fieldcal::ui {

namespace {

// "Nice" linear tick positions covering [lo, hi].
QVector<double> linearTicks(double lo, double hi, int target = 5) {
  QVector<double> ticks;
  const double span = hi - lo;
  if (!(span > 0.0)) return ticks;
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  return ticks;
}

// Decades (and 2, 5 subdivisions when the range is short) in [lo, hi], lo > 0.
QVector<double> logTicks(double lo, double hi) {
  QVector<double> ticks;
  if (!(lo > 0.0) || !(hi > lo)) return ticks;
  const int d0 = static_cast<int>(std::floor(std::log10(lo)));
  const int d1 = static_cast<int>(std::ceil(std::log10(hi)));
  const bool fine = d1 - d0 <= 2;
  for (int d = d0; d <= d1; ++d) {
    for (double m : {1.0, 2.0, 5.0}) {
      if (!fine && m != 1.0) continue;
      const double v = m * std::pow(10.0, d);
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks.push_back(v);
    }
  }
  return ticks;
}

// Powers of ten from 10^3 up (and below 10^-2) as 10 with a superscript exponent, which
// stays short on a crowded log axis; everything else as plain numbers.
QString tickLabel(double v) {
  if (v > 0.0) {
    const double e = std::log10(v);
    const long n = std::lround(e);
    if (std::abs(e - static_cast<double>(n)) < 1e-9 && (n >= 3 || n <= -3)) {
      static const QString sup = QString::fromUtf8("⁰¹²³⁴⁵⁶⁷⁸⁹");
      QString out = QStringLiteral("10");
      if (n < 0) out += QChar(0x207B);
      for (QChar c : QString::number(std::abs(n))) out += sup[c.digitValue()];
      return out;
    }
  }
  return QString::number(v, 'g', 3);
}

// Where a label of width w goes beside the vertical line at x: right of it, else left of
// it, else (a narrow plot) as far inside the plot as it fits, so it is never clipped.
QRectF labelBeside(double x, const QRectF& plot, double w, double top, double h) {
  double left = x + 4;
  if (left + w > plot.right()) left = x - 4 - w;
  if (left < plot.left()) left = std::max(plot.left() + 2, plot.right() - 2 - w);
  return QRectF(left, top, w + 1, h);
}

}  // namespace

PlotWidget::PlotWidget(QWidget* parent) : QWidget(parent) {
  setAttribute(Qt::WA_OpaquePaintEvent);
  setEmptyText(tr("No data"));
}

void PlotWidget::setTitle(const QString& title) { title_ = title; update(); }
void PlotWidget::setAxisLabels(const QString& x, const QString& y) { xLabel_ = x; yLabel_ = y; update(); }
void PlotWidget::setLogX(bool on) { logX_ = on; update(); }
void PlotWidget::setLogY(bool on) { logY_ = on; update(); }
void PlotWidget::setBars(const Bars& bars) { bars_ = bars; update(); }
void PlotWidget::setSeries(const QVector<Series>& series) { series_ = series; update(); }
void PlotWidget::setMarker(std::optional<double> x, const QString& label) {
  marker_ = x;
  markerLabel_ = label;
  update();
}
void PlotWidget::setGuides(const QVector<Guide>& guides) { guides_ = guides; update(); }
void PlotWidget::setFailedX(const QVector<double>& xs, const QString& label) {
  failedX_ = xs;
  failedLabel_ = label;
  update();
}
void PlotWidget::setClickable(bool on) {
  clickable_ = on;
  setCursor(on ? Qt::CrossCursor : Qt::ArrowCursor);
}
void PlotWidget::setNotes(const QStringList& notes) { notes_ = notes; update(); }
void PlotWidget::setEmptyText(const QString& text) { emptyText_ = text; update(); }
void PlotWidget::clear() {
  bars_ = Bars{};
  series_.clear();
  marker_.reset();
  notes_.clear();
  guides_.clear();
  failedX_.clear();
  update();
}

bool PlotWidget::hasData() const {
  if (!bars_.counts.isEmpty()) return true;
  for (const Series& s : series_)
    for (const QPointF& p : s.points)
      if (std::isfinite(p.x()) && std::isfinite(p.y())) return true;
  return false;
}

void PlotWidget::dataRange(double& x0, double& x1, double& y0, double& y1) const {
  x0 = y0 = INFINITY;
  x1 = y1 = -INFINITY;
  auto take = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    if (logX_ && !(x > 0.0)) return;
    if (logY_ && !(y > 0.0)) return;
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  };
  if (!bars_.counts.isEmpty()) {
    x0 = std::min(x0, bars_.edges.front());
    x1 = std::max(x1, bars_.edges.back());
    y0 = 0.0;
    for (double c : bars_.counts) y1 = std::max(y1, c);
  }
  for (const Series& s : series_)
    for (const QPointF& p : s.points) take(p.x(), p.y());
  auto takeX = [&](double x) {
    if (!std::isfinite(x) || (logX_ && !(x > 0.0))) return;
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
  };
  if (marker_) takeX(*marker_);
  for (const Guide& g : guides_) takeX(g.x);
  for (double x : failedX_) takeX(x);
  if (!(x1 > x0)) { x0 = logX_ ? x0 / 2 : x0 - 1; x1 = logX_ ? x1 * 2 : x1 + 1; }
  if (!(y1 > y0)) { y0 = logY_ ? y0 / 2 : y0 - 1; y1 = logY_ ? y1 * 2 : y1 + 1; }
  if (logY_) { y0 /= 1.3; y1 *= 1.3; }
  else if (bars_.counts.isEmpty()) { const double pad = 0.08 * (y1 - y0); y0 -= pad; y1 += pad; }
  else y1 *= 1.1;
}

double PlotWidget::Mapping::x(double v) const {
  const double t = logX ? (std::log10(v) - std::log10(x0)) / (std::log10(x1) - std::log10(x0))
                        : (v - x0) / (x1 - x0);
  return plot.left() + t * plot.width();
}

double PlotWidget::Mapping::y(double v) const {
  const double t = logY ? (std::log10(v) - std::log10(y0)) / (std::log10(y1) - std::log10(y0))
                        : (v - y0) / (y1 - y0);
  return plot.bottom() - t * plot.height();
}

void PlotWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing, true);
  p.fillRect(rect(), palette().base());
  const QFontMetrics fm = p.fontMetrics();
  const int th = fm.height();
  drawTitle(p, th);

  const QRectF plot(th * 3.6, th * 1.8, width() - th * 4.4, height() - th * 4.4);
  if (plot.width() < 20 || plot.height() < 20) return;
  painted_.reset();
  if (!hasData()) {
    p.setPen(palette().placeholderText().color());
    p.drawText(plot, Qt::AlignCenter, emptyText_);
    return;
  }
  Mapping m{plot, 0, 0, 0, 0, logX_, logY_};
  dataRange(m.x0, m.x1, m.y0, m.y1);
  painted_ = m;
  drawGrid(p, m, th);
  p.save();
  p.setClipRect(plot.adjusted(-1, -1, 1, 1));
  drawGuides(p, m, th);
  drawData(p, m, th);
  drawFailed(p, m);
  p.restore();
  drawFrame(p, plot, th);
  drawLegend(p, plot, fm);
}

void PlotWidget::drawTitle(QPainter& p, int th) const {
  p.setPen(palette().text().color());
  QFont bold = p.font();
  bold.setBold(true);
  p.setFont(bold);
  p.drawText(QRect(0, 2, width(), th + 2), Qt::AlignHCenter | Qt::AlignVCenter, title_);
  p.setFont(font());
}

void PlotWidget::drawGrid(QPainter& p, const Mapping& m, int th) const {
  const QColor grid = palette().mid().color().lighter(130);
  const QColor axis = palette().text().color();
  const QVector<double> xt = logX_ ? logTicks(m.x0, m.x1) : linearTicks(m.x0, m.x1);
  const QVector<double> yt = logY_ ? logTicks(m.y0, m.y1) : linearTicks(m.y0, m.y1, 4);
  const QRectF& plot = m.plot;
  for (double v : xt) {
    const double x = m.x(v);
    p.setPen(QPen(grid, 0.0, Qt::DotLine));
    p.drawLine(QPointF(x, plot.top()), QPointF(x, plot.bottom()));
    p.setPen(axis);
    p.drawText(QRectF(x - 40, plot.bottom() + 2, 80, th), Qt::AlignHCenter | Qt::AlignTop, tickLabel(v));
  }
  for (double v : yt) {
    const double y = m.y(v);
    p.setPen(QPen(grid, 0.0, Qt::DotLine));
    p.drawLine(QPointF(plot.left(), y), QPointF(plot.right(), y));
    p.setPen(axis);
    p.drawText(QRectF(0, y - th / 2.0, plot.left() - 4, th), Qt::AlignRight | Qt::AlignVCenter, tickLabel(v));
  }
}

// Bars, series and the marker, clipped to the plot by the caller.
void PlotWidget::drawData(QPainter& p, const Mapping& m, int th) const {
  if (!bars_.counts.isEmpty()) {
    p.setPen(QPen(bars_.color.darker(140), 1.0));
    p.setBrush(bars_.color);
    for (int i = 0; i < bars_.counts.size() && i + 1 < bars_.edges.size(); ++i) {
      if (bars_.counts[i] <= 0) continue;
      const QRectF r(QPointF(m.x(bars_.edges[i]), m.y(bars_.counts[i])), QPointF(m.x(bars_.edges[i + 1]), m.y(0.0)));
      p.drawRect(r);
    }
  }
  p.setBrush(Qt::NoBrush);
  for (const Series& s : series_) {
    QPainterPath path;
    bool pen = false;
    for (const QPointF& pt : s.points) {
      const bool ok = std::isfinite(pt.x()) && std::isfinite(pt.y()) && (!logX_ || pt.x() > 0) &&
                      (!logY_ || pt.y() > 0);
      if (!ok) { pen = false; continue; }
      const QPointF q(m.x(pt.x()), m.y(pt.y()));
      if (pen) path.lineTo(q); else path.moveTo(q);
      pen = true;
    }
    p.setPen(QPen(s.color, 2.0, s.style));
    p.drawPath(path);
  }
  if (marker_ && std::isfinite(*marker_) && (!logX_ || *marker_ > 0.0)) {
    const QRectF& plot = m.plot;
    const double x = m.x(*marker_);
    p.setPen(QPen(QColor(200, 30, 30), 1.5, Qt::DashLine));
    p.drawLine(QPointF(x, plot.top()), QPointF(x, plot.bottom()));
    if (!markerLabel_.isEmpty()) {
      p.setPen(QColor(200, 30, 30));
      p.drawText(labelBeside(x, plot, p.fontMetrics().horizontalAdvance(markerLabel_), plot.bottom() - th - 2, th),
                 Qt::AlignLeft | Qt::AlignVCenter, markerLabel_);
    }
  }
}

// The guides: a labelled vertical line each. Labels go in the row above the marker's
// (the legend holds the top right); a label that would sit on the marker's line or on an
// earlier guide's label is left out (the line is still drawn).
void PlotWidget::drawGuides(QPainter& p, const Mapping& m, int th) const {
  QVector<double> taken;
  if (marker_ && std::isfinite(*marker_) && (!logX_ || *marker_ > 0.0)) taken.push_back(m.x(*marker_));
  for (const Guide& g : guides_) {
    if (!std::isfinite(g.x) || (logX_ && !(g.x > 0.0))) continue;
    const double x = m.x(g.x);
    p.setPen(QPen(g.color, 1.5, g.style));
    p.drawLine(QPointF(x, m.plot.top()), QPointF(x, m.plot.bottom()));
    const bool crowded = std::any_of(taken.begin(), taken.end(), [&](double t) { return std::abs(t - x) < 10.0; });
    if (g.label.isEmpty() || crowded) continue;
    taken.push_back(x);
    p.drawText(labelBeside(x, m.plot, p.fontMetrics().horizontalAdvance(g.label), m.plot.bottom() - 2 * th - 4, th),
               Qt::AlignLeft | Qt::AlignVCenter, g.label);
  }
}

// A cross on the x axis at every value whose fit failed.
void PlotWidget::drawFailed(QPainter& p, const Mapping& m) const {
  p.setPen(QPen(QColor(190, 20, 20), 2.0));
  const double y = m.plot.bottom() - 6;
  for (double v : failedX_) {
    if (!std::isfinite(v) || (logX_ && !(v > 0.0))) continue;
    const double x = m.x(v);
    p.drawLine(QPointF(x - 4, y - 4), QPointF(x + 4, y + 4));
    p.drawLine(QPointF(x - 4, y + 4), QPointF(x + 4, y - 4));
  }
}

std::optional<double> PlotWidget::xAt(const QPoint& px) const {
  if (!painted_ || !painted_->plot.adjusted(-2, -2, 2, 2).contains(px)) return std::nullopt;
  const Mapping& m = *painted_;
  const double t = std::clamp((px.x() - m.plot.left()) / m.plot.width(), 0.0, 1.0);
  return m.logX ? std::pow(10.0, std::log10(m.x0) + t * (std::log10(m.x1) - std::log10(m.x0)))
                : m.x0 + t * (m.x1 - m.x0);
}

std::optional<QPoint> PlotWidget::positionOf(double x) const {
  if (!painted_ || !std::isfinite(x) || (painted_->logX && !(x > 0.0))) return std::nullopt;
  return QPoint(static_cast<int>(std::lround(painted_->x(x))), static_cast<int>(std::lround(painted_->plot.center().y())));
}

void PlotWidget::mousePressEvent(QMouseEvent* event) {
  if (clickable_ && event->button() == Qt::LeftButton) {
    if (const auto x = xAt(event->pos())) {
      emit clickedAt(*x);
      event->accept();
      return;
    }
  }
  QWidget::mousePressEvent(event);
}

void PlotWidget::drawFrame(QPainter& p, const QRectF& plot, int th) const {
  p.setPen(palette().text().color());
  p.setBrush(Qt::NoBrush);
  p.drawRect(plot);
  p.drawText(QRectF(plot.left(), plot.bottom() + th + 2, plot.width(), th + 2), Qt::AlignHCenter, xLabel_);
  p.save();
  p.translate(2, plot.center().y());
  p.rotate(-90);
  p.drawText(QRectF(-plot.height() / 2, 0, plot.height(), th), Qt::AlignHCenter | Qt::AlignTop, yLabel_);
  p.restore();
}

// The series' names and the notes, top right inside the frame.
void PlotWidget::drawLegend(QPainter& p, const QRectF& plot, const QFontMetrics& fm) const {
  const QColor axis = palette().text().color();
  const int th = fm.height();
  int y = static_cast<int>(plot.top()) + 4;
  for (const Series& s : series_) {
    if (s.name.isEmpty()) continue;
    const int w = fm.horizontalAdvance(s.name) + 28;
    const int x = static_cast<int>(plot.right()) - w - 4;
    p.setPen(QPen(s.color, 2.0, s.style));
    p.drawLine(x, y + th / 2, x + 20, y + th / 2);
    p.setPen(axis);
    p.drawText(x + 24, y, w, th, Qt::AlignLeft | Qt::AlignVCenter, s.name);
    y += th;
  }
  if (!failedX_.isEmpty() && !failedLabel_.isEmpty()) {
    const int w = fm.horizontalAdvance(failedLabel_) + 28;
    const int x = static_cast<int>(plot.right()) - w - 4;
    p.setPen(QPen(QColor(190, 20, 20), 2.0));
    p.drawLine(x + 6, y + th / 2 - 4, x + 14, y + th / 2 + 4);
    p.drawLine(x + 6, y + th / 2 + 4, x + 14, y + th / 2 - 4);
    p.setPen(axis);
    p.drawText(x + 24, y, w, th, Qt::AlignLeft | Qt::AlignVCenter, failedLabel_);
    y += th;
  }
  for (const QString& line : notes_) {
    const int w = fm.horizontalAdvance(line) + 6;
    const QRect r(static_cast<int>(plot.right()) - w - 4, y, w, th);
    p.fillRect(r, QColor(255, 255, 255, 200));
    p.setPen(axis);
    p.drawText(r, Qt::AlignRight | Qt::AlignVCenter, line);
    y += th;
  }
}

}  // namespace fieldcal::ui
