// File > Open Recent tells files of the same name apart by their folders, and Help > User
// Guide finds the guide of the build (the window's parts that need no display).
#include <QFileInfo>
#include <QtTest>

#include "recent_files.h"

using fieldcal::ui::findUserGuide;
using fieldcal::ui::recentFileLabels;

class TestWindowExtras : public QObject {
  Q_OBJECT

 private slots:
  void recentSitesShowTheirFolder() {
    // The bundled sample sites all hold a snapshot.csv: the site's folder names each.
    const QStringList labels = recentFileLabels({QStringLiteral("/data/samples/ac/snapshot.csv"),
                                                 QStringLiteral("/data/samples/dc/snapshot.csv"),
                                                 QStringLiteral("/data/samples/ac/tracks.csv")});
    QCOMPARE(labels, (QStringList{QStringLiteral("ac/snapshot.csv"), QStringLiteral("dc/snapshot.csv"),
                                  QStringLiteral("ac/tracks.csv")}));
  }

  void equalFoldersGoUpUntilTheyDiffer() {
    // Two labs' "site/snapshot.csv": one more folder each tells them apart; a third file
    // of another name keeps its short label.
    const QStringList labels = recentFileLabels({QStringLiteral("/home/u/lab-a/site/snapshot.csv"),
                                                 QStringLiteral("/home/u/lab-b/site/snapshot.csv"),
                                                 QStringLiteral("/home/u/lab-b/site/repeat.csv")});
    QCOMPARE(labels, (QStringList{QStringLiteral("lab-a/site/snapshot.csv"),
                                  QStringLiteral("lab-b/site/snapshot.csv"), QStringLiteral("site/repeat.csv")}));
  }

  void labelsAreUniqueForDistinctPaths() {
    const QStringList paths{QStringLiteral("/x/a/b/c/snapshot.csv"), QStringLiteral("/y/a/b/c/snapshot.csv"),
                            QStringLiteral("/c/snapshot.csv")};
    const QStringList labels = recentFileLabels(paths);
    QCOMPARE(labels.size(), paths.size());
    QCOMPARE(QSet<QString>(labels.begin(), labels.end()).size(), paths.size());
    QCOMPARE(labels[0], QStringLiteral("x/a/b/c/snapshot.csv"));
    QCOMPARE(labels[2], QStringLiteral("c/snapshot.csv"));
  }

  void userGuideIsFound() {
    // The build's own docs/USER_GUIDE.md (an installation finds share/doc/fieldcal's).
    const QString guide = findUserGuide(QCoreApplication::applicationDirPath());
    QVERIFY2(!guide.isEmpty(), "no user guide found");
    QVERIFY(QFileInfo(guide).isFile());
    QCOMPARE(QFileInfo(guide).fileName(), QStringLiteral("USER_GUIDE.md"));
  }
};

QTEST_GUILESS_MAIN(TestWindowExtras)
#include "test_window_extras.moc"
