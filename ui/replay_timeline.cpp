#include "ui/replay_timeline.hpp"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

#include "ui/style.hpp"

namespace dartcatch::ui {

ReplayTimeline::ReplayTimeline(QWidget* parent) : QWidget(parent) {
  setObjectName("replay_timeline");
  setMouseTracking(false);
  setCursor(Qt::PointingHandCursor);
  setToolTip(tr("Press or drag to scrub; a press on a marker jumps to its event"));
}

void ReplayTimeline::setRange(double begin, double end) {
  begin_ = begin;
  end_ = end > begin ? end : begin + 1e-3;
  update();
}
void ReplayTimeline::setTime(double t) {
  time_ = t;
  update();
}
void ReplayTimeline::setMarkers(std::vector<TimelineMarker> markers) {
  markers_ = std::move(markers);
  update();
}
void ReplayTimeline::setCursors(std::optional<double> a, std::optional<double> b) {
  cursor_a_ = a;
  cursor_b_ = b;
  update();
}

QRectF ReplayTimeline::track() const { return QRectF(14, 22, width() - 28, 12); }

double ReplayTimeline::xForTime(double t) const {
  const QRectF r = track();
  return r.left() + (t - begin_) / (end_ - begin_) * r.width();
}
double ReplayTimeline::timeForX(double x) const {
  const QRectF r = track();
  return begin_ + std::clamp((x - r.left()) / r.width(), 0.0, 1.0) * (end_ - begin_);
}

void ReplayTimeline::seek_at(double x, bool snap) {
  double t = timeForX(x);
  if (snap) {
    double best = kSnapPixels + 0.5;
    for (const TimelineMarker& m : markers_) {
      const double d = std::abs(xForTime(m.time) - x);
      if (d < best) {
        best = d;
        t = m.time;
      }
    }
  }
  emit seekRequested(t);
}

void ReplayTimeline::mousePressEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton) seek_at(e->position().x(), true);
}
void ReplayTimeline::mouseMoveEvent(QMouseEvent* e) {
  if (e->buttons() & Qt::LeftButton) seek_at(e->position().x(), false);
}

void ReplayTimeline::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), style::kPanel);
  const QRectF r = track();
  QFont f = font();
  f.setPixelSize(10);
  p.setFont(f);

  // Track, the played part, tick labels every "nice" step.
  p.setPen(Qt::NoPen);
  p.setBrush(style::kBackground);
  p.drawRoundedRect(r, 4, 4);
  const double xt = std::clamp(xForTime(time_), r.left(), r.right());
  p.setBrush(style::kAccent.darker(220));
  p.drawRoundedRect(QRectF(r.left(), r.top(), xt - r.left(), r.height()), 4, 4);
  const double span = end_ - begin_;
  const double raw = span / 8.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 2 ? 2 * mag : raw / mag < 5 ? 5 * mag : 10 * mag;
  p.setPen(style::kTextDim);
  for (double t = std::ceil(begin_ / step) * step; t <= end_ + 1e-9; t += step) {
    const double x = xForTime(t);
    p.drawLine(QPointF(x, r.bottom()), QPointF(x, r.bottom() + 4));
    p.drawText(QRectF(x - 40, r.bottom() + 5, 80, 14), Qt::AlignHCenter,
               QString::number(t, 'f', 2));
  }

  // Event markers: a coloured tick through the track and the name above (staggered if close).
  double last_label_x = -1e9;
  int row = 0;
  for (const TimelineMarker& m : markers_) {
    const double x = xForTime(m.time);
    p.setPen(QPen(m.color, 2));
    p.drawLine(QPointF(x, r.top() - 3), QPointF(x, r.bottom() + 3));
    row = (x - last_label_x < 70) ? 1 - row : 0;
    last_label_x = x;
    p.setPen(m.color);
    p.drawText(QRectF(x - 45, row == 0 ? 8 : 0, 90, 13), Qt::AlignHCenter, m.label);
  }

  // Cursors A and B: triangles under the track.
  auto cursor = [&](const std::optional<double>& t, const QColor& c, const QString& name) {
    if (!t) return;
    const double x = xForTime(*t);
    p.setPen(QPen(c, 1.5, Qt::DashLine));
    p.drawLine(QPointF(x, r.top()), QPointF(x, r.bottom()));
    QPainterPath tri;
    tri.moveTo(x, r.bottom() + 1);
    tri.lineTo(x - 5, r.bottom() + 9);
    tri.lineTo(x + 5, r.bottom() + 9);
    tri.closeSubpath();
    p.setPen(Qt::NoPen);
    p.setBrush(c);
    p.drawPath(tri);
    p.setPen(c);
    p.drawText(QPointF(x + 6, r.bottom() + 18), name);
  };
  cursor(cursor_a_, style::kAccent, QStringLiteral("A"));
  cursor(cursor_b_, style::kWarn, QStringLiteral("B"));

  // Playback position: a knob.
  p.setPen(QPen(style::kBackground, 1.5));
  p.setBrush(style::kText);
  p.drawEllipse(QPointF(xt, r.center().y()), 7, 7);
}

}  // namespace dartcatch::ui
