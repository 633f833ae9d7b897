#pragma once
// BoardView2D: the QPainter fallback of BoardView3D for machines without OpenGL 3.3 (issue 8:
// "without OpenGL the app still starts, says so, and shows a 2D view"). The thrower's view
// (x right, y up) of the same SceneFrame: anchors, cables by tension, the board at its pose, the
// dart and its path projected on the board plane, impact and target points.

#include <QImage>
#include <QString>
#include <QWidget>

#include "model/dartboard.hpp"
#include "model/robot_params.hpp"
#include "ui/scene.hpp"

namespace dartcatch::ui {

class BoardView2D : public QWidget {
  Q_OBJECT

 public:
  BoardView2D(const model::RobotParams& robot, const model::BoardParams& board,
              QWidget* parent = nullptr);

  void setScene(const SceneFrame& scene);
  /// Shown as a banner (e.g. why OpenGL is not used); empty hides it.
  void setMessage(const QString& message);
  [[nodiscard]] QString message() const { return message_; }

  QSize sizeHint() const override { return {900, 640}; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  model::RobotParams robot_;
  model::Dartboard board_;
  SceneFrame scene_;
  QImage board_image_;
  QString message_;
};

}  // namespace dartcatch::ui
