// Screenshots of the whole window including its OpenGL (VTK) views: QWidget::grab()
// does not capture QOpenGLWidget content reliably, so each visible VTK widget is
// rendered into its framebuffer and composited over the grabbed widget image.
#pragma once

#include <QImage>
#include <QString>

class QWidget;

namespace fieldcal::ui {

QImage grabWindowWithViews(QWidget* window);
// PNG written through core's writeFileAtomically (temporary + rename): an existing file
// survives failure, and a FIFO, device or symbolic link is refused, not replaced.
bool saveImageAtomically(const QImage& image, const QString& path, QString* error);

}  // namespace fieldcal::ui
