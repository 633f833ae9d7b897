#include "ui/target_picker.hpp"

#include <QFocusEvent>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <algorithm>
#include <array>

#include "ui/board_painter.hpp"

namespace dartcatch::ui {
namespace {

QString area_name(const model::TargetArea& a) {
  return QString::fromStdString(model::to_string(a));
}

// Ring order from the centre outwards, for ↑/↓.
constexpr std::array<model::Ring, 6> kRingOrder = {
    model::Ring::kBull,   model::Ring::kOuterBull,   model::Ring::kInnerSingle,
    model::Ring::kTriple, model::Ring::kOuterSingle, model::Ring::kDouble};

}  // namespace

TargetPicker::TargetPicker(const model::BoardParams& board, QWidget* parent)
    : QWidget(parent), board_(board) {
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setAttribute(Qt::WA_OpaquePaintEvent, false);
  setToolTip(
      tr("Click a scoring area, or type its name (T20, D5, S1, SO13, OB, BULL) and press "
         "Enter. After a click on the board T throws and 1–4 switch views: click the caption "
         "below the board (or Tab here) to type a name starting with T or a digit. ←/→ step the "
         "segment, ↑/↓ the ring."));
  setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Preferred);
}

QRectF TargetPicker::board_rect() const {
  const double side = std::max(10, std::min(width(), height() - kCaptionHeight) - 8);
  return {(width() - side) / 2.0, 4.0, side, side};
}

QPointF TargetPicker::to_widget(const Vec2& p) const {
  const QRectF r = board_rect();
  const double scale = 0.5 * r.width() / board_.params().face_radius;
  return board_to_pixels(r.center(), scale).map(QPointF(p.x(), p.y()));
}

Vec2 TargetPicker::to_board(const QPointF& pixel) const {
  const QRectF r = board_rect();
  const double scale = 0.5 * r.width() / board_.params().face_radius;
  const QPointF b = board_to_pixels(r.center(), scale).inverted().map(pixel);
  return {b.x(), b.y()};
}

std::optional<model::TargetArea> TargetPicker::area_under(const QPointF& pixel) const {
  const model::TargetArea a = board_.area_at(to_board(pixel));
  if (!model::is_target(a)) return std::nullopt;
  return a;
}

void TargetPicker::setTarget(std::optional<model::TargetArea> area) {
  if (area && !model::is_target(*area)) area.reset();
  if (area == selected_) return;
  selected_ = area;
  update();
}

void TargetPicker::setDartsInBoard(std::span<const model::DartPose> darts,
                                   const model::DartBody& body) {
  const int n = std::min(int(darts.size()), int(darts_.size()));
  bool same = n == dart_count_;
  for (std::size_t i = 0; same && i < std::size_t(n); ++i) {
    same = (darts[i].tip - darts_[i].tip).norm() < 1e-4 &&
           (darts[i].axis - darts_[i].axis).norm() < 1e-3;
  }
  if (same) return;
  std::copy_n(darts.begin(), n, darts_.begin());
  dart_count_ = n;
  body_ = body;
  update();
}

void TargetPicker::choose(const model::TargetArea& area) {
  selected_ = area;
  typed_.clear();
  typed_invalid_ = false;
  typing_ = false;  // chosen: T throws again
  update();
  emit targetChosen(area);
}

void TargetPicker::step(int segment_delta, int ring_delta) {
  model::TargetArea a = selected_.value_or(model::TargetArea{model::Ring::kTriple, 20});
  const auto& seg = board_.params().segments;
  if (segment_delta != 0 && a.number != 0) {
    const auto it = std::find(seg.begin(), seg.end(), a.number);
    const int i = static_cast<int>(it - seg.begin());
    // → = clockwise (the order of `segments`).
    a.number = seg[static_cast<std::size_t>((i + segment_delta + model::kNumSegments) %
                                            model::kNumSegments)];
  }
  if (ring_delta != 0) {
    const auto it = std::find(kRingOrder.begin(), kRingOrder.end(), a.ring);
    const int i = std::clamp(static_cast<int>(it - kRingOrder.begin()) + ring_delta, 0,
                             static_cast<int>(kRingOrder.size()) - 1);
    a.ring = kRingOrder[static_cast<std::size_t>(i)];
    const bool bull = a.ring == model::Ring::kBull || a.ring == model::Ring::kOuterBull;
    if (bull) a.number = 0;
    if (!bull && a.number == 0) a.number = 20;
  }
  choose(a);
}

bool TargetPicker::event(QEvent* e) {
  // While the entry is started, letters and digits go to the picker, not to the window's
  // single-key shortcuts (T = throw, 1–4 = views); before, a shortcut wins and any other letter
  // or digit reaches keyPressEvent, which starts the entry. Editing keys are always the
  // picker's; Space and Esc stay shortcuts (arm, stop).
  if (e->type() == QEvent::ShortcutOverride) {
    auto* k = static_cast<QKeyEvent*>(e);
    const bool text = k->text().size() == 1 && k->text()[0].isLetterOrNumber();
    const bool entry = (typing_ && text) || k->key() == Qt::Key_Backspace ||
                       k->key() == Qt::Key_Return || k->key() == Qt::Key_Enter ||
                       k->key() == Qt::Key_Left || k->key() == Qt::Key_Right ||
                       k->key() == Qt::Key_Up || k->key() == Qt::Key_Down;
    if (entry && k->modifiers() == Qt::NoModifier) {
      e->accept();
      return true;
    }
  }
  return QWidget::event(e);
}

