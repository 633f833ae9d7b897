#include "ui/board_painter.hpp"

#include <QFont>
#include <QPainter>
#include <QPen>
#include <cmath>
#include <numbers>

namespace dartcatch::ui {
namespace {

constexpr double kSegmentSpan = 2.0 * std::numbers::pi / model::kNumSegments;  // 18°
constexpr int kArcSamples = 12;  // polygon points per 18° arc: smooth at 1000 px board size

// Board polar (r, φ) → Cartesian, φ counter-clockwise from 12 o'clock (dartboard.hpp).
QPointF polar(double r, double phi) { return {-r * std::sin(phi), r * std::cos(phi)}; }

int segment_index(const model::Dartboard& board, int number) {
  const auto& seg = board.params().segments;
  for (int i = 0; i < model::kNumSegments; ++i) {
    if (seg[static_cast<std::size_t>(i)] == number) return i;
  }
  return 0;
}

const QColor kBlack(0x1b, 0x1b, 0x1b);
const QColor kCream(0xee, 0xe3, 0xc4);
const QColor kRed(0xd0, 0x28, 0x2e);
const QColor kGreen(0x1f, 0x8a, 0x4c);
const QColor kFace(0x10, 0x10, 0x10);
const QColor kWire(0xb8, 0xbc, 0xc2);

}  // namespace

QPainterPath area_path(const model::Dartboard& board, const model::TargetArea& area) {
  QPainterPath path;
  const auto radii = board.ring_radii(area.ring);
  if (area.ring == model::Ring::kBull) {
    path.addEllipse(QPointF(0, 0), radii[1], radii[1]);
    return path;
  }
  if (area.ring == model::Ring::kOuterBull) {
    path.addEllipse(QPointF(0, 0), radii[1], radii[1]);
    path.addEllipse(QPointF(0, 0), radii[0], radii[0]);
    path.setFillRule(Qt::OddEvenFill);
    return path;
  }
  if (!model::is_target(area)) return path;
  const double centre = board.segment_angle(area.number);
  const double a0 = centre - kSegmentSpan / 2, a1 = centre + kSegmentSpan / 2;
  QPolygonF poly;
  for (int k = 0; k <= kArcSamples; ++k) {
    poly << polar(radii[1], a0 + (a1 - a0) * k / kArcSamples);
  }
  for (int k = kArcSamples; k >= 0; --k) {
    poly << polar(radii[0], a0 + (a1 - a0) * k / kArcSamples);
  }
  path.addPolygon(poly);
  path.closeSubpath();
  return path;
}

QColor area_color(const model::Dartboard& board, const model::TargetArea& area) {
  switch (area.ring) {
    case model::Ring::kBull:
      return kRed;
    case model::Ring::kOuterBull:
      return kGreen;
    case model::Ring::kInnerSingle:
    case model::Ring::kOuterSingle:
      return segment_index(board, area.number) % 2 == 0 ? kBlack : kCream;
    case model::Ring::kTriple:
    case model::Ring::kDouble:
      return segment_index(board, area.number) % 2 == 0 ? kRed : kGreen;
    default:
      return kFace;
  }
}

QTransform board_to_pixels(const QPointF& centre, double pixels_per_metre) {
  return QTransform(pixels_per_metre, 0, 0, -pixels_per_metre, centre.x(), centre.y());
}

void paint_board(QPainter& painter, const model::Dartboard& board, const QTransform& to_pixels,
                 const BoardPaintOptions& options) {
  painter.save();
  painter.setRenderHint(QPainter::Antialiasing, true);
  const auto& p = board.params();
  const double scale = std::sqrt(std::abs(to_pixels.determinant()));  // px per metre

  // Face (number ring) and a thin outer rim.
  QPainterPath face;
  face.addEllipse(QPointF(0, 0), p.face_radius, p.face_radius);
  painter.setPen(QPen(QColor(0x3a, 0x3a, 0x3a), std::max(1.0, 0.004 * scale)));
  painter.setBrush(kFace);
  painter.drawPath(to_pixels.map(face));

  const QPen wire(kWire, std::max(0.6, 0.0012 * scale));
  for (const model::TargetArea& area : model::all_target_areas()) {
    QColor fill = area_color(board, area);
    if (options.hovered && *options.hovered == area)
      fill = fill.lighter(fill.value() < 60 ? 260 : 135);
    painter.setPen(wire);
    painter.setBrush(fill);
    painter.drawPath(to_pixels.map(area_path(board, area)));
  }

  if (options.numbers) {
    QFont font("DejaVu Sans");
    font.setBold(true);
    font.setPixelSize(std::max(6, static_cast<int>(std::lround(0.030 * scale))));
    painter.setFont(font);
    painter.setPen(QColor(0xf2, 0xf2, 0xf2));
    const double r_text = 0.5 * (p.double_outer_radius + p.face_radius);
    const double box = 0.05 * scale;
    for (int number : p.segments) {
      const QPointF c = to_pixels.map(polar(r_text, board.segment_angle(number)));
      painter.drawText(QRectF(c.x() - box / 2, c.y() - box / 2, box, box), Qt::AlignCenter,
                       QString::number(number));
    }
  }

  if (options.selected && model::is_target(*options.selected)) {
    const QPainterPath sel = to_pixels.map(area_path(board, *options.selected));
    painter.setBrush(QColor(0x22, 0xd3, 0xee, 110));
    painter.setPen(QPen(QColor(0x22, 0xd3, 0xee), std::max(2.0, 0.005 * scale)));
    painter.drawPath(sel);
    // Target point of the area (Sect. 6.6) as a small cross.
    const QPointF t = to_pixels.map(QPointF(board.target_position(*options.selected).x(),
                                            board.target_position(*options.selected).y()));
    const double h = std::max(4.0, 0.006 * scale);
    painter.setPen(QPen(Qt::white, std::max(1.5, 0.002 * scale)));
    painter.drawLine(QPointF(t.x() - h, t.y()), QPointF(t.x() + h, t.y()));
    painter.drawLine(QPointF(t.x(), t.y() - h), QPointF(t.x(), t.y() + h));
  }
  painter.restore();
}

QImage board_image(const model::Dartboard& board, int size) {
  QImage image(size, size, QImage::Format_RGBA8888_Premultiplied);
  image.fill(Qt::transparent);
  QPainter painter(&image);
  const double scale = 0.5 * size / board.params().face_radius;
  paint_board(painter, board, board_to_pixels(QPointF(size / 2.0, size / 2.0), scale));
  painter.end();
  return image;
}

}  // namespace dartcatch::ui
