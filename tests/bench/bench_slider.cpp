// Issue 13, item 5 ("slider to frame in one frame"): the time from a step of the R^2
// slider to the repainted 3D view, in the real main window on the bundled sample site
// (resources/samples/ac, 144 nodes), split into its parts. A benchmark, not a test: it
// prints medians and 90th percentiles (a table, or JSON with --json) and checks nothing.
//
//   xvfb-run -a -s "-screen 0 1280x1024x24" build-ui/tests/bench/fieldcal_bench_slider [--steps N] [--json]
//
// Per step, on one clock (steady_clock):
//   t0        the slider's value is set (valueChanged -> Document::setR2 -> fit off the GUI thread)
//   received  the fit's result reached the view (DistortionView::fitTiming)
//   updated   the view's VTK data were updated (DistortionView::fitTiming)
//   rendering the render window's Render() started and returned (vtkCommand::Start/EndEvent),
//             the first render that ended after `updated`
//   shown     the window was composed with that render (QOpenGLWidget::frameSwapped)
// and, between t0 and shown, the time spent drawing pixels: inside Render() or inside the
// window's repaints (QEvent::UpdateRequest: Qt paints the widgets and llvmpipe composes
// the window); llvmpipe finishes a render's rasterisation lazily, often in the next
// composition, so only their sum is the rasterisation's cost.
// A fit's render is the view's interactive one (no multisampling); --still also waits,
// after each step, for the full-quality render the view makes once the slider stops
// (DistortionView::kStillDelayMs) and times it.
// --drag <ms> instead sets the slider every <ms> without waiting and prints how many fits
// reached the view and how many renders and frames they cost (coalescing). --hide,
// --multisamples (the window's setting, which the still renders use) and --fxaa are for
// finding what the render's time goes to. FIELDCAL_BENCH_TRACE=1 prints each step's
// events, and which widgets were laid out and painted in each of the window's repaints
// (to find who asks for one).
// The worker's fit and track evaluation are timed by the document (FitState::elapsedMs);
// their split is measured by running the same core calls again, after the step, with
// the same request (document.cpp's runFit, copied: see replayFit).
#include <QApplication>
#include <QCommandLineParser>
#include <QEvent>
#include <QEventLoop>
#include <QSlider>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "control_panel.h"
#include "distortion_view.h"
#include "document.h"
#include "fieldcal/quality/evaluate.h"
#include "fieldcal/quality/reading_quality.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/select/recommended_fit.h"
#include "main_window.h"

using namespace fieldcal;
using namespace fieldcal::ui;

namespace {

qint64 nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double ms(qint64 ns) { return static_cast<double>(ns) / 1e6; }

// The render window's renders, as the view's VTK pipeline reports them.
struct RenderLog {
  std::vector<std::pair<qint64, qint64>> renders;  // (StartEvent, EndEvent)
  qint64 start = 0;
  static void onEvent(vtkObject*, unsigned long event, void* self, void*) {
    auto* log = static_cast<RenderLog*>(self);
    if (event == vtkCommand::StartEvent) log->start = nowNs();
    else log->renders.emplace_back(log->start, nowNs());
  }
};

// The worker's two parts timed again on the GUI thread with the same inputs: core
// recommendFit, then the corrector, trust flags, evaluation and corrected tracks exactly
// as document.cpp's runFit does them.
std::pair<double, double> replayFit(const Document& doc, const ModelSpec& request) {
  RecommendOptions o;
  o.tracks = request.method == R2Method::Tracks ? doc.tracks() : nullptr;
  o.computeLoocv = request.method != R2Method::Fixed;
  o.units = doc.unitName().toStdString();
  const qint64 a = nowNs();
  const RecommendedFit rec = recommendFit(*doc.problem(), request, o);
  const qint64 b = nowNs();
  const Corrector corrector(rec.fit.model);
  const TrustEstimator trust(corrector);
  std::size_t flags = 0;
  for (const Eigen::Vector3d& p : doc.problem()->measured()) flags += trust.assess(p.data()).fold ? 1 : 0;
  if (const TrackSet* tracks = doc.tracks()) {
    for (const Track& t : tracks->tracks)
      for (const TrackSample& s : t.samples) flags += trust.assess(s.meas.data()).fold ? 1 : 0;
    const TrackEvaluation e = evaluateTracks(&corrector, *tracks);
    std::vector<Eigen::Vector3d> corrected;
    for (const Track& t : tracks->tracks)
      for (const TrackSample& s : t.samples) corrected.push_back(corrector.correct(s.meas));
    flags += corrected.size() + e.lines.size();
  }
  const qint64 c = nowNs();
  if (flags == std::size_t(-1)) std::puts("");  // keeps the work observable
  return {ms(b - a), ms(c - b)};
}

struct Stats {
  double median = 0, p90 = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * double(v.size() - 1) + 0.5))]; };
  s.median = at(0.5);
  s.p90 = at(0.9);
  return s;
}

