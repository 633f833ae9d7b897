#include "ui/board_view_3d.hpp"

#include <QGuiApplication>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions>
#include <QOpenGLPaintDevice>
#include <QPainter>
#include <QShortcut>
#include <QSurfaceFormat>
#include <QToolButton>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "ui/board_painter.hpp"
#include "ui/board_view_2d.hpp"
#include "ui/style.hpp"

namespace dartcatch::ui {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kFloorY = -1.73f;  // regulation bull height above the floor [m]
constexpr float kOcheZ = 2.37f;    // oche distance from the board face [m]
constexpr float kBoardThickness = 0.035f;
constexpr float kDrumHeight = 0.06f;

const char* kLitVertex = R"(#version 330 core
layout(location = 0) in vec3 pos;
layout(location = 1) in vec3 nrm;
layout(location = 2) in vec4 col;
uniform mat4 mvp;
uniform mat3 normal_view;
out vec3 v_n;
out vec4 v_c;
void main() {
  gl_Position = mvp * vec4(pos, 1.0);
  v_n = normal_view * nrm;
  v_c = col;
})";
const char* kLitFragment = R"(#version 330 core
in vec3 v_n;
in vec4 v_c;
out vec4 frag;
void main() {
  float len = length(v_n);
  if (len < 0.5) { frag = v_c; return; }
  vec3 n = v_n / len;
  float d = abs(dot(n, normalize(vec3(0.35, 0.55, 1.0))));
  float rim = pow(1.0 - abs(n.z), 3.0) * 0.15;
  frag = vec4(v_c.rgb * (0.32 + 0.68 * d) + rim, v_c.a);
})";
const char* kTexVertex = R"(#version 330 core
layout(location = 0) in vec3 pos;
layout(location = 1) in vec2 uv;
uniform mat4 mvp;
out vec2 v_uv;
void main() { gl_Position = mvp * vec4(pos, 1.0); v_uv = uv; })";
const char* kTexFragment = R"(#version 330 core
in vec2 v_uv;
uniform sampler2D tex;
out vec4 frag;
void main() {
  vec4 c = texture(tex, v_uv);
  if (c.a < 0.5) discard;
  frag = vec4(c.rgb / max(c.a, 1e-3) * 0.95, 1.0);
})";

}  // namespace

QVector3D OrbitCamera::eye() const {
  const float yaw = yaw_deg * kPi / 180.0f, pitch = pitch_deg * kPi / 180.0f;
  return focus + distance * V3(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                               std::cos(pitch) * std::cos(yaw));
}

OrbitCamera OrbitCamera::preset(ViewPreset view) {
  OrbitCamera c;
  switch (view) {
    case ViewPreset::kOverview:
      break;
    case ViewPreset::kThrower:  // from behind the oche, at eye height
      c.focus = {0.0f, 0.0f, 0.0f};
      c.yaw_deg = 0.0f;
      c.pitch_deg = 3.0f;
      c.distance = 3.2f;
      break;
    case ViewPreset::kSide:  // the flight in profile, board on the left
      c.focus = {0.0f, 0.0f, 1.0f};
      c.yaw_deg = 90.0f;
      c.pitch_deg = 6.0f;
      c.distance = 5.6f;
      break;
    case ViewPreset::kTop:
      c.focus = {0.0f, 0.0f, 1.0f};
      c.yaw_deg = 0.0f;
      c.pitch_deg = 88.0f;
      c.distance = 4.4f;
      break;
  }
  return c;
}

BoardGlWindow::BoardGlWindow(BoardView3D* owner, const model::RobotParams& robot,
                             const model::BoardParams& board)
    : owner_(owner), robot_(robot), board_(board) {
  set_cable_geometry(scene_, robot_, board_.params().surface_z, Pose::Zero());
  connect(this, &QOpenGLWindow::frameSwapped, this, [this] { meter_.frame(); });
  QSurfaceFormat f = QSurfaceFormat::defaultFormat();
  f.setSamples(gl_samples());
  setFormat(f);
  // Keys stay with the main window (its shortcuts: 1–4, Space, T); the mouse orbits here.
  setFlag(Qt::WindowDoesNotAcceptFocus);
}

