#include "ui/board_view_2d.hpp"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "ui/board_painter.hpp"
#include "ui/style.hpp"

namespace dartcatch::ui {

BoardView2D::BoardView2D(const model::RobotParams& robot, const model::BoardParams& board,
                         QWidget* parent)
    : QWidget(parent), robot_(robot), board_(board), board_image_(board_image(board_, 768)) {
  setMinimumSize(320, 240);
  setAutoFillBackground(false);
  set_cable_geometry(scene_, robot_, board_.params().surface_z, Pose::Zero());
}

void BoardView2D::setScene(const SceneFrame& scene) {
  scene_ = scene;
  update();
}

void BoardView2D::setMessage(const QString& message) {
  message_ = message;
  update();
}

void BoardView2D::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.setRenderHint(QPainter::SmoothPixmapTransform);
  p.fillRect(rect(), style::kBackground);

  // Fit the anchor stations (±1.25 m) into the widget; y up.
  const double extent = 1.30;
  const double scale = 0.5 * std::min(width(), height() - 30) / extent;
  const QPointF centre(width() / 2.0, 30 + (height() - 30) / 2.0);
  const QTransform T = board_to_pixels(centre, scale);
  auto px = [&](const Vec3& v) { return T.map(QPointF(v.x(), v.y())); };

  // Grid every 0.25 m.
  p.setPen(QPen(style::kGrid, 1));
  for (int i = -5; i <= 5; ++i) {
    p.drawLine(T.map(QPointF(0.25 * i, -extent)), T.map(QPointF(0.25 * i, extent)));
    p.drawLine(T.map(QPointF(-extent, 0.25 * i)), T.map(QPointF(extent, 0.25 * i)));
  }
  // Workspace circle.
  p.setPen(QPen(style::kTextDim, 1, Qt::DashLine));
  p.setBrush(Qt::NoBrush);
  p.drawEllipse(centre, robot_.workspace_radius * scale, robot_.workspace_radius * scale);

  // Cables and anchors.
  for (int i = 0; i < kNumCables; ++i) {
    p.setPen(QPen(style::tension_color(scene_.force[i], scene_.tau_min, scene_.tau_max), 2.5));
    p.drawLine(px(scene_.anchor[size_t(i)]), px(scene_.attach[size_t(i)]));
    p.setPen(QPen(style::kFrame, 1.5));
    p.setBrush(QColor(0x4b, 0x55, 0x63));
    p.drawRect(QRectF(px(scene_.anchor[size_t(i)]) - QPointF(6, 6), QSizeF(12, 12)));
  }
  // Drum.
  const Pose& x = scene_.board_pose;
  const QPointF c = T.map(QPointF(x[0], x[1]));
  p.setPen(QPen(QColor(0x6b, 0x72, 0x7b), 1));
  p.setBrush(QColor(0x9c, 0xa3, 0xaf));
  p.drawEllipse(c, robot_.disk_radius * scale, robot_.disk_radius * scale);
  // Board at its pose (image rotated by φ, counter-clockwise on screen).
  const double face = board_.params().face_radius * scale;
  p.save();
  p.translate(c);
  p.rotate(-x[2] * 180.0 / std::numbers::pi);
  p.drawImage(QRectF(-face, -face, 2 * face, 2 * face), board_image_);
  p.restore();
  if (scene_.rerun_board_valid) {  // replay: the re-run's board, a dashed ghost outline
    const Pose& g = scene_.rerun_board;
    p.save();
    p.translate(T.map(QPointF(g[0], g[1])));
    p.rotate(-g[2] * 180.0 / std::numbers::pi);
    p.setPen(QPen(style::kRerun, 2, Qt::DashLine));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(QPointF(0, 0), face, face);
    p.drawLine(QPointF(0, -0.1 * face), QPointF(0, -face));  // to the top of segment 20: φ
    p.restore();
  }
  if (scene_.show_setpoint) {
    p.setPen(QPen(style::kSetpoint, 1.5, Qt::DashLine));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(T.map(QPointF(scene_.board_setpoint[0], scene_.board_setpoint[1])), face + 4,
                  face + 4);
  }