// The parts in the order they happen, with what each one spans.
const std::vector<std::pair<std::string, std::string>> kParts = {
    {"fit", "core recommendFit (replayed, same request)"},
    {"eval", "corrector, trust flags, evaluation, corrected tracks (replayed)"},
    {"worker", "fit + eval on the pool thread (FitState::elapsedMs)"},
    {"queue", "the rest of slider -> view: slots, thread hop, event queue"},
    {"scene", "the view updates its VTK data"},
    {"slots", "scene updated -> Render() starts (other widgets' slots, event loop)"},
    {"vtk_render", "inside the render window's Render(): rasterisation (Start/EndEvent)"},
    {"present", "Render() returned -> window composed on screen (frameSwapped)"},
    {"total", "slider value set -> window composed with the new render"},
    {"drawing", "of total: in Render() or in the window's repaints (Qt paints, composes)"},
    {"not_raster", "total - drawing: everything but drawing pixels"},
    {"renders", "Render() calls from the step until the document is idle (count)"},
    {"frames", "windows composed from the step until the document is idle (count)"},
    {"still", "with --still: the full-quality render after the slider stopped, Render() -> composed"},
};

// The window's compositions, as QOpenGLWidget::frameSwapped reports them.
struct FrameLog {
  std::vector<qint64> swaps;
};

// The top-level windows' repaints (QEvent::UpdateRequest: the widgets paint into the
// backing store, which llvmpipe composes with the 3D view's texture), timed as the
// application delivers them.
std::vector<std::pair<qint64, qint64>> gRepaints;
DistortionView* gView = nullptr;  // the window's, for the report
// With FIELDCAL_BENCH_TRACE: the widgets painted in each repaint, to find who asks for one.
std::vector<std::pair<qint64, std::string>> gPainted;
const bool gTrace = qEnvironmentVariableIsSet("FIELDCAL_BENCH_TRACE");

class BenchApp : public QApplication {
 public:
  using QApplication::QApplication;
  bool notify(QObject* receiver, QEvent* event) override {
    const auto t = event->type();
    if (gTrace && receiver->isWidgetType() &&
        (t == QEvent::Paint || t == QEvent::LayoutRequest || t == QEvent::Resize || t == QEvent::Move ||
         t == QEvent::Show || t == QEvent::Hide || t == QEvent::UpdateRequest || t == QEvent::StatusTip))
      gPainted.emplace_back(nowNs(), std::to_string(int(t)) + " " + receiver->metaObject()->className() +
                                         std::string(":") + receiver->objectName().toStdString());
    if (event->type() != QEvent::UpdateRequest || !receiver->isWidgetType() ||
        !static_cast<QWidget*>(receiver)->isWindow())
      return QApplication::notify(receiver, event);
    const qint64 start = nowNs();
    const bool done = QApplication::notify(receiver, event);
    gRepaints.emplace_back(start, nowNs());
    return done;
  }
};

// The time within [from, to] covered by any of the intervals (a render inside a repaint
// counts once).
double coveredMs(std::vector<std::pair<qint64, qint64>> spans, qint64 from, qint64 to) {
  std::sort(spans.begin(), spans.end());
  qint64 covered = 0, reached = from;
  for (auto [a, b] : spans) {
    a = std::max(a, reached);
    b = std::min(b, to);
    if (b > a) {
      covered += b - a;
      reached = b;
    }
  }
  return ms(covered);
}