BoardView3D::BoardView3D(const model::RobotParams& robot, const model::BoardParams& board,
                         QWidget* parent)
    : QWidget(parent), gl_(new BoardGlWindow(this, robot, board)) {
  setMinimumSize(320, 240);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  QWidget* container = QWidget::createWindowContainer(gl_, this);
  container->setToolTip(tr("Left drag: orbit · right/middle drag: pan · wheel: zoom"));
  layout->addWidget(container);
}

BoardView3D::~BoardView3D() = default;

BoardGlWindow::~BoardGlWindow() {
  if (!ready_) return;
  makeCurrent();
  board_texture_.reset();
  for (auto* b :
       {&static_tri_vbo_, &static_line_vbo_, &dyn_tri_vbo_, &dyn_line_vbo_, &board_vbo_}) {
    b->destroy();
  }
  for (auto* a :
       {&static_tri_vao_, &static_line_vao_, &dyn_tri_vao_, &dyn_line_vao_, &board_vao_}) {
    a->destroy();
  }
  lit_.reset();
  textured_.reset();
  doneCurrent();
}

void BoardGlWindow::setScene(const SceneFrame& scene) {
  // The trail: the tracked dart's tip, kept after the flight until the next dart is tracked.
  if (scene.dart_tracked) {
    if (!scene_.dart_tracked) trail_.clear();
    if (trail_.empty() || (trail_.back() - scene.dart[0]).norm() > 0.005) {
      if (trail_.size() == kTrailPoints) trail_.erase(trail_.begin());
      trail_.push_back(scene.dart[0]);
    }
  }
  scene_ = scene;
  update();
}

float BoardGlWindow::screen_radius(const Vec3& p, float pixels) const {
  constexpr float kHalfFov = 20.0f * kPi / 180.0f;  // proj.perspective(40°) in paintGL
  const float distance = (v3(p) - camera_.eye()).length();
  return pixels * 2.0f * distance * std::tan(kHalfFov) / float(std::max(1, height()));
}

void BoardGlWindow::setView(ViewPreset view) {
  camera_ = OrbitCamera::preset(view);
  update();
}

void BoardGlWindow::initializeGL() {
  if (!context() || !context()->isValid()) {
    emit owner_->glFailed(QObject::tr("no valid OpenGL context"));
    return;
  }
  const auto v = context()->format().version();
  if (v < qMakePair(3, 3)) {
    emit owner_->glFailed(
        QObject::tr("OpenGL %1.%2 found, 3.3 core needed").arg(v.first).arg(v.second));
    return;
  }
  initializeOpenGLFunctions();
  lit_ = std::make_unique<QOpenGLShaderProgram>();
  textured_ = std::make_unique<QOpenGLShaderProgram>();
  const bool ok = lit_->addShaderFromSourceCode(QOpenGLShader::Vertex, kLitVertex) &&
                  lit_->addShaderFromSourceCode(QOpenGLShader::Fragment, kLitFragment) &&
                  lit_->link() &&
                  textured_->addShaderFromSourceCode(QOpenGLShader::Vertex, kTexVertex) &&
                  textured_->addShaderFromSourceCode(QOpenGLShader::Fragment, kTexFragment) &&
                  textured_->link();
  if (!ok) {
    emit owner_->glFailed(
        QObject::tr("shader compilation failed: %1 %2").arg(lit_->log(), textured_->log()));
    return;
  }
  board_texture_ = std::make_unique<QOpenGLTexture>(board_image(board_, 1024));
  board_texture_->setMinificationFilter(QOpenGLTexture::LinearMipMapLinear);
  board_texture_->setMagnificationFilter(QOpenGLTexture::Linear);
  board_texture_->setWrapMode(QOpenGLTexture::ClampToEdge);

  for (auto* b : {&static_tri_vbo_, &static_line_vbo_, &dyn_tri_vbo_, &dyn_line_vbo_}) {
    b->setUsagePattern(QOpenGLBuffer::DynamicDraw);
  }
  auto setup = [&](QOpenGLVertexArrayObject& vao, QOpenGLBuffer& vbo) {
    vao.create();
    vao.bind();
    vbo.create();
    vbo.bind();
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, p)));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, n)));
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, c)));
    vao.release();
  };
  setup(static_tri_vao_, static_tri_vbo_);
  setup(static_line_vao_, static_line_vbo_);
  setup(dyn_tri_vao_, dyn_tri_vbo_);
  setup(dyn_line_vao_, dyn_line_vbo_);
  board_vao_.create();
  board_vao_.bind();
  board_vbo_.create();
  board_vbo_.bind();
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(TexVertex),
                        reinterpret_cast<void*>(offsetof(TexVertex, p)));
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(TexVertex),
                        reinterpret_cast<void*>(offsetof(TexVertex, uv)));
  board_vao_.release();

  build_static_geometry();
  static_tri_vbo_.bind();
  static_tri_vbo_.allocate(static_tris_.data(), int(static_tris_.size() * sizeof(Vertex)));
  static_line_vbo_.bind();
  static_line_vbo_.allocate(static_lines_.data(), int(static_lines_.size() * sizeof(Vertex)));
  ready_ = true;
}

