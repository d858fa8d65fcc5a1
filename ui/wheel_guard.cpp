// The wheel edits a panel's controls only when they have focus (wheel_guard.h).
#include "wheel_guard.h"

#include <QAbstractSpinBox>
#include <QComboBox>
#include <QEvent>
#include <QSlider>
#include <QWidget>

namespace fieldcal::ui {

namespace {

class WheelGuard : public QObject {
 public:
  using QObject::QObject;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override {
    if (event->type() != QEvent::Wheel) return false;
    const auto* widget = qobject_cast<QWidget*>(watched);
    if (!widget || widget->hasFocus()) return false;
    // Not handled here and not by the control: QApplication passes it to the parents.
    event->ignore();
    return true;
  }
};

void guard(QWidget* control, QObject* filter) {
  control->setFocusPolicy(Qt::StrongFocus);
  control->installEventFilter(filter);
}

}  // namespace

void takeWheelOnlyWhenFocused(QWidget* root) {
  auto* filter = new WheelGuard(root);
  for (QComboBox* c : root->findChildren<QComboBox*>()) guard(c, filter);
  for (QAbstractSpinBox* s : root->findChildren<QAbstractSpinBox*>()) guard(s, filter);
  for (QSlider* s : root->findChildren<QSlider*>()) guard(s, filter);
}

}  // namespace fieldcal::ui