// The view's full-quality render once the slider has stopped (DistortionView::kStillDelayMs
// after the last fit): from its Render() to the window composed with it, in ms; -1 if none.
double stillRender(DistortionView* view, RenderLog& log, FrameLog& frames) {
  const std::size_t renders = log.renders.size();
  QEventLoop loop;
  QTimer::singleShot(DistortionView::kStillDelayMs + 400, &loop, &QEventLoop::quit);
  loop.exec();
  if (view->stillRenderPending() || log.renders.size() <= renders) return -1;
  const auto [start, end] = log.renders[renders];
  for (qint64 f : frames.swaps)
    if (f >= end) return ms(f - start);
  return -1;
}

// One slider step; false when it timed out. Adds its parts to `parts`.
bool step(MainWindow& w, RenderLog& log, FrameLog& frames, int position, bool still,
          std::map<std::string, std::vector<double>>& parts) {
  DistortionView* view = w.view();
  Document* doc = w.document();
  log.renders.clear();
  frames.swaps.clear();
  gRepaints.clear();
  gPainted.clear();
  qint64 shown = 0;
  QEventLoop loop;
  QTimer timeout;
  timeout.setSingleShot(true);
  QObject::connect(&timeout, &QTimer::timeout, &loop, &QEventLoop::quit);
  // Done when a composed frame follows a render of the new fit's data.
  auto done = QObject::connect(view, &QOpenGLWidget::frameSwapped, &loop, [&] {
    const auto& t = view->fitTiming();
    if (shown || t.generation != doc->generation() || t.sceneUpdated == 0) return;
    for (const auto& r : log.renders)
      if (r.second >= t.sceneUpdated) {
        shown = frames.swaps.back();
        loop.quit();
        return;
      }
  });
  const quint64 before = doc->generation();
  const qint64 t0 = nowNs();
  timeout.start(10000);
  w.controlPanel()->r2Slider()->setValue(position);
  if (doc->generation() == before) {
    QObject::disconnect(done);
    return false;  // the slider was already there: no fit asked
  }
  loop.exec();
  QObject::disconnect(done);
  if (!shown) return false;
  doc->waitForIdle(10000);
  QTimer::singleShot(50, &loop, &QEventLoop::quit);  // let what the fit started settle
  loop.exec();
  const auto& t = view->fitTiming();
  const auto state = doc->fitState();
  std::pair<qint64, qint64> render{0, 0};
  for (const auto& r : log.renders)
    if (r.second >= t.sceneUpdated) {
      render = r;
      break;
    }
  const auto [fit, eval] = replayFit(*doc, state->request);
  const double total = ms(shown - t0), inRender = ms(render.second - render.first), present = ms(shown - render.second);
  if (qEnvironmentVariableIsSet("FIELDCAL_BENCH_TRACE")) {  // each step's events, ms from t0
    std::fprintf(stderr, "received %.1f updated %.1f", ms(t.received - t0), ms(t.sceneUpdated - t0));
    for (const auto& r : log.renders) std::fprintf(stderr, " render %.1f-%.1f", ms(r.first - t0), ms(r.second - t0));
    for (qint64 f : frames.swaps) std::fprintf(stderr, " frame %.1f", ms(f - t0));
    for (const auto& r : gRepaints) std::fprintf(stderr, " repaint %.1f-%.1f", ms(r.first - t0), ms(r.second - t0));
    std::fprintf(stderr, "\n");
    for (const auto& [at, who] : gPainted) std::fprintf(stderr, "  paint %.1f %s\n", ms(at - t0), who.c_str());
  }
  parts["fit"].push_back(fit);
  parts["eval"].push_back(eval);
  parts["worker"].push_back(state->elapsedMs);
  parts["queue"].push_back(ms(t.received - t0) - state->elapsedMs);
  parts["scene"].push_back(ms(t.sceneUpdated - t.received));
  parts["slots"].push_back(ms(render.first - t.sceneUpdated));
  parts["vtk_render"].push_back(inRender);
  parts["present"].push_back(present);
  parts["total"].push_back(total);
  auto drawing = gRepaints;
  drawing.insert(drawing.end(), log.renders.begin(), log.renders.end());
  const double drawn = coveredMs(drawing, t0, shown);
  parts["drawing"].push_back(drawn);
  parts["not_raster"].push_back(total - drawn);
  parts["renders"].push_back(static_cast<double>(log.renders.size()));
  parts["frames"].push_back(static_cast<double>(frames.swaps.size()));
  if (still) parts["still"].push_back(stillRender(view, log, frames));
  return true;
}