void BoardGlWindow::resizeGL(int, int) {}

void BoardGlWindow::build_static_geometry() {
  static_tris_.clear();
  static_lines_.clear();
  const float zp = float(board_.params().surface_z);
  const float zf = zp + float(kDrumDepth) - 0.05f;  // frame plane, behind the winches

  // Floor grid (0.25 m), the oche line and the board's plumb line.
  const QColor grid = style::kGrid, grid_major(0x4b, 0x55, 0x63);
  for (int i = -8; i <= 8; ++i) {
    const float x = 0.25f * i;
    add_line(static_lines_, {x, kFloorY, -1.0f}, {x, kFloorY, 3.0f},
             i % 4 == 0 ? grid_major : grid);
  }
  for (int i = -4; i <= 12; ++i) {
    const float z = 0.25f * i;
    add_line(static_lines_, {-2.0f, kFloorY, z}, {2.0f, kFloorY, z},
             i % 4 == 0 ? grid_major : grid);
  }
  add_box(static_tris_, {0.0f, kFloorY + 0.01f, kOcheZ}, {0.3f, 0.01f, 0.02f},
          QColor(0xd9, 0x77, 0x06));

  // Aluminium frame: two posts, top and lower cross beams, brackets to the three stations.
  const QColor alu = style::kFrame;
  const float post_x = 1.38f, top_y = 1.38f, beam = 0.022f;
  add_box(static_tris_, {-post_x, 0.5f * (kFloorY + top_y), zf},
          {beam, 0.5f * (top_y - kFloorY), beam}, alu);
  add_box(static_tris_, {post_x, 0.5f * (kFloorY + top_y), zf},
          {beam, 0.5f * (top_y - kFloorY), beam}, alu);
  add_box(static_tris_, {0.0f, top_y, zf}, {post_x + beam, beam, beam}, alu);
  add_box(static_tris_, {0.0f, -1.05f, zf}, {post_x, beam, beam}, alu);
  // Feet.
  for (float x : {-post_x, post_x}) {
    add_box(static_tris_, {x, kFloorY + 0.01f, zf + 0.2f}, {0.03f, 0.01f, 0.45f}, alu.darker(130));
  }
  // Winch stations: pairs of anchors (robot.yaml), each a motor + drum block, bracketed to the
  // frame along the station's outward direction.
  const QColor motor(0x4b, 0x55, 0x63), drum(0xc0, 0xc6, 0xcc);
  for (int i = 0; i < kNumCables; i += 2) {
    const Vec3 a = scene_.anchor[size_t(i)], b = scene_.anchor[size_t(i + 1)];
    const V3 mid = 0.5f * (v3(a) + v3(b));
    const V3 out = V3(mid.x(), mid.y(), 0).normalized();
    // Bracket to the nearest frame member.
    V3 to;
    if (mid.y() > 0.8f) {
      to = {mid.x(), top_y, zf};
    } else {
      to = {mid.x() > 0 ? post_x : -post_x, mid.y(), zf};
    }
    add_tube(static_tris_, V3(mid.x(), mid.y(), zf) + 0.06f * out, to, 0.018f, alu.darker(115), 8);
    add_box(static_tris_, V3(mid.x(), mid.y(), zf) + 0.04f * out, {0.05f, 0.05f, 0.02f},
            alu.darker(120));
    for (const Vec3& anchor : {a, b}) {
      const V3 p = v3(anchor);
      add_box(static_tris_, p + 0.05f * out + V3(0, 0, -0.02f), {0.035f, 0.035f, 0.035f}, motor);
      add_cylinder_z(static_tris_, p.x(), p.y(), p.z() - 0.012f, p.z() + 0.012f, 0.018f, drum,
                     drum.darker(110), 16);
    }
  }
}

