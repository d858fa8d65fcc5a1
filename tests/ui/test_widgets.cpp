// Widgets under Xvfb: the R^2 slider drives a refit and the deviation readout follows;
// the main window refuses bad input without losing the session; compare mode shows the
// repeatability plot; picking a node reports it; settings and the session persist; the
// sample menu opens every bundled site; the app's --screenshot works headless. (The
// model's controls: test_model_controls.)
#include <cmath>
#include <QtTest>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QSettings>
#include <QTimer>
#include <QProcess>
#include <QPushButton>
#include <QSlider>
#include <QSurfaceFormat>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkActor.h>
#include <vtkDataArray.h>
#include <vtkGlyph3D.h>
#include <vtkMapper.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>

#include <memory>

#include "control_panel.h"
#include "distortion_view.h"
#include "document.h"
#include "fieldcal/base/rotation.h"
#include "main_window.h"
#include "plot_panel.h"
#include "plot_widget.h"
#include "test_sessions.h"
#include "test_support.h"
#include "window_grab.h"

using namespace fieldcal;
using namespace fieldcal::ui;
using test::openTestSite;

// Answers the next modal message box with `button` (polling, so the test never hangs
// when no box appears); returns the text the box showed through *text.
void answerNextMessageBox(QMessageBox::StandardButton button, QString* text, bool* seen) {
  auto* timer = new QTimer;
  auto tries = std::make_shared<int>(0);
  QObject::connect(timer, &QTimer::timeout, [=] {
    if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
      *seen = true;
      *text = box->text();
      box->button(button)->click();
      timer->stop();
      timer->deleteLater();
    } else if (++*tries > 100) {
      timer->stop();
      timer->deleteLater();
    }
  });
  timer->start(30);
}

class TestWidgets : public QObject {
  Q_OBJECT


 private slots:
  void sliderRefitsAndUpdatesDeviation() {
    Document doc;
    ControlPanel panel(&doc);
    panel.show();
    QString error;
    QVERIFY(doc.openSnapshot(test::dataFile("snapshot.csv"), &error));
    QVERIFY(doc.openTracks(test::dataFile("tracks.csv"), &error));
    QVERIFY(doc.waitForIdle(20000));
    QTableWidget* table = panel.deviationTable();
    QCOMPARE(table->rowCount(), int(doc.tracks()->tracks.size()) + 1);

    QSignalSpy fits(&doc, &Document::fitFinished);
    const QString before = panel.overallLabel()->text();
    panel.r2Slider()->setValue(40);  // small R^2: a visibly different fit
    QVERIFY(fits.wait(10000));
    QVERIFY(doc.waitForIdle());
    const double r2 = panel.sliderToR2(40);
    QCOMPARE(doc.options().r2, r2);
    QCOMPARE(doc.spec().r2.origin, PartOrigin::User);
    QCOMPARE(doc.spec().method, R2Method::Fixed);
    QCOMPARE(doc.fitState()->options.r2, r2);
    QVERIFY(std::abs(panel.r2SpinBox()->value() - r2) <= 1e-4 * r2 + 1e-4);
    const auto& ev = *doc.fitState()->evaluation;
    const int last = table->rowCount() - 1;
    QCOMPARE(table->item(last, 0)->text(), QStringLiteral("overall"));
    QCOMPARE(table->item(last, 3)->text(), QString::number(ev.after.max, 'f', 2));
    QCOMPARE(table->item(0, 3)->text(), QString::number(ev.lines[0].after.max, 'f', 2));
    QVERIFY(panel.overallLabel()->text() != before);
    QVERIFY(panel.overallLabel()->text().contains(QString::number(ev.after.max, 'f', 2)));

    // The keyboard drives it too (PageUp: one twentieth of the range).
    const int before2 = panel.r2Slider()->value();
    panel.r2Slider()->setFocus();
    QTest::keyClick(panel.r2Slider(), Qt::Key_PageUp);
    QCOMPARE(panel.r2Slider()->value(), before2 + ControlPanel::kSliderSteps / 20);
    QVERIFY(doc.waitForIdle());
    QCOMPARE(doc.fitState()->options.r2, panel.sliderToR2(before2 + ControlPanel::kSliderSteps / 20));

    // Slider and spin box agree both ways, on the log scale.
    QCOMPARE(panel.r2ToSlider(panel.sliderToR2(777)), 777);
    panel.r2SpinBox()->setValue(900.0);
    QVERIFY(doc.waitForIdle());
    QCOMPARE(doc.fitState()->options.r2, 900.0);
    QCOMPARE(panel.r2Slider()->value(), panel.r2ToSlider(900.0));

    // The automatic buttons ask the core to choose R^2.
    QTest::mouseClick(panel.methodButton(R2Method::Franke), Qt::LeftButton);
    QCOMPARE(doc.spec().method, R2Method::Franke);
    QVERIFY(doc.waitForIdle());
    QCOMPARE(doc.options().r2, frankeR2(*doc.problem()));
    QVERIFY2(panel.selectionLabel()->text().contains(QStringLiteral("franke")), qPrintable(panel.selectionLabel()->text()));
  }