// Slider positions set every `intervalMs` without waiting for the frames, as a fast drag
// does: how many fits reach the view, and how many renders and frames they cost.
void drag(MainWindow& w, RenderLog& log, FrameLog& frames, int steps, int intervalMs, int lo, int hi) {
  log.renders.clear();
  frames.swaps.clear();
  int fitsShown = 0;
  auto counted = QObject::connect(w.document(), &Document::fitFinished, [&] { ++fitsShown; });
  QEventLoop loop;
  QTimer ticks;
  int i = 0;
  QObject::connect(&ticks, &QTimer::timeout, &loop, [&] {
    if (i == steps) {
      ticks.stop();
      loop.quit();
      return;
    }
    w.controlPanel()->r2Slider()->setValue(lo + (hi - lo) * i++ / std::max(1, steps));
  });
  const qint64 t0 = nowNs();
  ticks.start(intervalMs);
  loop.exec();
  w.document()->waitForIdle(20000);
  QTimer::singleShot(100, &loop, &QEventLoop::quit);
  loop.exec();
  QObject::disconnect(counted);
  std::printf("{\"drag_steps\": %d, \"interval_ms\": %d, \"fits_shown\": %d, \"dropped\": %d, \"renders\": %zu, "
              "\"frames\": %zu, \"wall_ms\": %.1f}\n",
              steps, intervalMs, fitsShown, w.document()->droppedResults(), log.renders.size(), frames.swaps.size(),
              ms(nowNs() - t0));
}

// Four changes of the view in one turn of the event loop (two layers off and on again):
// how many renders they cost (the view coalesces them into one).
std::size_t burstRenders(MainWindow& w, RenderLog& log) {
  log.renders.clear();
  for (DistortionView::Layer l : {DistortionView::Axes, DistortionView::TrueLattice}) {
    w.view()->setLayerVisible(l, false);
    w.view()->setLayerVisible(l, true);
  }
  QEventLoop loop;
  QTimer::singleShot(200, &loop, &QEventLoop::quit);
  loop.exec();
  return log.renders.size();
}

void printTable(const std::map<std::string, std::vector<double>>& parts, int steps, int multisamples,
                std::size_t burst) {
  const int* size = gView->vtkWindow()->GetSize();
  std::printf("slider step -> repainted 3D view, sample site ac (144 nodes), %d steps, view %dx%d px, "
              "%d multisamples at rest (none while the slider moves)\n",
              steps, size[0], size[1], multisamples);
  std::printf("%-11s %10s %10s  %s\n", "part", "median ms", "p90 ms", "spans");
  for (const auto& [name, what] : kParts) {
    if (!parts.count(name)) continue;
    const Stats s = stats(parts.at(name));
    std::printf("%-11s %10.2f %10.2f  %s\n", name.c_str(), s.median, s.p90, what.c_str());
  }
  std::printf("renders for 4 view changes in one event-loop turn: %zu\n", burst);
}

