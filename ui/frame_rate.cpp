#include "ui/frame_rate.hpp"

#include <QObject>
#include <QString>

namespace dartcatch::ui {

void FrameRateMeter::frame() {
  ++total_;
  if (!clock_.isValid()) {
    clock_.start();
    window_start_ns_ = 0;
    in_window_ = 0;
    return;  // the first frame opens the window
  }
  ++in_window_;
  const qint64 now = clock_.nsecsElapsed();
  const qint64 dt = now - window_start_ns_;
  if (dt >= window_ns_) {
    rate_ = double(in_window_) * 1e9 / double(dt);
    window_start_ns_ = now;
    in_window_ = 0;
  }
}

double FrameRateMeter::rate() const {
  // A view that stopped drawing (hidden, idle) shows 0, not its last rate.
  if (clock_.isValid() && clock_.nsecsElapsed() - window_start_ns_ > 4 * window_ns_) return 0.0;
  return rate_;
}

QString frame_rate_text(const QString& what, double fps, double target) {
  const QString base = QObject::tr("%1 %2 fps").arg(what).arg(fps, 0, 'f', 0);
  if (fps < 0.9 * target) return base + QObject::tr(" (target %1)").arg(target, 0, 'f', 0);
  return base;
}

}  // namespace dartcatch::ui