void BoardGlWindow::build_dynamic_geometry() {
  dyn_tris_.clear();
  dyn_lines_.clear();
  const float zp = float(board_.params().surface_z);
  const Pose& x = scene_.board_pose;
  const float r_face = float(board_.params().face_radius);
  const double face = board_.params().face_radius;

  // Board body (behind the face) and the winch drum.
  add_cylinder_z(dyn_tris_, float(x[0]), float(x[1]), zp - kBoardThickness, zp - 0.0005f, r_face,
                 QColor(0x2a, 0x2a, 0x2a), QColor(0x22, 0x22, 0x22), 64);
  float gz0 = 1e9f, gz1 = -1e9f;
  for (const auto& c : robot_.cables) {
    gz0 = std::min(gz0, float(c.groove_z));
    gz1 = std::max(gz1, float(c.groove_z));
  }
  const float drum_z0 = zp + float(kDrumDepth) + gz0 - 0.006f;
  const float drum_z1 = std::min(zp - kBoardThickness, zp + float(kDrumDepth) + gz1 + 0.006f);
  add_cylinder_z(dyn_tris_, float(x[0]), float(x[1]), drum_z0, drum_z1, float(robot_.disk_radius),
                 QColor(0x9c, 0xa3, 0xaf), QColor(0x6b, 0x72, 0x7b), 64);

  // Cables coloured by tension.
  for (int i = 0; i < kNumCables; ++i) {
    const QColor c = style::tension_color(scene_.force[i], scene_.tau_min, scene_.tau_max);
    add_tube(dyn_tris_, v3(scene_.anchor[size_t(i)]), v3(scene_.attach[size_t(i)]), 0.0045f, c, 8);
  }

  // Shaped set-point as a ring just in front of the face.
  if (scene_.show_setpoint) {
    const Pose& s = scene_.board_setpoint;
    add_ring_z(dyn_tris_, V3(float(s[0]), float(s[1]), zp + 0.004f), r_face + 0.004f,
               r_face + 0.012f, style::kSetpoint, 64);
  }

  // Camera data: raw markers, the dart, its predicted path, impact and target.
  for (int i = 0; i < std::min(scene_.raw_count, kMaxRawMarkers); ++i) {
    add_sphere(dyn_tris_, v3(scene_.raw[size_t(i)]), 0.006f, style::kRawMarker, 5, 8);
  }
  // The dart at least a few pixels wide whatever the view (a real one is 7 mm thick), and its
  // trail.
  for (std::size_t i = 1; i < trail_.size(); ++i) {
    add_tube(dyn_tris_, v3(trail_[i - 1]), v3(trail_[i]),
             std::max(0.0015f, screen_radius(trail_[i], 1.2f)), style::kDart, 6);
  }
  if (scene_.dart_tracked) {
    add_tube(dyn_tris_, v3(scene_.dart[0]), v3(scene_.dart[2]),
             std::max(0.0025f, screen_radius(scene_.dart[1], 2.0f)), QColor(0xe5, 0xe7, 0xeb), 6);
    for (const Vec3& p : scene_.dart) {
      add_sphere(dyn_tris_, v3(p), std::max(0.008f, screen_radius(p, 3.5f)), style::kDart, 6, 10);
    }
  }
  // The darts in the board: barrel and shaft, and the flights as a short wide tube.
  for (std::size_t i = 0; i < std::size_t(std::min(scene_.stuck_count, 3)); ++i) {
    add_tube(dyn_tris_, v3(scene_.stuck_tip[i]), v3(scene_.stuck_flights[i]),
             std::max(0.0035f, screen_radius(scene_.stuck_tip[i], 1.5f)), QColor(0xd1, 0xd5, 0xdb),
             6);
    add_tube(dyn_tris_, v3(scene_.stuck_flights[i]), v3(scene_.stuck_back[i]),
             std::max(0.004f, float(scene_.flight_radius)), style::kDart, 8);
  }
  for (int i = 1; i < std::min(scene_.path_count, kMaxPathPoints); ++i) {
    add_tube(dyn_tris_, v3(scene_.path[size_t(i - 1)]), v3(scene_.path[size_t(i)]), 0.002f,
             style::kPath, 6);
  }
  if (scene_.impact_valid) {
    const V3 p = v3(scene_.impact) + V3(0, 0, 0.003f);
    add_sphere(dyn_tris_, p, 0.009f, style::kImpact, 6, 12);
    add_ring_z(dyn_tris_, p, 0.016f, 0.021f, style::kImpact, 32);
  }
  if (scene_.rerun_impact_valid) {  // replay: the re-run's prediction, a hollow ring
    const V3 p = v3(scene_.rerun_impact) + V3(0, 0, 0.004f);
    add_ring_z(dyn_tris_, p, 0.011f, 0.016f, style::kRerun, 32);
    add_sphere(dyn_tris_, p, 0.004f, style::kRerun, 5, 10);
  }
  if (scene_.rerun_board_valid) {  // replay: the re-run's board
    add_ghost_board(dyn_tris_, scene_.rerun_board, zp, r_face, style::kRerun);
  }
  if (scene_.target_set) {
    const V3 p = v3(scene_.target) + V3(0, 0, 0.002f);
    add_ring_z(dyn_tris_, p, 0.010f, 0.015f, style::kAccent, 32);
    add_line(dyn_lines_, p + V3(-0.025f, 0, 0), p + V3(0.025f, 0, 0), style::kAccent);
    add_line(dyn_lines_, p + V3(0, -0.025f, 0), p + V3(0, 0.025f, 0), style::kAccent);
  }
  if (scene_.has_outcome) {
    add_sphere(dyn_tris_, v3(scene_.outcome) + V3(0, 0, 0.004f), 0.006f, QColor(Qt::white), 5, 10);
  }

  // Board face: a textured disk at the pose (board point (bx, by) → texture (½ + bx/2R, ½ −
  // by/2R)).
  board_face_.clear();
  const int sides = 96;
  const Vec3 centre = board_to_world(x, Vec2::Zero(), zp);
  auto vertex = [&](double bx, double by) {
    const Vec3 w = board_to_world(x, Vec2(bx, by), zp);
    return TexVertex{{float(w.x()), float(w.y()), float(w.z())},
                     {float(0.5 + bx / (2 * face)), float(0.5 - by / (2 * face))}};
  };
  for (int k = 0; k < sides; ++k) {
    const double t0 = 2 * std::numbers::pi * k / sides, t1 = 2 * std::numbers::pi * (k + 1) / sides;
    board_face_.push_back(
        TexVertex{{float(centre.x()), float(centre.y()), float(centre.z())}, {0.5f, 0.5f}});
    board_face_.push_back(vertex(face * std::cos(t0), face * std::sin(t0)));
    board_face_.push_back(vertex(face * std::cos(t1), face * std::sin(t1)));
  }
}

