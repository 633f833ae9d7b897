#include "ui/seen_impact_panel.hpp"

#include <QLabel>
#include <QPainter>
#include <QPainterPath>
#include <QPushButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "ui/style.hpp"

namespace dartcatch::ui {
namespace {

/// "(+0.12, −0.05)" in mm.
QString mm2(const Vec2& v) {
  return QString("(%1, %2)").arg(v.x() * 1e3, 0, 'f', 2).arg(v.y() * 1e3, 0, 'f', 2);
}

}  // namespace

OffsetScatter::OffsetScatter(QWidget* parent) : QWidget(parent) {
  setMinimumSize(160, 160);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
  setToolTip(
      tr("where each dart landed as the cameras saw it: seen − target point − the aim "
         "offset in force, board coordinates (x right, y up) [mm]; the cross is the "
         "session's landing offset, its box ±1.96 standard errors"));
}

void OffsetScatter::setData(std::vector<Vec2> points, const runtime::SessionOffset& offset) {
  points_ = std::move(points);
  offset_ = offset;
  double r = 0.001;  // at least ±1 mm, then the next 0.5 mm step past the farthest point
  for (const Vec2& p : points_) r = std::max(r, p.cwiseAbs().maxCoeff() * 1.1);
  range_ = std::ceil(r / 0.0005) * 0.0005;
  update();
}

void OffsetScatter::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  const double side = std::min(width(), height()) - 2.0;
  const QRectF box((width() - side) / 2.0, (height() - side) / 2.0, side, side);
  p.fillRect(box, style::kPanel);
  const QPointF c = box.center();
  const double scale = 0.5 * side / range_;  // px per m
  auto px = [&](const Vec2& v) { return QPointF(c.x() + v.x() * scale, c.y() - v.y() * scale); };
  // Grid every 0.5 mm, the axes brighter.
  p.setPen(QPen(style::kGrid, 1));
  for (double g = 0.0005; g < range_ + 1e-9; g += 0.0005) {
    for (const double s : {g, -g}) {
      p.drawLine(px(Vec2(s, -range_)), px(Vec2(s, range_)));
      p.drawLine(px(Vec2(-range_, s)), px(Vec2(range_, s)));
    }
  }
  p.setPen(QPen(style::kTextDim, 1));
  p.drawLine(px(Vec2(0, -range_)), px(Vec2(0, range_)));
  p.drawLine(px(Vec2(-range_, 0)), px(Vec2(range_, 0)));
  p.setPen(style::kTextDim);
  p.drawText(box.adjusted(4, 2, -4, -2), Qt::AlignRight | Qt::AlignTop,
             tr("±%1 mm").arg(range_ * 1e3, 0, 'f', 1));
  // The throws: older ones faint, the last one bright.
  p.setPen(Qt::NoPen);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const bool last = i + 1 == points_.size();
    QColor col = style::kDart;
    if (!last) col.setAlpha(140);
    p.setBrush(col);
    const double r = last ? 4.0 : 2.5;
    p.drawEllipse(px(points_[i]), r, r);
  }
  // The session mean and its 95 % interval.
  if (offset_.throws > 0 && offset_.landing.allFinite()) {
    const QPointF m = px(offset_.landing);
    p.setPen(QPen(style::kAccent, 2));
    p.drawLine(m + QPointF(-7, 0), m + QPointF(7, 0));
    p.drawLine(m + QPointF(0, -7), m + QPointF(0, 7));
    if (offset_.landing_se.allFinite()) {
      const Vec2 h = 1.96 * offset_.landing_se;
      const Vec2& c0 = offset_.landing;
      p.setBrush(Qt::NoBrush);
      p.setPen(QPen(style::kAccent, 1, Qt::DashLine));
      p.drawRect(QRectF(px(c0 + Vec2(-h.x(), h.y())), px(c0 + Vec2(h.x(), -h.y()))).normalized());
    }
  }
}

