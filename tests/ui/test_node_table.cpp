// The node table: one row a node, sortable by error as a number, and linked both ways to
// the node picked in the 3D view.
#include <QtTest>

#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTableWidget>
#include <QVTKOpenGLNativeWidget.h>

#include <algorithm>

#include "distortion_view.h"
#include "document.h"
#include "main_window.h"
#include "node_table.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;

namespace {
constexpr int kErrorColumn = 8;

double errorOf(const Snapshot& s, int node) {
  const SnapshotNode& n = s.nodes[static_cast<std::size_t>(node)];
  return (n.truePos - n.measPos).norm();
}
}  // namespace

class TestNodeTable : public QObject {
  Q_OBJECT

 private slots:
  void sortsByErrorAsANumber() {
    Document doc;
    QString error;
    QVERIFY2(doc.openSnapshot(test::dataFile("snapshot.csv"), &error), qPrintable(error));
    NodeTable table(&doc);
    const Snapshot& s = *doc.snapshot();
    QCOMPARE(table.table()->rowCount(), static_cast<int>(s.nodes.size()));
    table.table()->sortItems(kErrorColumn, Qt::DescendingOrder);
    // Row by row the errors fall, and each row names the node whose error it shows.
    for (int r = 0; r + 1 < table.table()->rowCount(); ++r)
      QVERIFY(errorOf(s, table.nodeAt(r)) >= errorOf(s, table.nodeAt(r + 1)));
    double largest = 0;
    for (int i = 0; i < static_cast<int>(s.nodes.size()); ++i) largest = std::max(largest, errorOf(s, i));
    QCOMPARE(errorOf(s, table.nodeAt(0)), largest);
  }

  void rowsAndThe3DPickFollowEachOther() {
    MainWindow w;
    w.setPersistSettings(false);
    w.setInteractive(false);
    QVERIFY(w.openSnapshotFile(test::dataFile("snapshot.csv"), false));
    NodeTable* table = w.nodeTable();
    QVERIFY(table);
    table->table()->sortItems(kErrorColumn, Qt::DescendingOrder);
    // Choosing the first row (the largest error) picks that node in 3D.
    const int worst = table->nodeAt(0);
    QSignalSpy chosen(table, &NodeTable::nodeChosen);
    table->table()->selectRow(0);
    QCOMPARE(chosen.count(), 1);
    QCOMPARE(chosen.front().front().toInt(), worst);
    QCOMPARE(w.view()->pickedNode(), worst);
    // Picking another node in 3D selects its row, without choosing it again.
    const int other = table->nodeAt(5);
    QVERIFY(w.pickNode(other));
    const auto rows = table->table()->selectionModel()->selectedRows();
    QCOMPARE(rows.size(), 1);
    QCOMPARE(table->nodeAt(rows.front().row()), other);
    QCOMPARE(chosen.count(), 1);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  TestNodeTable t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_node_table.moc"
