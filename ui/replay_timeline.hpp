#pragma once
// ReplayTimeline (issue 8 "Replay and inspection"): the scrub bar of a replayed throw — the
// time axis of the log, the event markers (throw detected, first valid prediction, board
// settled, impact, faults) as coloured ticks with their names, the two cursors A and B, and the
// playback position. Press or drag to scrub (emits seekRequested); a press within
// kSnapPixels of a marker snaps to its exact time. Paints only; the window owns the clock.

#include <QColor>
#include <QString>
#include <QWidget>
#include <optional>
#include <vector>

namespace dartcatch::ui {

struct TimelineMarker {
  double time = 0.0;  ///< [s]
  QColor color;
  QString label;
};

class ReplayTimeline : public QWidget {
  Q_OBJECT

 public:
  static constexpr int kSnapPixels = 6;

  explicit ReplayTimeline(QWidget* parent = nullptr);

  void setRange(double begin, double end);
  void setTime(double t);
  void setMarkers(std::vector<TimelineMarker> markers);
  void setCursors(std::optional<double> a, std::optional<double> b);
  [[nodiscard]] const std::vector<TimelineMarker>& markers() const { return markers_; }
  [[nodiscard]] double time() const { return time_; }
  /// Widget x [px] of time t and back (tests click markers with these).
  [[nodiscard]] double xForTime(double t) const;
  [[nodiscard]] double timeForX(double x) const;

  QSize sizeHint() const override { return {800, 58}; }
  QSize minimumSizeHint() const override { return {200, 58}; }

 signals:
  void seekRequested(double t);

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;

 private:
  [[nodiscard]] QRectF track() const;
  void seek_at(double x, bool snap);

  double begin_ = 0.0, end_ = 1.0, time_ = 0.0;
  std::vector<TimelineMarker> markers_;
  std::optional<double> cursor_a_, cursor_b_;
};

}  // namespace dartcatch::ui