void BoardGlWindow::draw(QOpenGLBuffer& vbo, QOpenGLVertexArrayObject& vao, const Mesh& mesh,
                         GLenum mode, const QMatrix4x4& mvp, const QMatrix4x4& view) {
  if (mesh.empty()) return;
  lit_->bind();
  lit_->setUniformValue("mvp", mvp);
  lit_->setUniformValue("normal_view", view.normalMatrix());
  vao.bind();
  vbo.bind();
  glDrawArrays(mode, 0, GLsizei(mesh.size()));
  vao.release();
}

void BoardGlWindow::paintGL() {
  glClearColor(float(style::kBackground.redF()), float(style::kBackground.greenF()),
               float(style::kBackground.blueF()), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!ready_) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);

  QMatrix4x4 proj, view;
  const float aspect = float(width()) / float(std::max(1, height()));
  proj.perspective(40.0f, aspect, 0.05f, 60.0f);
  const bool top = camera_.pitch_deg > 80.0f;
  view.lookAt(camera_.eye(), camera_.focus, top ? V3(0, 0, -1) : V3(0, 1, 0));
  const QMatrix4x4 mvp = proj * view;

  build_dynamic_geometry();
  draw(static_tri_vbo_, static_tri_vao_, static_tris_, GL_TRIANGLES, mvp, view);
  draw(static_line_vbo_, static_line_vao_, static_lines_, GL_LINES, mvp, view);
  dyn_tri_vbo_.bind();
  dyn_tri_vbo_.allocate(dyn_tris_.data(), int(dyn_tris_.size() * sizeof(Vertex)));
  dyn_line_vbo_.bind();
  dyn_line_vbo_.allocate(dyn_lines_.data(), int(dyn_lines_.size() * sizeof(Vertex)));
  draw(dyn_tri_vbo_, dyn_tri_vao_, dyn_tris_, GL_TRIANGLES, mvp, view);
  draw(dyn_line_vbo_, dyn_line_vao_, dyn_lines_, GL_LINES, mvp, view);

  textured_->bind();
  textured_->setUniformValue("mvp", mvp);
  textured_->setUniformValue("tex", 0);
  glActiveTexture(GL_TEXTURE0);
  board_texture_->bind();
  board_vao_.bind();
  board_vbo_.bind();
  board_vbo_.allocate(board_face_.data(), int(board_face_.size() * sizeof(TexVertex)));
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(board_face_.size()));
  board_vao_.release();
  board_texture_->release();
  textured_->release();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  if (overlay_device_ != nullptr) {
    QPainter p(overlay_device_);
    paint_overlay(p);
  } else {
    QPainter p(this);
    paint_overlay(p);
  }
}

