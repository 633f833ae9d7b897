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
// Re-run: io::replay_tracking on the log's raw frames with the log's configuration plus the
// tuning panel's fields (TuningSource); the new set-point and prediction are overlaid dashed in
// the plots and as a second impact marker in the 3D view, with a summary.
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
#include <vector>

#include "io/config.hpp"
#include "io/log/replay.hpp"
#include "model/dartboard.hpp"
#include "runtime/engine_api.hpp"
#include "ui/replay_data.hpp"

class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QStackedWidget;
class QTimer;
class QToolButton;
class QVBoxLayout;

namespace dartcatch::ui {

class BoardView2D;
class BoardView3D;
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
  explicit ReplayWindow(const io::Config& config, const ReplayWindowOptions& options = {},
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
  /// Re-runs tracking with the log's configuration plus the tuning source's fields; false
  /// (message in errorText()) if the configuration is refused.
  bool rerun();
  [[nodiscard]] const io::ReplayResult* rerunResult() const { return rerun_.get(); }
  [[nodiscard]] QString rerunSummaryText() const;

  // Export.
  /// The shown chart's series in the shown time range; returns the data rows (−1: error).
  long exportCsv(const QString& path);
  bool savePlotPng(const QString& path);
  bool saveViewPng(const QString& path);
  [[nodiscard]] QImage grabView();

  [[nodiscard]] ThrowBrowser* browser() const { return browser_; }
  [[nodiscard]] ReplayTimeline* timeline() const { return timeline_; }
  [[nodiscard]] ReplayPlots* plots() const { return plots_; }
  [[nodiscard]] bool using_gl() const { return view3d_ != nullptr && !gl_failed_; }

 public slots:
  void togglePlay();
  void openFolderDialog();
  void stepFrame(int direction);
  void jumpEvent(int direction);

 private:
  void build_transport(QWidget* parent, QVBoxLayout* layout);
  QWidget* build_inspector();
  void build_menus();
  void show_time();
  void set_charts();
  void tick();
  void use_2d_view(const QString& why);
  void message(const QString& text, bool error);

  io::Config config_;
  model::Dartboard board_;
  TuningSource tuning_;
  std::unique_ptr<ReplayLog> replay_;
  std::unique_ptr<io::ReplayResult> rerun_;
  PlaybackClock clock_;
  runtime::Snapshot snap_{};
  std::ptrdiff_t shown_cycle_ = -1, shown_frame_ = -1;
  QString error_;

  ThrowBrowser* browser_ = nullptr;
  QStackedWidget* views_ = nullptr;
  BoardView3D* view3d_ = nullptr;
  BoardView2D* view2d_ = nullptr;
  bool gl_failed_ = false;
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