void TargetPicker::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  const QRectF r = board_rect();
  const double scale = 0.5 * r.width() / board_.params().face_radius;
  BoardPaintOptions opt;
  opt.hovered = hovered_;
  opt.selected = selected_;
  paint_board(painter, board_, board_to_pixels(r.center(), scale), opt);

  // The darts in the board: the flights' disc (their end, seen along the board's normal) joined
  // to the tip.
  for (std::size_t i = 0; i < std::size_t(dart_count_); ++i) {
    const model::DartPose& d = darts_[i];
    const Vec3 back = d.tip + (body_.length - 0.5 * body_.flight_length) * d.axis;
    const QPointF tip = to_widget(d.tip.head<2>()), flights = to_widget(back.head<2>());
    painter.setPen(QPen(QColor(0xf9, 0xfa, 0xfb), 2));
    painter.drawLine(tip, flights);
    painter.setPen(QPen(QColor(0x11, 0x18, 0x27), 1));
    painter.setBrush(QColor(0xfb, 0xbf, 0x24, 150));
    const double radius = std::max(3.0, body_.flight_radius * scale);
    painter.drawEllipse(flights, radius, radius);
    painter.setBrush(QColor(0xf9, 0xfa, 0xfb));
    painter.drawEllipse(tip, 3.0, 3.0);
  }

  // Caption: chosen area, score, hover and typed text.
  const QRectF cap(0, height() - kCaptionHeight, width(), kCaptionHeight);
  QFont big = font();
  big.setPixelSize(20);
  big.setBold(true);
  painter.setFont(big);
  painter.setPen(selected_ ? QColor(0x22, 0xd3, 0xee) : palette().color(QPalette::PlaceholderText));
  const QString chosen =
      selected_ ? area_name(*selected_) : (typed_.isEmpty() ? tr("no target") : QString());
  QString left = typed_ + QStringLiteral("▏");
  if (typed_.isEmpty()) left = typing_ ? tr("type a name") + QStringLiteral("▏") : chosen;
  if (!typed_.isEmpty())
    painter.setPen(typed_invalid_ ? QColor(0xef, 0x44, 0x44) : QColor(Qt::white));
  painter.drawText(cap.adjusted(8, 0, -8, 0), Qt::AlignLeft | Qt::AlignVCenter, left);

  QFont small = font();
  small.setPixelSize(12);
  painter.setFont(small);
  painter.setPen(palette().color(QPalette::WindowText));
  QString right;
  if (selected_) right = tr("%1 pts").arg(model::score(*selected_));
  if (hovered_ && hovered_ != selected_) {
    right = tr("hover %1").arg(area_name(*hovered_)) + (right.isEmpty() ? "" : "   ·   " + right);
  }
  if (typed_invalid_) right = tr("unknown area");
  painter.drawText(cap.adjusted(8, 0, -8, 0), Qt::AlignRight | Qt::AlignVCenter, right);
  if (hasFocus()) {
    painter.setPen(QPen(palette().color(QPalette::Highlight), 1));
    painter.setBrush(Qt::NoBrush);
    painter.drawRect(QRectF(rect()).adjusted(0.5, 0.5, -0.5, -0.5));
  }
}

void TargetPicker::mouseMoveEvent(QMouseEvent* e) {
  const auto a = area_under(e->position());
  if (a != hovered_) {
    hovered_ = a;
    setCursor(a ? Qt::PointingHandCursor : Qt::ArrowCursor);
    update();
  }
}

void TargetPicker::mousePressEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton) return;
  setFocus(Qt::MouseFocusReason);
  if (e->position().y() >= height() - kCaptionHeight) {  // the caption: the typed entry
    typing_ = true;
    update();
    return;
  }
  if (const auto a = area_under(e->position())) choose(*a);
}

void TargetPicker::leaveEvent(QEvent*) {
  hovered_.reset();
  update();
}

void TargetPicker::keyPressEvent(QKeyEvent* e) {
  switch (e->key()) {
    case Qt::Key_Left:
      step(-1, 0);
      return;
    case Qt::Key_Right:
      step(+1, 0);
      return;
    case Qt::Key_Up:
      step(0, +1);
      return;
    case Qt::Key_Down:
      step(0, -1);
      return;
    case Qt::Key_Return:
    case Qt::Key_Enter:
      if (const auto a = model::parse_target(typed_.toStdString())) {
        choose(*a);
      } else {
        typed_invalid_ = !typed_.isEmpty();
        update();
      }
      return;
    case Qt::Key_Backspace:
      typed_.chop(1);
      typed_invalid_ = false;
      update();
      return;
    default:
      break;
  }
  const QString t = e->text();
  if (t.size() == 1 && t[0].isLetterOrNumber() && typed_.size() < 6) {
    typing_ = true;  // no shortcut took it: the entry starts
    typed_ += t.toUpper();
    typed_invalid_ = false;
    update();
    return;
  }
  QWidget::keyPressEvent(e);
}

void TargetPicker::focusInEvent(QFocusEvent* e) {
  // By the keyboard (Tab, a shortcut): the operator means to type.
  if (e->reason() != Qt::MouseFocusReason) typing_ = true;
  QWidget::focusInEvent(e);
  update();
}

void TargetPicker::focusOutEvent(QFocusEvent* e) {
  typing_ = false;
  QWidget::focusOutEvent(e);
  update();
}

}  // namespace dartcatch::ui
