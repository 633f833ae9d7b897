#pragma once
// FrameRateMeter: frames actually drawn per second (issue 8 "3D view: 60 fps"). The owner calls
// frame() once per presented frame (QOpenGLWindow::frameSwapped, a chart's paint event), not
// per timer tick; rate() is the count over the last completed window of `window_s` seconds, so
// a window that cannot keep up shows its real rate, not a smoothed guess.

#include <QElapsedTimer>

namespace dartcatch::ui {

class FrameRateMeter {
 public:
  explicit FrameRateMeter(double window_s = 0.5) : window_ns_(qint64(window_s * 1e9)) {}

  /// One frame presented now.
  void frame();
  /// Frames per second over the last completed window (0 before the first one) [1/s].
  [[nodiscard]] double rate() const;
  /// Frames presented since construction.
  [[nodiscard]] qint64 frames() const { return total_; }

 private:
  qint64 window_ns_;
  QElapsedTimer clock_;
  qint64 window_start_ns_ = 0;
  qint64 in_window_ = 0;
  qint64 total_ = 0;
  double rate_ = 0.0;
};

/// The frame-rate label text: "3D 58 fps", and "3D 38 fps (target 60)" when the view draws
/// fewer than 90 % of `target` frames per second.
[[nodiscard]] QString frame_rate_text(const QString& what, double fps, double target);

}  // namespace dartcatch::ui
