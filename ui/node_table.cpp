#include "node_table.h"

#include <QHeaderView>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>

#include "document.h"

namespace fieldcal::ui {

namespace {
enum Column { Index, Lattice, TrueX, TrueY, TrueZ, MeasX, MeasY, MeasZ, Error, ColumnCount };

constexpr int kSortRole = Qt::UserRole;      // the number a cell sorts by
constexpr int kNodeRole = Qt::UserRole + 1;  // on the first cell: the node's index

// A cell that sorts by its number, not by its text ("10.00" after "9.00").
class NumberItem : public QTableWidgetItem {
 public:
  NumberItem(double value, int decimals) : QTableWidgetItem(QString::number(value, 'f', decimals)) {
    setData(kSortRole, value);
    setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  }
  bool operator<(const QTableWidgetItem& other) const override {
    return data(kSortRole).toDouble() < other.data(kSortRole).toDouble();
  }
};
}  // namespace

NodeTable::NodeTable(Document* document, QWidget* parent) : QWidget(parent), doc_(document) {
  table_ = new QTableWidget(this);
  table_->setObjectName(QStringLiteral("nodeTable"));
  table_->setColumnCount(ColumnCount);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(table_);
  connect(doc_, &Document::snapshotChanged, this, &NodeTable::rebuild);
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    if (selecting_) return;
    const auto rows = table_->selectionModel()->selectedRows();
    if (!rows.isEmpty()) emit nodeChosen(nodeAt(rows.front().row()));
  });
  rebuild();
}

int NodeTable::nodeAt(int row) const {
  const QTableWidgetItem* item = table_->item(row, Index);
  return item ? item->data(kNodeRole).toInt() : -1;
}

void NodeTable::rebuild() {
  const QSignalBlocker block(table_);
  table_->setSortingEnabled(false);
  const QString u = doc_->unitName();
  // "node" is the 0-based index the 3D label, the status bar and --pick use.
  table_->setHorizontalHeaderLabels({tr("node"), tr("i,j,k"), tr("true x"), tr("true y"), tr("true z"),
                                     tr("meas. x"), tr("meas. y"), tr("meas. z"), tr("error (%1)").arg(u)});
  const Snapshot* snap = doc_->snapshot();
  table_->setRowCount(snap ? static_cast<int>(snap->nodes.size()) : 0);
  if (snap) {
    for (int r = 0; r < table_->rowCount(); ++r) {
      const SnapshotNode& n = snap->nodes[static_cast<std::size_t>(r)];
      auto* index = new NumberItem(r, 0);
      index->setData(kNodeRole, r);
      table_->setItem(r, Index, index);
      table_->setItem(r, Lattice, new QTableWidgetItem(
                                      n.ijk ? QStringLiteral("%1,%2,%3").arg((*n.ijk)[0]).arg((*n.ijk)[1]).arg((*n.ijk)[2])
                                            : QStringLiteral("—")));
      for (int k = 0; k < 3; ++k) {
        table_->setItem(r, TrueX + k, new NumberItem(n.truePos[k], 2));
        table_->setItem(r, MeasX + k, new NumberItem(n.measPos[k], 2));
      }
      table_->setItem(r, Error, new NumberItem((n.truePos - n.measPos).norm(), 3));
    }
  }
  table_->setSortingEnabled(true);
}

void NodeTable::selectNode(int index) {
  selecting_ = true;
  table_->clearSelection();
  for (int r = 0; r < table_->rowCount(); ++r)
    if (nodeAt(r) == index) {
      table_->selectRow(r);
      table_->scrollToItem(table_->item(r, Index));
      break;
    }
  selecting_ = false;
}

}  // namespace fieldcal::ui