  void sampleMenuOpensEveryBundledSite() {
    MainWindow w;
    w.setInteractive(false);
    w.setPersistSettings(false);
    w.show();
    QMenu* menu = w.sampleMenu();
    QVERIFY(menu);
    for (const char* name : {"ac", "dc", "ac-repeat", "fob-desk-left", "anser-duplo-standard", "fob-freezer-right"}) {
      auto* a = menu->findChild<QAction*>(QStringLiteral("sample_") + QLatin1String(name));
      QVERIFY2(a, name);
      if (!a->isEnabled()) QSKIP("bundled samples not present");
      a->trigger();
      QVERIFY2(w.document()->hasSnapshot(), qPrintable(w.lastError()));
      QVERIFY(w.document()->snapshotPath().endsWith(QLatin1String(name) + QStringLiteral("/snapshot.csv")));
      // The simulated sites open with their tracks, the measured sets have none.
      const bool measured = w.document()->snapshotPath().contains(QStringLiteral("/measured/"));
      QCOMPARE(w.document()->tracks() != nullptr, !measured);
      QVERIFY(w.document()->waitForIdle(30000));
      QVERIFY2(w.document()->fitState()->ok(), qPrintable(w.document()->fitState()->error));
    }
  }

  void trustMapControlsTheLayerAndShowsTheCoreSlice() {
    MainWindow w;
    w.setInteractive(false);
    w.setPersistSettings(false);
    w.show();
    openTestSite(w);
    DistortionView* view = w.view();
    ControlPanel* panel = w.controlPanel();
    QVERIFY(!view->layerVisible(DistortionView::TrustMap));  // off by default
    QVERIFY(!w.layerAction(DistortionView::TrustMap)->isChecked());
    QVERIFY(!view->trustSurfaceActor()->GetVisibility());
    // The panel's checkbox and the View menu's toggle are one switch.
    panel->trustCheckBox()->setChecked(true);
    QVERIFY(w.document()->trustMapEnabled());
    QVERIFY(w.layerAction(DistortionView::TrustMap)->isChecked());
    QVERIFY(view->layerVisible(DistortionView::TrustMap));
    QVERIFY(w.document()->waitForIdle());
    auto map = w.document()->trustMap();
    QVERIFY(map && map->ok());
    view->renderImage();
    QVERIFY(view->trustSurfaceActor()->GetVisibility());
    QVERIFY(view->trustBar()->GetVisibility());
    QVERIFY(view->trustHullActor()->GetVisibility());  // the padded slice crosses the hull
    QVERIFY(!view->trustFoldActor()->GetVisibility());  // no folds at this site
    // The drawn scalars are the core's estimated errors.
    auto* pd = vtkPolyData::SafeDownCast(view->trustSurfaceActor()->GetMapper()->GetInput());
    QVERIFY(pd);
    vtkDataArray* err = pd->GetPointData()->GetScalars();
    QCOMPARE(err->GetNumberOfTuples(), vtkIdType(map->slice->estimatedError.size()));
    for (std::size_t i = 0; i < map->slice->estimatedError.size(); i += 7)
      QCOMPARE(err->GetTuple1(vtkIdType(i)), map->slice->estimatedError[i]);
    const QString info = panel->trustMapLabel()->text();
    QVERIFY2(info.contains(QStringLiteral("RMS %1").arg(QString::number(map->errors->rms(), 'g', 3))), qPrintable(info));
    QVERIFY2(info.contains(QStringLiteral("outside the nodes' hull")), qPrintable(info));
    // Axis and position controls move the slice.
    panel->trustAxisBox()->setCurrentIndex(0);
    panel->trustSlider()->setValue(20);
    QVERIFY(w.document()->waitForIdle());
    QCOMPARE(w.document()->trustMap()->slice->spec.axis, 0);
    QCOMPARE(w.document()->trustFraction(), 0.2);
    // Hiding it by name (as --hide does) unchecks the panel too.
    QVERIFY(w.setLayerByName(QStringLiteral("trust"), false));
    QVERIFY(!w.document()->trustMapEnabled());
    QVERIFY(!panel->trustCheckBox()->isChecked());
    view->renderImage();
    QVERIFY(!view->trustSurfaceActor()->GetVisibility());
  }

