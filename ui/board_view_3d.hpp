#pragma once
// BoardView3D: the robot in 3D (issue 8 "3D view"), core-profile OpenGL 3.3 in a QOpenGLWindow:
// frame and winch stations, six cables coloured by tension (blue at τ_min → red at τ_max), the
// drum and a segmented, numbered dartboard at the snapshot pose (texture from board_painter), the
// dart's markers and shaft, raw markers, the predicted path, impact and target points.
// Mouse: left drag orbits, right/middle drag pans, wheel zooms; presets: thrower, side, top.
// Draws the latest SceneFrame given to setScene(); the owner calls it from its UI timer.
// Drawn in a QOpenGLWindow inside a window container (see BoardGlWindow).

#include <QOpenGLBuffer>
#include <QOpenGLExtraFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLTexture>
#include <QOpenGLVertexArrayObject>
#include <QOpenGLWindow>
#include <QPainter>
#include <QVector3D>
#include <QWidget>
#include <memory>
#include <vector>

#include "model/dartboard.hpp"
#include "model/robot_params.hpp"
#include "ui/frame_rate.hpp"
#include "ui/gl_mesh.hpp"
#include "ui/gl_support.hpp"
#include "ui/scene.hpp"

namespace dartcatch::ui {

enum class ViewPreset { kOverview, kThrower, kSide, kTop };

/// Orbit camera around a focus point (robot frame, metres, degrees).
struct OrbitCamera {
  QVector3D focus{0.0f, -0.1f, 0.6f};
  float yaw_deg = 35.0f;    ///< about y; 0 = on the +z axis (the thrower's side)
  float pitch_deg = 18.0f;  ///< above the x–z plane
  float distance = 4.0f;    ///< [m]
  [[nodiscard]] QVector3D eye() const;
  static OrbitCamera preset(ViewPreset view);
};

class BoardView3D;

/// The OpenGL window that draws the scene (inside BoardView3D's window container). A QOpenGLWindow
/// and not a QOpenGLWidget: a QOpenGLWidget makes Qt compose the whole top-level window with
/// OpenGL on every frame (on Mesa llvmpipe that composition cost more than the scene itself,
/// docs/benchmarks.md "Operator application: frame rate of the window"); a native GL child
/// window swaps only its own pixels and the widgets around it stay raster.
class BoardGlWindow : public QOpenGLWindow, protected QOpenGLExtraFunctions {
 public:
  BoardGlWindow(BoardView3D* owner, const model::RobotParams& robot,
                const model::BoardParams& board);
  ~BoardGlWindow() override;

  void setScene(const SceneFrame& scene);
  void setView(ViewPreset view);
  [[nodiscard]] const OrbitCamera& camera() const { return camera_; }
  [[nodiscard]] bool ready() const { return ready_; }
  /// The world radius [m] that `pixels` on the screen span at `p` from the current camera
  /// (the flying dart is drawn at least this size in every view: issue 19).
  [[nodiscard]] float screen_radius(const Vec3& p, float pixels) const;
  /// The tracked dart's tip positions of the current (or last) flight, oldest first.
  [[nodiscard]] const std::vector<Vec3>& dart_trail() const { return trail_; }
  static constexpr std::size_t kTrailPoints = 90;  ///< ≈ 0.25 s at 360 Hz
  [[nodiscard]] const FrameRateMeter& meter() const { return meter_; }
  /// Renders the current scene into an offscreen framebuffer and returns it (empty while the
  /// window is not exposed). QOpenGLWindow::grabFramebuffer() would return the last frame shown.
  [[nodiscard]] QImage render_image();

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void wheelEvent(QWheelEvent*) override;

 private:
  struct TexVertex {
    float p[3];
    float uv[2];
  };
  using Mesh = GlMesh;
  using Vertex = GlVertex;

  void build_static_geometry();
  void build_dynamic_geometry();
  void draw(QOpenGLBuffer& vbo, QOpenGLVertexArrayObject& vao, const Mesh& mesh, GLenum mode,
            const QMatrix4x4& mvp, const QMatrix4x4& view);
  void paint_overlay(QPainter& p);

  BoardView3D* owner_;
  model::RobotParams robot_;
  model::Dartboard board_;
  SceneFrame scene_;
  std::vector<Vec3> trail_;  ///< dart_trail()
  OrbitCamera camera_;
  bool ready_ = false;

  std::unique_ptr<QOpenGLShaderProgram> lit_, textured_;
  std::unique_ptr<QOpenGLTexture> board_texture_;
  QOpenGLBuffer static_tri_vbo_, static_line_vbo_, dyn_tri_vbo_, dyn_line_vbo_, board_vbo_;
  QOpenGLVertexArrayObject static_tri_vao_, static_line_vao_, dyn_tri_vao_, dyn_line_vao_,
      board_vao_;
  Mesh static_tris_, static_lines_, dyn_tris_, dyn_lines_;
  std::vector<TexVertex> board_face_;

  QPoint last_mouse_;
  FrameRateMeter meter_;
  QPaintDevice* overlay_device_ = nullptr;  ///< render_image(): the overlay's target
};

/// The 3D view as a widget: a window container around a BoardGlWindow.
class BoardView3D : public QWidget {
  Q_OBJECT

 public:
  BoardView3D(const model::RobotParams& robot, const model::BoardParams& board,
              QWidget* parent = nullptr);
  ~BoardView3D() override;

  void setScene(const SceneFrame& scene) { gl_->setScene(scene); }
  void setView(ViewPreset view) { gl_->setView(view); }
  [[nodiscard]] const OrbitCamera& camera() const { return gl_->camera(); }
  /// True once initializeGL compiled the shaders (false: the owner should show the 2D view).
  [[nodiscard]] bool ready() const { return gl_->ready(); }
  /// Frames presented per second (counted on frameSwapped, i.e. frames drawn, not timer ticks).
  [[nodiscard]] double frames_per_second() const { return gl_->meter().rate(); }
  /// Frames presented since construction.
  [[nodiscard]] qint64 frames_drawn() const { return gl_->meter().frames(); }
  /// The view as an image (renders a frame; empty while the view is not shown).
  [[nodiscard]] QImage grabFramebuffer() { return gl_->render_image(); }
  [[nodiscard]] const std::vector<Vec3>& dart_trail() const { return gl_->dart_trail(); }

  QSize sizeHint() const override { return {900, 640}; }

 signals:
  /// initializeGL failed (no context, shader compile error): the reason in plain words.
  void glFailed(const QString& reason);

 private:
  BoardGlWindow* gl_;  ///< owned by the window container
};

}  // namespace dartcatch::ui
