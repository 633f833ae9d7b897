#include "ui/board_views.hpp"

#include <QHBoxLayout>
#include <QPainter>
#include <QShortcut>
#include <QToolButton>

#include "ui/board_view_2d.hpp"
#include "ui/board_view_3d.hpp"
#include "ui/gl_support.hpp"

namespace dartcatch::ui {

BoardViewStack::BoardViewStack(const model::RobotParams& robot, const model::BoardParams& board,
                               bool force_2d, QWidget* parent)
    : QStackedWidget(parent) {
  view2d_ = new BoardView2D(robot, board, this);
  addWidget(view2d_);
  QString why_not = tr("--no-gl");
  if (!force_2d && opengl_available(&why_not)) {
    view3d_ = new BoardView3D(robot, board, this);
    addWidget(view3d_);
    setCurrentWidget(view3d_);
    connect(view3d_, &BoardView3D::glFailed, this, [this](const QString& why) { use_2d(why); });
  } else {
    use_2d(why_not);
  }
}

void BoardViewStack::use_2d(const QString& why) {
  gl_failed_ = view3d_ != nullptr;
  why_2d_ = why;
  setCurrentWidget(view2d_);
  view2d_->setMessage(tr("OpenGL 3.3 unavailable (%1): showing the 2D front view").arg(why));
  emit fellBackTo2d(why);
}

double BoardViewStack::framesPerSecond() const {
  return usingGl() ? view3d_->frames_per_second() : 0.0;
}

void BoardViewStack::setScene(const SceneFrame& scene) {
  if (usingGl()) view3d_->setScene(scene);
  if (!usingGl() || currentWidget() == view2d_) view2d_->setScene(scene);
}

QImage BoardViewStack::grabView() {
  if (usingGl() && currentWidget() == view3d_) return view3d_->grabFramebuffer();
  return view2d_->grab().toImage();
}

void BoardViewStack::addPresets(QHBoxLayout* layout, QWidget* owner) {
  const std::pair<ViewPreset, QString> presets[] = {{ViewPreset::kOverview, tr("Overview")},
                                                    {ViewPreset::kThrower, tr("Thrower")},
                                                    {ViewPreset::kSide, tr("Side")},
                                                    {ViewPreset::kTop, tr("Top")}};
  int key = 1;
  for (const auto& [preset, name] : presets) {
    auto* b = new QToolButton(layout->parentWidget());
    b->setText(QString("%1  %2").arg(name).arg(key));
    b->setToolTip(tr("%1 view (key %2)").arg(name).arg(key));
    b->setEnabled(view3d_ != nullptr);
    b->setFocusPolicy(Qt::NoFocus);
    if (view3d_ != nullptr) {
      const ViewPreset p = preset;
      connect(b, &QToolButton::clicked, view3d_, [v = view3d_, p] { v->setView(p); });
    }
    auto* sc = new QShortcut(QKeySequence(Qt::Key_0 + key), owner);
    connect(sc, &QShortcut::activated, b, &QToolButton::click);
    layout->addWidget(b);
    ++key;
  }
}

QImage grab_with_3d_views(QWidget* widget) {
  QImage image = widget->grab().toImage();
  QPainter p(&image);
  for (BoardView3D* v : widget->findChildren<BoardView3D*>()) {
    if (!v->isVisible()) continue;
    const QImage gl = v->grabFramebuffer();
    if (!gl.isNull()) p.drawImage(QRect(v->mapTo(widget, QPoint(0, 0)), v->size()), gl);
  }
  return image;
}

}  // namespace dartcatch::ui
