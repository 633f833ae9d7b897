#pragma once
// ReplayWindow (issue 8 "Replay and inspection"): a second window of the operator application
// (the live window stays usable). Left: the throw browser over a log folder (by default the
// engine's own, Engine::info().log_folder, refreshed as throws land). Centre: the 3D view (or the
// 2D fallback) drawing the Snapshot rebuilt from the log at the playback time, the plots of the
// log's signals with event markers and two cursors, and the transport: play/pause, speed
// 0.05×…4×, previous/next event, the timeline. Right: the throw, "Re-run" and the exports.
//
// Playback follows the sample timestamps: the UI timer measures the wall time since its last
// tick (QElapsedTimer) and calls advance(wall_seconds); the shown cycle and frame are the last
// ones at or before the playback time (binary search), whatever the timer's rate.
// Re-run: replay::replay_tracking on the log's raw frames with the log's configuration plus the
// tuning panel's fields (TuningSource), then replay::rerun_motion (the control stage and the
// simulated plant driven by the re-run's tracker outputs), on a worker thread (≈ 0.5 s for a
// throw; the button shows "running…", the window stays responsive). The new set-point,
// prediction and board pose are overlaid dashed in the plots, the re-run's impact marker and a
// ghost outline of its board in the 3D / 2D view, with a summary naming both areas.
// Keys: Space play/pause, ←/→ previous/next camera frame, [ / ] previous/next event,
// Home/End, + / − speed ×2 / ÷2, A / B cursor at the playback position, Ctrl+R re-run,
// Ctrl+O open folder, Ctrl+E export CSV, Ctrl+W close.

#include <QElapsedTimer>
#include <QImage>
#include <QMainWindow>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "model/dartboard.hpp"
#include "runtime/engine_api.hpp"
#include "runtime/replay/motion_replay.hpp"
#include "runtime/replay/tracking_replay.hpp"
#include "ui/replay_data.hpp"

class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QStackedWidget;
class QTimer;
class QToolButton;
class QVBoxLayout;

namespace dartcatch::ui {

class BoardViewStack;
class ReplayPlots;
class ReplayTimeline;
class ThrowBrowser;

struct ReplayWindowOptions {
  bool force_2d = false;  ///< never create the OpenGL view
};

class ReplayWindow : public QMainWindow {
  Q_OBJECT

 public:
  /// The tuning panel's fields as overrides "<file>.<key>=<value>" (empty: the log's own).
  using TuningSource = std::function<std::vector<std::string>()>;

  /// `config`: robot and board drawn by the views (the live window's).
  explicit ReplayWindow(const config::Config& config, const ReplayWindowOptions& options = {},
                        QWidget* parent = nullptr);
  ~ReplayWindow() override;

  void setTuningSource(TuningSource source) { tuning_ = std::move(source); }
  void setFolder(const QString& folder);
  [[nodiscard]] QString folder() const;
  /// Opens one throw log; false (and the reader's message in errorText()) if it cannot.
  bool openThrow(const QString& path);
  [[nodiscard]] bool hasThrow() const { return replay_ != nullptr; }
  [[nodiscard]] const ReplayLog* replayLog() const { return replay_.get(); }
  [[nodiscard]] QString errorText() const { return error_; }

  // Playback.
  /// Advances the playback time by wall_seconds × speed while playing (the UI timer calls
  /// this with the measured elapsed wall time; tests call it directly).
  void advance(double wall_seconds);
  void seek(double t);
  void play();
  void pause();
  void setSpeed(double speed);
  [[nodiscard]] double playbackTime() const { return clock_.time(); }
  [[nodiscard]] double speed() const { return clock_.speed(); }
  [[nodiscard]] bool playing() const { return clock_.playing(); }
  /// Index of the cycle / frame shown (−1 before any).
  [[nodiscard]] std::ptrdiff_t shownCycle() const { return shown_cycle_; }
  [[nodiscard]] std::ptrdiff_t shownFrame() const { return shown_frame_; }
  [[nodiscard]] const runtime::Snapshot& shownSnapshot() const { return snap_; }

  // Re-run.
  /// Starts the re-run (tracking, then motion) with the log's configuration plus the tuning
  /// source's fields on a worker thread; false (message in errorText()) if the configuration is
  /// refused or a re-run is still running. rerunFinished() reports the end.
  bool rerun();
  [[nodiscard]] bool rerunRunning() const { return worker_.joinable(); }
  /// Processes events until the running re-run has finished (tests); false on timeout.
  bool waitForRerun(int timeout_ms = 60000);
  [[nodiscard]] const replay::ReplayResult* rerunResult() const { return rerun_.get(); }
  /// The motion re-run (nullptr: none, or it failed — errorText() says why).
  [[nodiscard]] const replay::MotionReplayResult* motionResult() const { return motion_.get(); }
  [[nodiscard]] QString rerunSummaryText() const;
  /// Wall time of the last re-run's tracking and motion parts [s].
  [[nodiscard]] double rerunTrackingSeconds() const { return rerun_seconds_[0]; }
  [[nodiscard]] double rerunMotionSeconds() const { return rerun_seconds_[1]; }

  // Export.
  /// The shown chart's series in the shown time range; returns the data rows (−1: error).
  long exportCsv(const QString& path);
  bool savePlotPng(const QString& path);
  bool saveViewPng(const QString& path);
  [[nodiscard]] QImage grabView();

  [[nodiscard]] ThrowBrowser* browser() const { return browser_; }
  [[nodiscard]] ReplayTimeline* timeline() const { return timeline_; }
  [[nodiscard]] ReplayPlots* plots() const { return plots_; }
  [[nodiscard]] bool using_gl() const;

 public slots:
  void togglePlay();
  void openFolderDialog();
  void stepFrame(int direction);
  void jumpEvent(int direction);

 signals:
  void rerunFinished(bool ok);

 private:
  struct RerunOutput;
  void rerun_done(std::shared_ptr<RerunOutput> out);
  void build_transport(QWidget* parent, QVBoxLayout* layout);
  QWidget* build_inspector();
  void build_menus();
  void show_time();
  void set_charts();
  void tick();
  void message(const QString& text, bool error);

  config::Config config_;
  model::Dartboard board_;
  TuningSource tuning_;
  std::shared_ptr<const ReplayLog> replay_;  ///< shared with a running re-run's thread
  std::unique_ptr<replay::ReplayResult> rerun_;
  std::unique_ptr<replay::MotionReplayResult> motion_;
  std::thread worker_;  ///< the running re-run (joined when it reports, or by the destructor)
  std::size_t rerun_assignments_ = 0;
  double rerun_seconds_[2] = {0.0, 0.0};
  PlaybackClock clock_;
  SignalStore store_;  ///< the plotted signals of the open throw (and its re-run)
  runtime::Snapshot snap_{};
  std::ptrdiff_t shown_cycle_ = -1, shown_frame_ = -1;
  QString error_;

  ThrowBrowser* browser_ = nullptr;
  BoardViewStack* views_ = nullptr;
  ReplayPlots* plots_ = nullptr;
  ReplayTimeline* timeline_ = nullptr;
  QToolButton* play_ = nullptr;
  QDoubleSpinBox* speed_ = nullptr;
  QLabel* time_label_ = nullptr;
  QLabel* title_ = nullptr;
  QLabel* info_ = nullptr;
  QLabel* rerun_label_ = nullptr;
  QLabel* state_ = nullptr;
  QPushButton* rerun_button_ = nullptr;
  QTimer* timer_ = nullptr;
  QElapsedTimer wall_;
};

}  // namespace dartcatch::ui