SeenImpactPanel::SeenImpactPanel(QWidget* parent) : QWidget(parent) {
  auto* v = new QVBoxLayout(this);
  v->setContentsMargins(8, 8, 8, 8);
  scatter_ = new OffsetScatter(this);
  v->addWidget(scatter_);
  last_ = new QLabel(tr("no impact seen yet"), this);
  last_->setObjectName("seen_last");
  last_->setWordWrap(true);
  last_->setTextFormat(Qt::RichText);
  v->addWidget(last_);
  session_ = new QLabel(this);
  session_->setObjectName("seen_session");
  session_->setWordWrap(true);
  session_->setTextFormat(Qt::RichText);
  v->addWidget(session_);
  apply_ = new QPushButton(tr("Apply offset to the aim"), this);
  apply_->setToolTip(
      tr("prediction.yaml rotation.aim_offset = −(session offset): from the next "
         "throw the board aims that far from the target point"));
  v->addWidget(apply_);
  connect(apply_, &QPushButton::clicked, this,
          [this] { emit applyRequested(proposedAimOffset()); });
  showSnapshot(runtime::Snapshot{});
}

void SeenImpactPanel::showSnapshot(const runtime::Snapshot& snap) {
  const runtime::ThrowResult& t = snap.last_throw;
  offset_ = snap.session_offset;
  if (offset_.throws < static_cast<int>(points_.size())) points_.clear();  // a new session
  if (t.valid && t.index != last_index_) {
    last_index_ = t.index;
    const Vec2 landing = t.seen_minus_target - t.aim_offset;
    if (landing.allFinite()) points_.push_back(landing);
    if (t.seen_frames > 0) {
      last_->setText(
          tr("<b>#%1</b> predicted %2 · <b>seen %3</b> mm (%4 frames)<br>seen − "
             "target <b>%5</b> · seen − predicted %6 mm")
              .arg(t.index)
              .arg(t.predicted_impact_board.allFinite() ? mm2(t.predicted_impact_board) : "—")
              .arg(mm2(t.seen_impact_board))
              .arg(t.seen_frames)
              .arg(mm2(t.seen_minus_target))
              .arg(t.seen_minus_predicted.allFinite() ? mm2(t.seen_minus_predicted) : "—"));
    } else {
      last_->setText(
          tr("<b>#%1</b> no impact seen (no board fit or no stuck dart in view)").arg(t.index));
    }
  }
  // "(x, y) ± (sx, sy)" of a mean and its standard error [mm].
  auto estimate = [](const Vec2& mean, const Vec2& se) {
    if (!mean.allFinite()) return QString("—");
    QString e = "<b>" + mm2(mean) + "</b>";
    if (se.allFinite()) e += " ± " + mm2(se);
    return e;
  };
  QString s;
  if (offset_.throws == 0) {
    s = tr("session: no throw with a seen impact yet");
  } else {
    s = tr("landing offset %1 mm (1 SE)").arg(estimate(offset_.landing, offset_.landing_se));
    s += offset_.throws == 1 ? tr(" over 1 throw") : tr(" over %1 throws").arg(offset_.throws);
    s += tr("<br>prediction offset (seen − predicted) %1 mm")
             .arg(estimate(offset_.prediction, offset_.prediction_se));
  }
  s += tr("<br>aim offset in force %1 mm").arg(mm2(offset_.aim_offset));
  if (offset_.throws > 0) {
    s += tr(" — darts land ≈ %1 mm from the target").arg(mm2(offset_.landing + offset_.aim_offset));
  }
  session_->setText(s);
  scatter_->setData(points_, offset_);
  update_apply();
}

void SeenImpactPanel::setApplyAllowed(bool allowed) {
  apply_allowed_ = allowed;
  update_apply();
}

Vec2 SeenImpactPanel::proposedAimOffset() const { return -offset_.landing; }

void SeenImpactPanel::update_apply() {
  const bool enough = offset_.throws >= kMinThrows && offset_.landing.allFinite();
  apply_->setEnabled(apply_allowed_ && enough);
  apply_->setText(enough ? tr("Apply: aim offset %1 mm").arg(mm2(proposedAimOffset()))
                         : tr("Apply offset to the aim (after %1 throws)").arg(kMinThrows));
}

QString SeenImpactPanel::lastText() const { return last_->text(); }
QString SeenImpactPanel::sessionText() const { return session_->text(); }

}  // namespace dartcatch::ui
