// File > Open Snapshot also imports a peer's measured table (VR Juggler CalibrationTable
// XML, COVISE calib.asc), as `fieldcal-cli import` does: the app's calibration of the
// table must be the CLI's calibration of the imported snapshot, bit for bit apart from the
// provenance (which names the file the user opened). A Slicer .fcsv, which needs a second
// file, is refused with what to do instead.
#include <QtTest>

#include <QProcess>
#include <QTemporaryDir>

#include <cmath>

#include <sys/stat.h>

#include "document.h"
#include "file_peek.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/model/model_spec.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;

namespace {

const char* const kEpoch = "1700000000";

int runCli(const QStringList& args, QString* err = nullptr) {
  QProcess cli;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert(QStringLiteral("SOURCE_DATE_EPOCH"), QString::fromLatin1(kEpoch));
  cli.setProcessEnvironment(env);
  cli.start(QStringLiteral(FIELDCAL_CLI_EXE), args);
  if (!cli.waitForFinished(120000)) return -1;
  if (err) *err = QString::fromUtf8(cli.readAllStandardError());
  return cli.exitCode();
}

// The calibration file without its provenance block (which names the source file).
QByteArray withoutProvenance(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  QByteArray out;
  bool inProvenance = false;
  for (const QByteArray& line : f.readAll().split('\n')) {
    if (line.trimmed().startsWith("\"provenance\"")) inProvenance = true;
    if (!inProvenance) out += line + '\n';
    if (inProvenance && line.trimmed().startsWith("}")) inProvenance = false;
  }
  return out;
}

}  // namespace

