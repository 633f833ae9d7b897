#pragma once
// TargetPicker: a 2D regulation dartboard on which the operator chooses one of the 82 scoring
// areas (issue 8 "Target picker"). Mouse: hover highlights, click chooses; keyboard: type a name
// ("T20", "d5", "bull") + Enter, arrows step the segment (←/→) or the ring (↑/↓). The chosen area
// stays marked and its name is shown.
//
// Typed entry and the window's single-key shortcuts (T = throw, 1–4 = views) share the
// keyboard (issue 19, "click → Space → T"): a click on the board chooses and leaves the keys to
// the shortcuts; a letter or digit that is no shortcut starts the entry, and so do Tab into the
// picker and a click on its caption — from then on every letter and digit is typed, until Enter
// chooses (or the focus leaves). Hit test: Dartboard::area_at on the inverse-transformed
// mouse point, so the picker agrees with the engine's own geometry.

#include <QString>
#include <QWidget>
#include <array>
#include <optional>
#include <span>

#include "model/dart_body.hpp"
#include "model/dartboard.hpp"

namespace dartcatch::ui {

class TargetPicker : public QWidget {
  Q_OBJECT

 public:
  explicit TargetPicker(const model::BoardParams& board, QWidget* parent = nullptr);

  [[nodiscard]] std::optional<model::TargetArea> target() const { return selected_; }
  [[nodiscard]] std::optional<model::TargetArea> hovered() const { return hovered_; }
  [[nodiscard]] const model::Dartboard& board() const { return board_; }
  /// Widget pixel of board point p [m] (tests and overlays).
  [[nodiscard]] QPointF to_widget(const Vec2& p) const;
  /// Board point [m] of a widget pixel.
  [[nodiscard]] Vec2 to_board(const QPointF& pixel) const;
  /// The text typed so far (keyboard entry).
  [[nodiscard]] QString typed() const { return typed_; }
  /// Letters and digits go to the typed entry, not to the window's shortcuts.
  [[nodiscard]] bool typing() const { return typing_; }
  /// The darts in the board (issue 19; Snapshot::stuck, board coordinates) drawn on the board:
  /// the tip, and the flights' disc as seen from the front (the incoming dart must clear them).
  void setDartsInBoard(std::span<const model::DartPose> darts, const model::DartBody& body);
  [[nodiscard]] int dartsInBoard() const { return dart_count_; }

  QSize sizeHint() const override { return {340, 380}; }
  QSize minimumSizeHint() const override { return {220, 250}; }
  bool hasHeightForWidth() const override { return true; }
  int heightForWidth(int w) const override { return w + kCaptionHeight; }

 public slots:
  /// Marks `area` as chosen without emitting targetChosen (e.g. the engine's current target).
  void setTarget(std::optional<dartcatch::model::TargetArea> area);

 signals:
  /// The operator chose an area (click, Enter on a typed name, arrow keys).
  void targetChosen(dartcatch::model::TargetArea area);

 protected:
  bool event(QEvent*) override;
  void paintEvent(QPaintEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void leaveEvent(QEvent*) override;
  void keyPressEvent(QKeyEvent*) override;
  void focusInEvent(QFocusEvent*) override;
  void focusOutEvent(QFocusEvent*) override;

 private:
  static constexpr int kCaptionHeight = 44;
  [[nodiscard]] QRectF board_rect() const;
  [[nodiscard]] std::optional<model::TargetArea> area_under(const QPointF& pixel) const;
  void choose(const model::TargetArea& area);
  void step(int segment_delta, int ring_delta);

  model::Dartboard board_;
  std::optional<model::TargetArea> selected_;
  std::optional<model::TargetArea> hovered_;
  QString typed_;
  bool typed_invalid_ = false;
  bool typing_ = false;  ///< the entry has been started (see the header comment)
  std::array<model::DartPose, 3> darts_{};
  int dart_count_ = 0;
  model::DartBody body_;
};

}  // namespace dartcatch::ui