QImage BoardGlWindow::render_image() {
  if (!ready_ || !isExposed()) return {};
  makeCurrent();
  const QSize px = size() * devicePixelRatio();
  QOpenGLFramebufferObject fbo(px, QOpenGLFramebufferObject::CombinedDepthStencil);
  fbo.bind();
  QOpenGLPaintDevice device(px);
  device.setDevicePixelRatio(devicePixelRatio());
  overlay_device_ = &device;
  glViewport(0, 0, px.width(), px.height());
  paintGL();
  overlay_device_ = nullptr;
  fbo.release();
  QImage image = fbo.toImage();
  doneCurrent();
  return image;
}

void BoardGlWindow::paint_overlay(QPainter& p) {
  p.setRenderHint(QPainter::Antialiasing);
  QFont f = QGuiApplication::font();
  f.setPixelSize(12);
  p.setFont(f);
  // Tension colour bar, bottom left.
  const QRectF bar(16, height() - 34, 180, 10);
  QLinearGradient g(bar.topLeft(), bar.topRight());
  for (int i = 0; i <= 10; ++i) {
    const double tau = scene_.tau_min + (scene_.tau_max - scene_.tau_min) * i / 10.0;
    g.setColorAt(i / 10.0, style::tension_color(tau, scene_.tau_min, scene_.tau_max));
  }
  p.fillRect(bar, g);
  p.setPen(style::kTextDim);
  p.drawText(QPointF(bar.left(), bar.top() - 6), tr("cable tension τ [N]"));
  p.drawText(QRectF(bar.left(), bar.bottom() + 2, 60, 16), Qt::AlignLeft,
             QString::number(scene_.tau_min, 'f', 0));
  p.drawText(QRectF(bar.right() - 60, bar.bottom() + 2, 60, 16), Qt::AlignRight,
             QString::number(scene_.tau_max, 'f', 0));
  // Legend, bottom right.
  struct Item {
    QColor c;
    QString text;
  };
  const Item items[] = {
      {style::kDart, tr("dart markers")},         {style::kPath, tr("predicted path")},
      {style::kImpact, tr("predicted impact")},   {style::kAccent, tr("target point")},
      {style::kSetpoint, tr("shaped set-point")}, {style::kRerun, tr("re-run impact")}};
  const int shown = int(std::size(items)) - (scene_.rerun_impact_valid ? 0 : 1);
  double y = height() - 16.0 - 16.0 * (shown - 1);
  for (int k = 0; k < shown; ++k) {
    const Item& it = items[k];
    p.setPen(Qt::NoPen);
    p.setBrush(it.c);
    p.drawEllipse(QPointF(width() - 130, y - 4), 4, 4);
    p.setPen(style::kTextDim);
    p.drawText(QPointF(width() - 120, y), it.text);
    y += 16;
  }
  // Pose read-out, top left.
  const Pose& x = scene_.board_pose;
  p.setPen(style::kText);
  p.drawText(QPointF(16, 22),
             tr("board  x %1 mm   y %2 mm   φ %3°")
                 .arg(style::fixed(x[0] * 1e3, 1, 6), style::fixed(x[1] * 1e3, 1, 6),
                      style::fixed(x[2] * 180.0 / std::numbers::pi, 1, 6)));
}