  void orientationGlyphLayer() {
    MainWindow w;
    w.setInteractive(false);
    w.setPersistSettings(false);
    w.show();
    openTestSite(w);  // no orientations: nothing to show even when on
    QVERIFY(!w.view()->layerVisible(DistortionView::OrientationErrors));
    QVERIFY(w.setLayerByName(QStringLiteral("orientation"), true));
    QVERIFY(w.view()->layerVisible(DistortionView::OrientationErrors));
    QVERIFY(!w.view()->orientationActor()->GetVisibility());
    const QString sample = QStringLiteral(FIELDCAL_UI_TEST_DATA "/../../../resources/samples/ac/snapshot.csv");
    if (!QFileInfo::exists(sample)) QSKIP("bundled sample site not present");
    QVERIFY(w.openSnapshotFile(sample, false));
    QVERIFY(w.document()->waitForIdle(30000));
    QVERIFY(w.document()->snapshot()->hasOrientation());
    w.view()->renderImage();
    QVERIFY(w.view()->orientationActor()->GetVisibility());
    QVERIFY(w.view()->orientationBar()->GetVisibility());
    auto* input = vtkPolyData::SafeDownCast(w.view()->orientationGlyphs()->GetInput());
    QVERIFY(input);
    QCOMPARE(input->GetNumberOfPoints(), vtkIdType(w.document()->snapshot()->nodes.size()));
    const SnapshotNode& n = w.document()->snapshot()->nodes[10];
    QVERIFY(std::abs(input->GetPointData()->GetScalars()->GetTuple1(10) -
                     orientationError(*n.measQuat, *n.trueQuat).norm() * 180.0 / 3.14159265358979323846) < 1e-9);
    QVERIFY(w.setLayerByName(QStringLiteral("orientation"), false));
    w.view()->renderImage();
    QVERIFY(!w.view()->orientationActor()->GetVisibility());
  }

  void mainWindowRefusesBadInputKeepingSession() {
    MainWindow w;
    w.setInteractive(false);
    w.setPersistSettings(false);
    w.show();
    openTestSite(w);
    const auto state = w.document()->fitState();
    QVERIFY(!w.openSnapshotFile(test::dataFile("bad.csv")));
    QVERIFY2(w.lastError().contains(QStringLiteral("bad.csv:4")), qPrintable(w.lastError()));
    QCOMPARE(QFileInfo(w.document()->snapshotPath()).fileName(), QStringLiteral("snapshot.csv"));
    QVERIFY(w.document()->tracks());
    QCOMPARE(w.document()->fitState(), state);
    QVERIFY2(w.windowTitle().startsWith(QStringLiteral("data/snapshot.csv")), qPrintable(w.windowTitle()));
    QVERIFY(w.recentFiles().first().endsWith(QStringLiteral("snapshot.csv")));
    // Non-interactive: closing with unsaved choices does not block.
    w.document()->setR2(1000.0);
    QVERIFY(w.document()->isModified());
    QVERIFY(w.maybeSave());
  }