class TestOpenPeerTables : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { qputenv("SOURCE_DATE_EPOCH", kEpoch); }

  // A calib.asc baked from the AC site's calibration (125 nodes, below the 400 unknowns
  // where the CLI runs BLAS single-threaded), opened by the app, against import + fit.
  void coviseTableFitsAsTheCliFitsItsImport() {
    QTemporaryDir dir;
    const QString site = dir.filePath(QStringLiteral("site"));
    const QString cal = dir.filePath(QStringLiteral("cal.json"));
    const QString asc = dir.filePath(QStringLiteral("calib.asc"));
    const QString snap = dir.filePath(QStringLiteral("snap.csv"));
    const QString cliCal = dir.filePath(QStringLiteral("cli.json"));
    const QString guiCal = dir.filePath(QStringLiteral("gui.json"));
    QString err;
    QVERIFY(runCli({"simulate", "--profile", "ac", "--seed", "1", "-o", site}, &err) == 0);
    QVERIFY2(runCli({"fit", site + "/snapshot.csv", "-o", cal, "--kernel", "hmq", "--r2", "1000"}, &err) == 0,
             qPrintable(err));
    QVERIFY2(runCli({"bake", cal, "--format", "covise", "--units", "mm", "--step", "500", "-o", asc}, &err) == 0,
             qPrintable(err));
    QVERIFY2(runCli({"import", asc, "-o", snap}, &err) == 0, qPrintable(err));
    QVERIFY2(runCli({"fit", snap, "-o", cliCal}, &err) == 0, qPrintable(err));

    Document doc;
    QString error;
    QVERIFY2(doc.openSnapshot(asc, &error), qPrintable(error));
    QCOMPARE(doc.importedFormat(), QStringLiteral("covise"));
    QCOMPARE(doc.snapshot()->unit, Unit::Millimetre);
    QVERIFY(doc.snapshot()->hasLattice());
    QVERIFY(doc.snapshot()->hasOrientation());
    QVERIFY(doc.waitForIdle(120000));
    QVERIFY2(doc.exportCalibration(guiCal, &error), qPrintable(error));
    const QByteArray a = withoutProvenance(cliCal), b = withoutProvenance(guiCal);
    QVERIFY(a.size() > 1000);
    QVERIFY2(a == b, "the app's calibration of calib.asc differs from the CLI's of its import");
    // The provenance names the table the user opened, with its bytes' hash.
    const Calibration written = readCalibrationFile(guiCal.toStdString());
    QCOMPARE(QString::fromStdString(written.provenance.sourceFile), QStringLiteral("calib.asc"));
    QCOMPARE(written.provenance.sourceSha256.size(), std::size_t(64));

    // A snapshot CSV opened afterwards is a CSV again.
    QVERIFY2(doc.openSnapshot(snap, &error), qPrintable(error));
    QVERIFY(doc.importedFormat().isEmpty());
  }

  // A VR Juggler CalibrationTable written here from an analytic field (27 nodes, metres):
  // true point in the attributes, reading in the text.
  void vrJugglerTableOpens() {
    QTemporaryDir dir;
    const QString xml = dir.filePath(QStringLiteral("table.xml"));
    QFile f(xml);
    QVERIFY(f.open(QIODevice::WriteOnly));
    QByteArray text = "<?xml version=\"1.0\"?>\n<CalibrationTable>\n";
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) {
          const double x = 0.5 * i, y = 0.5 * j, z = 0.5 * k;
          const double mx = x + 0.01 * y * y, my = y - 0.02 * x * z, mz = z + 0.015 * x;
          text += QStringLiteral("  <Offset X=\"%1\" Y=\"%2\" Z=\"%3\">%4 %5 %6</Offset>\n")
                      .arg(x, 0, 'g', 17).arg(y, 0, 'g', 17).arg(z, 0, 'g', 17)
                      .arg(mx, 0, 'g', 17).arg(my, 0, 'g', 17).arg(mz, 0, 'g', 17).toUtf8();
        }
    text += "</CalibrationTable>\n";
    f.write(text);
    f.close();
    Document doc;
    QString error;
    QVERIFY2(doc.openSnapshot(xml, &error), qPrintable(error));
    QCOMPARE(doc.importedFormat(), QStringLiteral("vrjuggler"));
    QCOMPARE(doc.snapshot()->nodes.size(), std::size_t(27));
    const SnapshotNode& last = doc.snapshot()->nodes.back();
    QCOMPARE(last.truePos.x(), 1.0);
    QVERIFY(std::abs(last.measPos.y() - (1.0 - 0.02)) < 1e-15);
    QVERIFY(doc.waitForIdle(60000));
    QVERIFY(doc.fitState() && doc.fitState()->ok());
  }

  // A FIFO or a device opened as the snapshot is refused at once by core's reader, and the
  // app's peeks at the file (tracks? a peer's table?) neither block on the FIFO nor read
  // /dev/zero for ever.
  void specialFilesAreRefusedWithoutBlocking() {
    QTemporaryDir dir;
    const QString fifo = dir.filePath(QStringLiteral("snapshot.fifo"));
    QVERIFY(::mkfifo(fifo.toLocal8Bit().constData(), 0600) == 0);
    for (const QString& path : {fifo, QStringLiteral("/dev/zero")}) {
      Document doc;
      QString error;
      QVERIFY(!doc.openSnapshot(path, &error));
      QVERIFY2(error.contains(QStringLiteral("not a regular file")), qPrintable(error));
      QVERIFY(!doc.hasSnapshot());
    }
  }

  // The main window's drop and Recent Files handlers ask looksLikeTracks first: it opened
  // a FIFO (blocking the GUI thread until a writer came) and read /dev/zero line by line
  // without end. Now only regular files are peeked at.
  void peekingAtSpecialFilesDoesNotBlock() {
    QTemporaryDir dir;
    const QString fifo = dir.filePath(QStringLiteral("tracks.fifo"));
    QVERIFY(::mkfifo(fifo.toLocal8Bit().constData(), 0600) == 0);
    for (const QString& path : {fifo, QStringLiteral("/dev/zero"), dir.path()}) {
      QVERIFY(!ui::looksLikeTracks(path));
      QVERIFY(ui::csvColumns(path).isEmpty());
      QVERIFY(ui::fileHead(path, 64).isEmpty());
    }
    const QString tracks = dir.filePath(QStringLiteral("tracks.csv"));
    QFile f(tracks);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("# units: cm\n\nTrack, Axis,meas_x,meas_y,meas_z,true_x,true_y,true_z\n");
    f.close();
    QVERIFY(ui::looksLikeTracks(tracks));
    QCOMPARE(ui::csvColumns(tracks).mid(0, 3), (QStringList{QStringLiteral("track"), QStringLiteral("axis"), QStringLiteral("meas_x")}));
    const QString link = dir.filePath(QStringLiteral("link.csv"));
    QVERIFY(QFile::link(tracks, link));
    QVERIFY(ui::looksLikeTracks(link));  // a link to a regular file is read through
  }

  void slicerMarkupsAloneIsRefusedWithWhatToDo() {
    QTemporaryDir dir;
    const QString fcsv = dir.filePath(QStringLiteral("true.fcsv"));
    QFile f(fcsv);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"
            "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
            "1,0,0,0,0,0,0,1,1,1,0,F-1,,\n");
    f.close();
    Document doc;
    QString error;
    QVERIFY(!doc.openSnapshot(fcsv, &error));
    QVERIFY2(error.contains(QStringLiteral("fieldcal-cli import TRUE.fcsv READINGS.fcsv")), qPrintable(error));
    QVERIFY(!doc.hasSnapshot());
  }
};

QTEST_GUILESS_MAIN(TestOpenPeerTables)
#include "test_open_peer_tables.moc"
