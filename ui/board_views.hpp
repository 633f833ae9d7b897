#pragma once
// BoardViewStack: the board views of a window (the main window and the replay window share it):
// the 2D front view always, the OpenGL 3D view on top unless --no-gl or no core-profile 3.3
// context can be made; a 3D view that fails later (glFailed) hands over to the 2D view. One
// place for the set-up, the view presets (buttons "Overview 1" … "Top 4", keys 1–4), the scene
// update and the grab.

#include <QImage>
#include <QStackedWidget>
#include <QString>

#include "model/dartboard.hpp"
#include "model/robot_params.hpp"
#include "ui/scene.hpp"

class QHBoxLayout;

namespace dartcatch::ui {

class BoardView2D;
class BoardView3D;

class BoardViewStack : public QStackedWidget {
  Q_OBJECT

 public:
  BoardViewStack(const model::RobotParams& robot, const model::BoardParams& board, bool force_2d,
                 QWidget* parent = nullptr);

  /// The 3D view is made and has not failed.
  [[nodiscard]] bool usingGl() const { return view3d_ != nullptr && !gl_failed_; }
  [[nodiscard]] BoardView3D* view3d() const { return view3d_; }
  [[nodiscard]] BoardView2D* view2d() const { return view2d_; }
  /// Why the 2D view is shown ("" while the 3D view is).
  [[nodiscard]] const QString& fallbackReason() const { return why_2d_; }
  /// The 3D view's presented frame rate (0 without it).
  [[nodiscard]] double framesPerSecond() const;

  /// The scene to the view shown (the 2D view is only drawn when it is the one shown).
  void setScene(const SceneFrame& scene);
  /// The view shown as an image (the GL framebuffer or the 2D widget).
  [[nodiscard]] QImage grabView();
  /// The preset buttons into `layout` (disabled without the 3D view), keys 1–4 as shortcuts of
  /// `owner`; the buttons take no focus.
  void addPresets(QHBoxLayout* layout, QWidget* owner);

 signals:
  /// The 2D view took over (at construction too, then queued): the reason in plain words.
  void fellBackTo2d(const QString& why);

 private:
  void use_2d(const QString& why);

  BoardView2D* view2d_ = nullptr;
  BoardView3D* view3d_ = nullptr;
  bool gl_failed_ = false;
  QString why_2d_;
};

/// `widget` as an image with the pixels of every visible 3D view in it (QWidget::grab() leaves a
/// native GL child window blank): --screenshot.
[[nodiscard]] QImage grab_with_3d_views(QWidget* widget);

}  // namespace dartcatch::ui
