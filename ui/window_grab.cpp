#include "window_grab.h"

#include <QPainter>
#include <QBuffer>
#include <QFile>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkRenderWindow.h>

#include "fieldcal/base/io_util.h"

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
  // Encoded in memory, then written by core's atomic writer, as every other export: it
  // refuses a FIFO, a device or a symbolic link (QSaveFile would rename its temporary over
  // the FIFO or write through the link), checks every write and never leaves a temporary.
  QByteArray png;
  QBuffer buffer(&png);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) {
    if (error) *error = QObject::tr("%1: could not encode the PNG image").arg(path);
    return false;
  }
  try {
    writeFileAtomically(QFile::encodeName(path).toStdString(), std::string_view(png.constData(), std::size_t(png.size())));
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());  // names the file and what is wrong
    return false;
  }
  return true;
}

}  // namespace fieldcal::ui