void printJson(const std::map<std::string, std::vector<double>>& parts, int steps, int nodes, int multisamples,
               std::size_t burst) {
  const int* size = gView->vtkWindow()->GetSize();
  std::printf("{\"nodes\": %d, \"steps\": %d, \"multisamples\": %d, \"view_px\": [%d, %d], \"burst_renders\": %zu",
              nodes, steps, multisamples, size[0], size[1], burst);
  for (const auto& [name, what] : kParts) {
    if (!parts.count(name)) continue;
    const Stats s = stats(parts.at(name));
    std::printf(", \"%s\": {\"median_ms\": %.4f, \"p90_ms\": %.4f}", name.c_str(), s.median, s.p90);
  }
  std::printf("}\n");
}

}  // namespace

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  BenchApp app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("fieldcal-bench-slider"));
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("R^2 slider step -> repainted 3D view, by part"));
  parser.addHelpOption();
  const QCommandLineOption stepsOpt(QStringLiteral("steps"), QStringLiteral("slider positions (default 50)"),
                                    QStringLiteral("n"), QStringLiteral("50"));
  const QCommandLineOption jsonOpt(QStringLiteral("json"), QStringLiteral("print JSON"));
  const QCommandLineOption dragOpt(QStringLiteral("drag"),
                                   QStringLiteral("instead: set the slider every <ms> without waiting, print counts"),
                                   QStringLiteral("ms"));
  // For finding what the render's time goes to: layers off, another multisampling.
  const QCommandLineOption hideOpt(QStringLiteral("hide"), QStringLiteral("layers to hide (kLayerKeys, comma-separated)"),
                                   QStringLiteral("keys"));
  const QCommandLineOption samplesOpt(QStringLiteral("multisamples"),
                                      QStringLiteral("the render window's multisamples (default: VTK's)"), QStringLiteral("n"));
  const QCommandLineOption fxaaOpt(QStringLiteral("fxaa"), QStringLiteral("the renderer's FXAA on (1) or off (0)"),
                                   QStringLiteral("0|1"));
  const QCommandLineOption stillOpt(QStringLiteral("still"),
                                    QStringLiteral("after each step, wait for the view's full-quality render and time it"));
  parser.addOption(fxaaOpt);
  parser.addOption(stillOpt);
  parser.addOption(stepsOpt);
  parser.addOption(jsonOpt);
  parser.addOption(dragOpt);
  parser.addOption(hideOpt);
  parser.addOption(samplesOpt);
  parser.process(app);
  const int steps = std::max(1, parser.value(stepsOpt).toInt());

  MainWindow w;
  w.setInteractive(false);
  w.setPersistSettings(false);
  w.resize(1280, 860);
  w.show();
  if (!w.openSample(QStringLiteral("ac")) || !w.document()->waitForIdle(60000)) {
    std::fprintf(stderr, "cannot open the sample site: %s\n", qPrintable(w.lastError()));
    return 1;
  }
  for (const QString& key : parser.value(hideOpt).split(QLatin1Char(','), Qt::SkipEmptyParts))
    if (!w.setLayerByName(key, false)) std::fprintf(stderr, "unknown layer %s\n", qPrintable(key));
  if (parser.isSet(samplesOpt)) w.view()->vtkWindow()->SetMultiSamples(parser.value(samplesOpt).toInt());
  if (parser.isSet(fxaaOpt)) w.view()->renderer()->SetUseFXAA(parser.value(fxaaOpt).toInt() != 0);
  QEventLoop settle;
  QTimer::singleShot(500, &settle, &QEventLoop::quit);  // first frames, the curves
  settle.exec();

  gView = w.view();
  RenderLog log;
  auto observer = vtkSmartPointer<vtkCallbackCommand>::New();
  observer->SetClientData(&log);
  observer->SetCallback(&RenderLog::onEvent);
  w.view()->vtkWindow()->AddObserver(vtkCommand::StartEvent, observer);
  w.view()->vtkWindow()->AddObserver(vtkCommand::EndEvent, observer);
  FrameLog frames;
  QObject::connect(w.view(), &QOpenGLWidget::frameSwapped, [&frames] { frames.swaps.push_back(nowNs()); });

  // Positions over the middle of the slider's range, each new: the way a user drags it.
  QSlider* slider = w.controlPanel()->r2Slider();
  const int lo = slider->minimum() + (slider->maximum() - slider->minimum()) / 5;
  const int hi = slider->maximum() - (slider->maximum() - slider->minimum()) / 5;
  if (parser.isSet(dragOpt)) {
    drag(w, log, frames, steps, std::max(1, parser.value(dragOpt).toInt()), lo, hi);
    return 0;
  }
  const std::size_t burst = burstRenders(w, log);
  std::map<std::string, std::vector<double>> parts;
  int done = 0;
  for (int i = 0; i < steps; ++i) {
    const int pos = lo + (hi - lo) * (i % 2 ? steps - i : i) / std::max(1, steps);
    if (step(w, log, frames, pos == slider->value() ? pos + 1 : pos, parser.isSet(stillOpt), parts)) ++done;
    else std::fprintf(stderr, "step %d (slider %d) timed out or asked no fit\n", i, pos);
  }
  if (done == 0) return 1;
  const int nodes = static_cast<int>(w.document()->snapshot()->nodes.size());
  const int samples = w.view()->vtkWindow()->GetMultiSamples();
  if (parser.isSet(jsonOpt)) printJson(parts, done, nodes, samples, burst);
  else printTable(parts, done, samples, burst);
  return 0;
}