  void compareModeShowsRepeatability() {
    MainWindow w;
    w.setInteractive(false);
    w.setPersistSettings(false);
    w.show();
    openTestSite(w);
    PlotWidget* rep = w.plotPanel()->repeatabilityPlot();
    QVERIFY(!rep->isVisible());
    QVERIFY(w.openComparisonFile(test::dataFile("repeat.csv")));
    QVERIFY(rep->isVisible());
    QCOMPARE(rep->bars().counts.size(), int(w.document()->comparison()->histogram.counts.size()));
    const QString notes = rep->notes().join(QLatin1Char('\n'));
    for (const char* key : {"median", "95th", "max", "mean", "matched by ijk"})
      QVERIFY2(notes.contains(QLatin1String(key)), qPrintable(notes));
    // The distortion histogram and objective plot have data too.
    QVERIFY(!w.plotPanel()->distortionPlot()->bars().counts.isEmpty());
    QCOMPARE(w.plotPanel()->objectivePlot()->series().size(), 2);
    if (w.document()->options().kernel.usesR2())
      QCOMPARE(*w.plotPanel()->objectivePlot()->marker(), w.document()->options().r2);
  }

  void pickingANodeShowsIt() {
    MainWindow w;
    w.setInteractive(false);
    w.setPersistSettings(false);
    w.show();
    openTestSite(w);
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    DistortionView* view = w.view();
    view->renderImage();
    // Project a node to the screen and click there.
    const int node = 21;
    const Eigen::Vector3d p = w.document()->snapshot()->nodes[node].measPos;
    vtkRenderer* ren = view->renderer();
    ren->SetWorldPoint(p.x(), p.y(), p.z(), 1.0);
    ren->WorldToDisplay();
    double d[3];
    ren->GetDisplayPoint(d);
    const double dpr = view->devicePixelRatioF();
    const QPoint pos(static_cast<int>(std::lround(d[0] / dpr)),
                     static_cast<int>(std::lround(view->height() - 1 - d[1] / dpr)));
    QCOMPARE(view->pickNode(pos), node);
    QSignalSpy picked(view, &DistortionView::nodePicked);
    QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, pos);
    QCOMPARE(picked.count(), 1);
    QCOMPARE(picked.at(0).at(0).toInt(), node);
    QVERIFY(w.controlPanel()->nodeLabel()->text().contains(QStringLiteral("Node 21")));
  }

  void windowGrabIncludesTheGlView() {
    MainWindow w;
    w.setInteractive(false);
    w.setPersistSettings(false);
    w.resize(1100, 760);
    w.show();
    openTestSite(w);
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const QImage img = grabWindowWithViews(&w);
    QCOMPARE(img.size(), w.size() * w.devicePixelRatioF());
    // Inside the 3D view there must be rendered content (the lattice's dark blue), not a
    // blank or black rectangle.
    const QRect r(w.view()->mapTo(&w, QPoint(0, 0)), w.view()->size());
    int blue = 0;
    for (int y = r.top(); y < r.bottom(); y += 2)
      for (int x = r.left(); x < r.right(); x += 2) {
        const QColor c = img.pixelColor(x, y);
        if (c.blue() > 100 && c.red() < 80 && c.green() < 110) ++blue;
      }
    QVERIFY2(blue > 50, qPrintable(QString::number(blue)));
  }

  void layerTogglesHideActors() {
    MainWindow w;
    w.setInteractive(false);
    w.setPersistSettings(false);
    w.show();
    openTestSite(w);
    QVERIFY(w.view()->layerVisible(DistortionView::ErrorVectors));
    w.layerAction(DistortionView::ErrorVectors)->trigger();
    QVERIFY(!w.view()->layerVisible(DistortionView::ErrorVectors));
  }

  void settingsPersistBetweenRuns() {
    QSettings().clear();
    {
      MainWindow w;
      w.setInteractive(false);
      w.show();
      openTestSite(w);
      w.layerAction(DistortionView::TrueLattice)->setChecked(false);
      w.document()->setTail(PolyTail::Constant);
      w.document()->setTarget(Target::Position);
      QVERIFY(w.document()->waitForIdle());
      w.document()->setModified(false);
      QVERIFY(w.close());
    }
    MainWindow w2;
    w2.setInteractive(false);
    w2.restoreSettings();
    QVERIFY(!w2.layerAction(DistortionView::TrueLattice)->isChecked());
    QVERIFY(!w2.view()->layerVisible(DistortionView::TrueLattice));
    QVERIFY(w2.view()->layerVisible(DistortionView::ErrorVectors));
    QCOMPARE(w2.document()->spec().tail.value, PolyTail::Constant);
    QCOMPARE(w2.document()->spec().tail.origin, PartOrigin::User);
    QCOMPARE(w2.document()->spec().target.value, Target::Position);
    QVERIFY(!w2.recentFiles().isEmpty());
    QVERIFY(w2.recentFiles().first().endsWith(QStringLiteral("snapshot.csv")));
    QSettings().clear();
  }

  void sessionSurvivesAKill() {
    QSettings().clear();
    double r2 = 0;
    QString snapshot;
    {
      MainWindow w;
      w.setInteractive(false);
      w.show();
      openTestSite(w);
      w.document()->setR2(777.0);
      QVERIFY(w.document()->waitForIdle());
      snapshot = w.document()->snapshotPath();
      r2 = w.document()->options().r2;
      QTest::qWait(600);  // the debounced save
      // No close(): the window is destroyed as by a crash, without closeEvent.
    }
    MainWindow w2;
    w2.setInteractive(false);
    w2.restoreSettings();
    QVERIFY(w2.restoreSession());
    QVERIFY(w2.document()->waitForIdle());
    QCOMPARE(w2.document()->snapshotPath(), snapshot);
    QVERIFY(w2.document()->tracks() != nullptr);
    QCOMPARE(w2.document()->options().r2, r2);
    QSettings().clear();
    MainWindow w3;
    QVERIFY(!w3.restoreSession());  // nothing saved: no session
  }

  void dragAndDropOpensFiles() {
    MainWindow w;
    w.setInteractive(false);
    w.setPersistSettings(false);
    w.show();
    QMimeData mime;
    mime.setUrls({QUrl::fromLocalFile(test::dataFile("snapshot.csv")), QUrl::fromLocalFile(test::dataFile("tracks.csv"))});
    QDragEnterEvent enter(QPoint(20, 20), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w, &enter);
    QVERIFY(enter.isAccepted());
    QDropEvent drop(QPointF(20, 20), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w, &drop);
    QVERIFY(w.document()->hasSnapshot());
    QVERIFY(w.document()->tracks());
    QVERIFY(w.document()->waitForIdle());
    // Ctrl+drop of a second snapshot compares.
    QMimeData second;
    second.setUrls({QUrl::fromLocalFile(test::dataFile("repeat.csv"))});
    QDragEnterEvent enter2(QPoint(20, 20), Qt::CopyAction, &second, Qt::LeftButton, Qt::ControlModifier);
    QApplication::sendEvent(&w, &enter2);
    QDropEvent ctrlDrop(QPointF(20, 20), Qt::CopyAction, &second, Qt::LeftButton, Qt::ControlModifier);
    QApplication::sendEvent(&w, &ctrlDrop);
    QVERIFY2(w.document()->comparison(), qPrintable(w.lastError()));
    QVERIFY(w.document()->snapshotPath().endsWith(QStringLiteral("snapshot.csv")));
  }

  void interactiveErrorsAndUnsavedPrompt() {
    MainWindow w;
    w.setInteractive(true);
    w.setPersistSettings(false);
    w.show();
    openTestSite(w);

    // A bad file: a critical dialog naming file and line; the session stays.
    QString text;
    bool seen = false;
    answerNextMessageBox(QMessageBox::Ok, &text, &seen);
    QVERIFY(!w.openSnapshotFile(test::dataFile("bad.csv")));
    QVERIFY(seen);
    QVERIFY2(text.contains(QStringLiteral("bad.csv:4")), qPrintable(text));
    QVERIFY(w.document()->snapshotPath().endsWith(QStringLiteral("snapshot.csv")));

    // Unsaved choices: Cancel keeps the window open, Discard lets it close.
    w.document()->setR2(1000.0);
    QVERIFY(w.document()->waitForIdle());
    QVERIFY(w.isWindowModified());
    seen = false;
    answerNextMessageBox(QMessageBox::Cancel, &text, &seen);
    QVERIFY(!w.close());
    QVERIFY(seen);
    QVERIFY(w.isVisible());
    seen = false;
    answerNextMessageBox(QMessageBox::Discard, &text, &seen);
    QVERIFY(w.close());
    QVERIFY(seen);
  }

  void screenshotCommandLine() {
    QTemporaryDir dir;
    const QString out = dir.filePath(QStringLiteral("shot.png"));
    QProcess app;
    app.start(QStringLiteral(FIELDCAL_GUI_EXE),
              {test::dataFile("snapshot.csv"), test::dataFile("tracks.csv"), QStringLiteral("--compare"),
               test::dataFile("repeat.csv"), QStringLiteral("--screenshot"), out});
    QVERIFY(app.waitForFinished(60000));
    QVERIFY2(app.exitCode() == 0, app.readAllStandardError().constData());
    QImage img(out);
    QCOMPARE(img.size(), QSize(1280, 860));

    // Bad input: exit 2, the error names file and line, an existing output survives.
    QProcess bad;
    bad.start(QStringLiteral(FIELDCAL_GUI_EXE), {test::dataFile("bad.csv"), QStringLiteral("--screenshot"), out});
    QVERIFY(bad.waitForFinished(60000));
    QCOMPARE(bad.exitCode(), 2);
    QVERIFY(QString::fromLocal8Bit(bad.readAllStandardError()).contains(QStringLiteral("bad.csv:4")));
    QCOMPARE(QImage(out).size(), QSize(1280, 860));

    // Bad options are refused with exit 2 too.
    for (const QStringList& args : {QStringList{QStringLiteral("--hide"), QStringLiteral("nonsense")},
                                    QStringList{QStringLiteral("--show"), QStringLiteral("trust,nonsense")},
                                    QStringList{QStringLiteral("--slice"), QStringLiteral("w:0.5")},
                                    QStringList{QStringLiteral("--slice"), QStringLiteral("z:1.5")},
                                    QStringList{QStringLiteral("--pick"), QStringLiteral("4800")},
                                    QStringList{QStringLiteral("--r2"), QStringLiteral("-5")}}) {
      QProcess p;
      p.start(QStringLiteral(FIELDCAL_GUI_EXE), QStringList{test::dataFile("snapshot.csv")} + args +
                                                    QStringList{QStringLiteral("--screenshot"), out});
      QVERIFY(p.waitForFinished(60000));
      QVERIFY2(p.exitCode() == 2, qPrintable(args.join(QLatin1Char(' '))));
    }
  }

  void showAndHideLayersFromTheCommandLine() {
    // --show trust draws the trust map over the same view --hide alone gives.
    QTemporaryDir dir;
    auto shoot = [&](const QString& name, const QStringList& extra) {
      const QString out = dir.filePath(name);
      QProcess app;
      app.start(QStringLiteral(FIELDCAL_GUI_EXE), QStringList{test::dataFile("snapshot.csv"), QStringLiteral("--r2"),
                                                              QStringLiteral("1600"), QStringLiteral("--size"),
                                                              QStringLiteral("900x700"), QStringLiteral("--screenshot"), out} + extra);
      app.waitForFinished(60000);
      if (app.exitCode() != 0) qWarning("%s", app.readAllStandardError().constData());
      return app.exitCode() == 0 ? QImage(out).convertToFormat(QImage::Format_RGB32) : QImage();
    };
    const QImage plain = shoot(QStringLiteral("plain.png"), {QStringLiteral("--hide"), QStringLiteral("vectors")});
    const QImage trust = shoot(QStringLiteral("trust.png"), {QStringLiteral("--hide"), QStringLiteral("vectors"),
                                                              QStringLiteral("--show"), QStringLiteral("trust"),
                                                              QStringLiteral("--slice"), QStringLiteral("z:0.4")});
    QVERIFY(!plain.isNull() && !trust.isNull());
    QCOMPARE(plain.size(), trust.size());
    // The slice's green-to-red surface: many more greenish pixels than without it.
    auto greenish = [](const QImage& img) {
      int n = 0;
      for (int y = 0; y < img.height(); y += 2)
        for (int x = 0; x < img.width(); x += 2) {
          const QColor c = img.pixelColor(x, y);
          if (c.green() > 150 && c.green() > c.blue() + 60 && c.red() < 220) ++n;
        }
      return n;
    };
    const int before = greenish(plain), after = greenish(trust);
    QVERIFY2(after > before + 2000, qPrintable(QStringLiteral("%1 -> %2").arg(before).arg(after)));
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("fieldcal-test"));
  QApplication::setApplicationName(QStringLiteral("fieldcal-test"));
  TestWidgets t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_widgets.moc"
