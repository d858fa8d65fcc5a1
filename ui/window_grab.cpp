#include "window_grab.h"

#include <QPainter>
#include <QSaveFile>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkRenderWindow.h>

namespace fieldcal::ui {

QImage grabWindowWithViews(QWidget* window) {
  QImage image = window->grab().toImage().convertToFormat(QImage::Format_RGB32);
  QPainter painter(&image);
  const auto views = window->findChildren<QVTKOpenGLNativeWidget*>();
  for (QVTKOpenGLNativeWidget* view : views) {
    if (!view->isVisible() || view->width() <= 0 || view->height() <= 0) continue;
    if (view->renderWindow()) view->renderWindow()->Render();
    const QImage frame = view->grabFramebuffer();
    const QRect target(view->mapTo(window, QPoint(0, 0)), view->size());
    painter.drawImage(target, frame);
  }
  painter.end();
  return image;
}

bool saveImageAtomically(const QImage& image, const QString& path, QString* error) {
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) {
    if (error) *error = QObject::tr("%1: cannot write: %2").arg(path, file.errorString());
    return false;
  }
  if (!image.save(&file, "PNG")) {
    file.cancelWriting();
    if (error) *error = QObject::tr("%1: could not encode the PNG image").arg(path);
    return false;
  }
  if (!file.commit()) {
    if (error) *error = QObject::tr("%1: cannot write: %2").arg(path, file.errorString());
    return false;
  }
  return true;
}

}  // namespace fieldcal::ui