void BoardGlWindow::mousePressEvent(QMouseEvent* e) { last_mouse_ = e->position().toPoint(); }

void BoardGlWindow::mouseMoveEvent(QMouseEvent* e) {
  const QPoint d = e->position().toPoint() - last_mouse_;
  last_mouse_ = e->position().toPoint();
  if (e->buttons() & Qt::LeftButton) {
    camera_.yaw_deg -= 0.4f * float(d.x());
    camera_.pitch_deg = std::clamp(camera_.pitch_deg + 0.4f * float(d.y()), -85.0f, 88.0f);
  } else if (e->buttons() & (Qt::RightButton | Qt::MiddleButton)) {
    const V3 fwd = (camera_.focus - camera_.eye()).normalized();
    V3 right = V3::crossProduct(fwd, V3(0, 1, 0)).normalized();
    if (right.lengthSquared() < 0.5f) right = V3(1, 0, 0);
    const V3 up = V3::crossProduct(right, fwd).normalized();
    const float k = camera_.distance * 0.0015f;
    camera_.focus += (-float(d.x()) * right + float(d.y()) * up) * k;
  }
  update();
}

void BoardGlWindow::wheelEvent(QWheelEvent* e) {
  const float steps = float(e->angleDelta().y()) / 120.0f;
  camera_.distance = std::clamp(camera_.distance * std::pow(0.88f, steps), 0.4f, 20.0f);
  update();
}

}  // namespace dartcatch::ui
