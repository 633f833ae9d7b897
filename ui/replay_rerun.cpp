// ReplayWindow, its re-run (docs/operator-app.md "Replay and inspection"): the log's camera
// frames through tracking and the board re-simulated with the tuning panel's parameters, on a
// worker thread; the result overlaid on the recorded run (the plots' store, the ghost board).
#include <QEventLoop>
#include <QLabel>
#include <QPushButton>
#include <QStatusBar>
#include <QTimer>
#include <chrono>

#include "ui/replay_plots.hpp"
#include "ui/replay_window.hpp"
#include "ui/style.hpp"

namespace dartcatch::ui {

struct ReplayWindow::RerunOutput {
  std::shared_ptr<const ReplayLog> log;  ///< the throw it is of
  std::unique_ptr<replay::ReplayResult> tracking;
  std::unique_ptr<replay::MotionReplayResult> motion;
  std::string error;               ///< why tracking or motion failed ("" if not)
  double seconds[2] = {0.0, 0.0};  ///< wall time of tracking, motion [s]
};

bool ReplayWindow::rerun() {
  if (!replay_) return false;
  if (rerunRunning()) {
    error_ = tr("a re-run is still running");
    message(error_, true);
    return false;
  }
  const std::vector<std::string> assignments = tuning_ ? tuning_() : std::vector<std::string>{};
  std::optional<config::Config> cfg;
  try {
    cfg = rerun_config(replay_->log, assignments);
  } catch (const std::exception& e) {
    rerun_.reset();
    motion_.reset();
    error_ = QString::fromUtf8(e.what());
    rerun_label_->setText(QString("<span style='color:%1'>%2</span>")
                              .arg(style::css(style::kFault), error_.toHtmlEscaped()));
    message(tr("re-run refused: %1").arg(error_), true);
    set_charts();
    return false;
  }
  error_.clear();
  rerun_assignments_ = assignments.size();
  rerun_button_->setEnabled(false);
  rerun_button_->setText(tr("running…"));
  rerun_label_->setText(
      QString("<span style='color:%1'>%2</span>")
          .arg(style::css(style::kTextDim), tr("re-running tracking, then the board motion…")));
  // Tracking (~0.05 s) and motion (~0.5 s: two runs of the logged cycles at 8 kHz) off the GUI
  // thread; the result comes back as a queued call (dropped if the window is gone by then).
  worker_ = std::thread([this, log = replay_, config = std::move(*cfg)] {
    auto out = std::make_shared<RerunOutput>();
    out->log = log;
    QElapsedTimer clock;
    clock.start();
    try {
      out->tracking = std::make_unique<replay::ReplayResult>(
          replay::replay_tracking(log->log, config, config.recorder.replay_lead_time));
      out->seconds[0] = double(clock.nsecsElapsed()) * 1e-9;
      clock.restart();
      out->motion = std::make_unique<replay::MotionReplayResult>(
          replay::rerun_motion(log->log, config, *out->tracking));
      out->seconds[1] = double(clock.nsecsElapsed()) * 1e-9;
    } catch (const std::exception& e) {
      out->error = e.what();
    }
    QMetaObject::invokeMethod(
        this, [this, out] { rerun_done(out); }, Qt::QueuedConnection);
  });
  return true;
}

void ReplayWindow::rerun_done(std::shared_ptr<RerunOutput> out) {
  if (worker_.joinable()) worker_.join();
  rerun_button_->setText(tr("Re-run with tuning   [Ctrl+R]"));
  rerun_button_->setEnabled(replay_ != nullptr);
  if (out->log != replay_) {  // another throw was opened meanwhile
    emit rerunFinished(false);
    return;
  }
  rerun_ = std::move(out->tracking);
  motion_ = std::move(out->motion);
  rerun_seconds_[0] = out->seconds[0];
  rerun_seconds_[1] = out->seconds[1];
  if (!rerun_) {
    error_ = QString::fromStdString(out->error);
    rerun_label_->setText(QString("<span style='color:%1'>%2</span>")
                              .arg(style::css(style::kFault), error_.toHtmlEscaped()));
    message(tr("re-run failed: %1").arg(error_), true);
    set_charts();
    show_time();
    emit rerunFinished(false);
    return;
  }
  QString text = rerun_summary(*rerun_);
  if (motion_) {
    text += "<br>" + motion_summary(*motion_);
  } else {
    error_ = QString::fromStdString(out->error);
    text += QString("<br><span style='color:%1'>%2</span>")
                .arg(style::css(style::kFault),
                     tr("board motion not re-run: %1").arg(error_).toHtmlEscaped());
  }
  text += tr("<br><span style='color:%1'>%2 tuned keys applied · tracking %3 ms, motion %4 ms"
             "</span>")
              .arg(style::css(style::kTextDim))
              .arg(rerun_assignments_)
              .arg(rerun_seconds_[0] * 1e3, 0, 'f', 0)
              .arg(rerun_seconds_[1] * 1e3, 0, 'f', 0);
  rerun_label_->setText(text);
  set_charts();
  show_time();
  message(rerun_->identical ? tr("re-run: identical to the recorded run")
                            : tr("re-run: differs from the recorded run"),
          false);
  emit rerunFinished(motion_ != nullptr);
}

bool ReplayWindow::waitForRerun(int timeout_ms) {
  if (!rerunRunning()) return true;
  QEventLoop loop;
  connect(this, &ReplayWindow::rerunFinished, &loop, &QEventLoop::quit);
  QTimer::singleShot(timeout_ms, &loop, &QEventLoop::quit);
  loop.exec();
  return !rerunRunning();
}

QString ReplayWindow::rerunSummaryText() const { return rerun_label_->text(); }

}  // namespace dartcatch::ui
