#pragma once
// SeenImpactPanel (issue 17 item 3): what the cameras saw after each impact against what the
// engine predicted and against the target (runtime/seen_impact.hpp). A scatter of every throw's
// landing — seen − target point − the aim offset in force then — on the board [mm] with the
// session mean and its 95 % interval; the last throw's predicted and seen points; the session's
// landing offset and prediction offset (seen − predicted) with their standard errors and the aim
// offset in force (prediction.yaml rotation.aim_offset); and "Apply": aim at −landing offset
// from now on, through the live tuning (the window hands it to Engine::apply_tuning like any
// tuned value).

#include <QString>
#include <QWidget>
#include <vector>

#include "common/types.hpp"
#include "runtime/engine_api.hpp"

class QLabel;
class QPushButton;

namespace dartcatch::ui {

/// The scatter: points [m] drawn in mm around the origin, the landing offset with a ±1.96 SE
/// box.
class OffsetScatter : public QWidget {
  Q_OBJECT

 public:
  explicit OffsetScatter(QWidget* parent = nullptr);
  void setData(std::vector<Vec2> points, const runtime::SessionOffset& offset);
  /// Half the width of the plotted square [m] (grows with the points, at least 1 mm).
  [[nodiscard]] double range() const { return range_; }
  [[nodiscard]] std::size_t pointCount() const { return points_.size(); }

  QSize sizeHint() const override { return {220, 220}; }
  bool hasHeightForWidth() const override { return true; }
  int heightForWidth(int w) const override { return w; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  std::vector<Vec2> points_;
  runtime::SessionOffset offset_;
  double range_ = 0.001;
};

class SeenImpactPanel : public QWidget {
  Q_OBJECT

 public:
  /// Throws with a seen impact before Apply is offered (a mean of fewer says little).
  static constexpr int kMinThrows = 3;

  explicit SeenImpactPanel(QWidget* parent = nullptr);

  /// The snapshot's last throw (taken once per throw index) and session offset.
  void showSnapshot(const runtime::Snapshot& snap);
  /// The engine can take a tuning (a connected engine).
  void setApplyAllowed(bool allowed);

  [[nodiscard]] QString lastText() const;
  [[nodiscard]] QString sessionText() const;
  [[nodiscard]] QPushButton* applyButton() const { return apply_; }
  [[nodiscard]] const OffsetScatter* scatter() const { return scatter_; }
  /// The aim offset Apply proposes: −landing offset [m].
  [[nodiscard]] Vec2 proposedAimOffset() const;

 signals:
  /// Apply: aim offset `aim` [m, board coordinates] for prediction.yaml rotation.aim_offset.
  void applyRequested(dartcatch::Vec2 aim);

 private:
  void update_apply();

  OffsetScatter* scatter_ = nullptr;
  QLabel* last_ = nullptr;
  QLabel* session_ = nullptr;
  QPushButton* apply_ = nullptr;
  std::vector<Vec2> points_;
  runtime::SessionOffset offset_;
  int last_index_ = -1;
  bool apply_allowed_ = false;
};

}  // namespace dartcatch::ui
