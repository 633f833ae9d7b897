#pragma once
// BoardView3D: the robot in 3D (issue 8 "3D view"), core-profile OpenGL 3.3 on QOpenGLWidget:
// frame and winch stations, six cables coloured by tension (blue at τ_min → red at τ_max), the
// drum and a segmented, numbered dartboard at the snapshot pose (texture from board_painter), the
// dart's markers and shaft, raw markers, the predicted path, impact and target points.
// Mouse: left drag orbits, right/middle drag pans, wheel zooms; presets: thrower, side, top.
// Draws the latest SceneFrame given to setScene(); the owner calls it from its UI timer.

#include <QHBoxLayout>
#include <QOpenGLBuffer>
#include <QOpenGLExtraFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLTexture>
#include <QOpenGLVertexArrayObject>
#include <QOpenGLWidget>
#include <QStackedWidget>
#include <QVector3D>
#include <memory>
#include <vector>

#include "model/dartboard.hpp"
#include "model/robot_params.hpp"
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

/// True if a core-profile OpenGL ≥ 3.3 context can be created here; `why` says why not.
/// DARTCATCH_NO_GL=1 in the environment forces false (tests of the fallback).
[[nodiscard]] bool opengl_available(QString* why = nullptr);

/// The default surface format of the application: core 3.3, depth buffer, 4× multisampling.
void set_default_gl_format();

class BoardView2D;
class BoardView3D;
/// The board views of a window, added to `stack`: the 2D view always, and the 3D view on top
/// unless `force_2d` or no OpenGL 3.3 core context can be made (`why_not` then says why).
struct BoardViews {
  BoardView2D* view2d = nullptr;
  BoardView3D* view3d = nullptr;
  QString why_not;
};
[[nodiscard]] BoardViews make_board_views(QStackedWidget* stack, const model::RobotParams& robot,
                                          const model::BoardParams& board, bool force_2d);
/// The preset buttons "Overview 1" … "Top 4" into `layout` (disabled when `view` is null), keys
/// 1–4 as shortcuts of `owner`; the buttons take no focus.
void add_view_presets(QHBoxLayout* layout, QWidget* owner, BoardView3D* view);

/// One vertex of the lit geometry; a zero normal draws the colour unlit (lines, overlays).
struct GlVertex {
  float p[3];
  float n[3];
  float c[4];
};
using GlMesh = std::vector<GlVertex>;

class BoardView3D : public QOpenGLWidget, protected QOpenGLExtraFunctions {
  Q_OBJECT

 public:
  BoardView3D(const model::RobotParams& robot, const model::BoardParams& board,
              QWidget* parent = nullptr);
  ~BoardView3D() override;

  void setScene(const SceneFrame& scene);
  void setView(ViewPreset view);
  [[nodiscard]] const OrbitCamera& camera() const { return camera_; }
  /// True once initializeGL compiled the shaders (false: the owner should show the 2D view).
  [[nodiscard]] bool ready() const { return ready_; }
  [[nodiscard]] double frames_per_second() const { return fps_; }

  QSize sizeHint() const override { return {900, 640}; }

 signals:
  /// initializeGL failed (no context, shader compile error): the reason in plain words.
  void glFailed(const QString& reason);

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
  void paint_overlay();

  model::RobotParams robot_;
  model::Dartboard board_;
  SceneFrame scene_;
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
  qint64 last_frame_ns_ = 0;
  double fps_ = 0.0;
};

}  // namespace dartcatch::ui
