// The snapshot's nodes as a table, as Slicer's markups table: lattice indices, true and
// measured position and the error |true - measured|, sortable by any column (largest
// error first is one click), and linked to the 3D view: choosing a row picks the node
// there, and picking a node in 3D selects its row.
#pragma once

#include <QWidget>

class QTableWidget;

namespace fieldcal::ui {

class Document;

class NodeTable : public QWidget {
  Q_OBJECT

 public:
  explicit NodeTable(Document* document, QWidget* parent = nullptr);

  QTableWidget* table() const { return table_; }
  // The node shown in `row` (after sorting), or -1.
  int nodeAt(int row) const;

 public slots:
  void rebuild();             // the snapshot changed
  void selectNode(int index);  // picked in 3D (-1: none); does not emit nodeChosen

 signals:
  void nodeChosen(int index);  // the user chose a row

 private:
  Document* doc_;
  QTableWidget* table_;
  bool selecting_ = false;  // selectNode is moving the selection: not the user
};

}  // namespace fieldcal::ui