  // Camera data projected on the board plane.
  p.setPen(Qt::NoPen);
  p.setBrush(style::kRawMarker);
  for (int i = 0; i < std::min(scene_.raw_count, kMaxRawMarkers); ++i) {
    p.drawEllipse(px(scene_.raw[size_t(i)]), 2.5, 2.5);
  }
  if (scene_.path_count > 1) {
    QPainterPath path(px(scene_.path[0]));
    for (int i = 1; i < std::min(scene_.path_count, kMaxPathPoints); ++i) {
      path.lineTo(px(scene_.path[size_t(i)]));
    }
    p.setPen(QPen(style::kPath, 1.5));
    p.setBrush(Qt::NoBrush);
    p.drawPath(path);
  }
  // The darts in the board, seen from the front: tip, and the flights' projection.
  for (std::size_t i = 0; i < std::size_t(std::min(scene_.stuck_count, 3)); ++i) {
    p.setPen(QPen(QColor(0xd1, 0xd5, 0xdb), 2));
    p.drawLine(px(scene_.stuck_tip[i]), px(scene_.stuck_back[i]));
    p.setPen(Qt::NoPen);
    p.setBrush(style::kDart);
    p.drawEllipse(px(scene_.stuck_back[i]), 3, 3);
    p.setBrush(QColor(0xd1, 0xd5, 0xdb));
    p.drawEllipse(px(scene_.stuck_tip[i]), 2.5, 2.5);
  }
  if (scene_.dart_tracked) {
    p.setPen(QPen(QColor(0xe5, 0xe7, 0xeb), 1.5));
    p.drawLine(px(scene_.dart[0]), px(scene_.dart[2]));
    p.setPen(Qt::NoPen);
    p.setBrush(style::kDart);
    for (const Vec3& m : scene_.dart) p.drawEllipse(px(m), 4, 4);
  }
  if (scene_.target_set) {
    const QPointF t = px(scene_.target);
    p.setPen(QPen(style::kAccent, 2));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(t, 7, 7);
    p.drawLine(t - QPointF(11, 0), t + QPointF(11, 0));
    p.drawLine(t - QPointF(0, 11), t + QPointF(0, 11));
  }
  if (scene_.impact_valid) {
    p.setPen(QPen(style::kImpact, 2));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(px(scene_.impact), 6, 6);
  }
  if (scene_.rerun_impact_valid) {  // replay: the re-run's prediction
    p.setPen(QPen(style::kRerun, 2, Qt::DashLine));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(px(scene_.rerun_impact), 9, 9);
  }

  // Banner and read-out.
  QFont f = font();
  f.setPixelSize(12);
  p.setFont(f);
  if (!message_.isEmpty()) {
    p.fillRect(QRectF(0, 0, width(), 26), QColor(0x78, 0x35, 0x0f));
    p.setPen(QColor(0xfe, 0xf3, 0xc7));
    p.drawText(QRectF(10, 0, width() - 20, 26), Qt::AlignVCenter | Qt::AlignLeft, message_);
  }
  p.setPen(style::kText);
  p.drawText(QPointF(14, 46),
             tr("front view (thrower)   board  x %1 mm   y %2 mm   φ %3°")
                 .arg(style::fixed(x[0] * 1e3, 1, 6), style::fixed(x[1] * 1e3, 1, 6),
                      style::fixed(x[2] * 180.0 / std::numbers::pi, 1, 6)));
  p.setPen(style::kTextDim);
  p.drawText(QPointF(14, height() - 12),
             tr("cable tension: blue %1 N → red %2 N   ·   dashed circle: workspace")
                 .arg(scene_.tau_min, 0, 'f', 0)
                 .arg(scene_.tau_max, 0, 'f', 0));
}

}  // namespace dartcatch::ui
