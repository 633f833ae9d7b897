#pragma once
// MainWindow (issue 8 "Main window"): the operator application around one runtime::Engine.
// Centre: the 3D view (or the 2D fallback). Left: state and fault reason (always visible), the
// target picker, Enable/Arm/Disarm/Reset and the emergency stop, the simulated player (Throw,
// auto-throw, profile; disabled on a robot engine), the last throw, an event log. Docks: live
// plots, tuning. Status bar: what the engine is connected to, the flight recorder, control rate
// and overruns, camera rate, latency and link, drive states and link, pending parameters.
// File ▸ Connection… switches between the embedded simulator and a robot (setEngine).
// A 60 Hz timer pulls the latest snapshot and the telemetry; the window only presents them and
// sends commands (thin window: no physics here).
// Shortcuts: Esc = emergency stop (application-wide, always), Space = arm/disarm,
// T = throw (simulation), 1–4 = view presets, Ctrl+Return = apply tuning.

#include <QMainWindow>
#include <QString>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "config/config.hpp"
#include "runtime/engine_api.hpp"
#include "ui/connection_settings.hpp"

class QLabel;
class QPushButton;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QPlainTextEdit;
class QStackedWidget;
class QTimer;

namespace dartcatch::ui {

class BoardView2D;
class BoardView3D;
class PlotPanel;
class TargetPicker;
class TuningPanel;
class ReplayWindow;

/// Creates and starts an engine for a connection with a configuration (the one in force, tuning
/// included, and the files it came from, for the throw logs; the application calls
/// make_simulated_engine or make_robot_engine); throws std::exception with a message the window
/// shows. Called on a worker thread (a robot that does not answer takes the NatNet connect
/// timeout): it must not touch widgets.
using EngineFactory = std::function<std::unique_ptr<runtime::Engine>(const ConnectionSettings&,
                                                                     const config::LoadedConfig&)>;

/// The application's factory: make_simulated_engine(config, simulator) for the simulator,
/// make_robot_engine(config, to_robot_engine(c) + the simulator options' log folder) for a
/// robot, both with the given configuration's texts; the engine is started.
[[nodiscard]] EngineFactory make_engine_factory(const runtime::SimulatedEngineOptions& simulator);

struct MainWindowOptions {
  bool force_2d = false;  ///< --no-gl: never create the OpenGL view
  /// File ▸ Connection… restarts the engine through this; empty: the action is disabled.
  EngineFactory engine_factory;
  /// The connection of the engine given to the constructor (shown in the dialog).
  std::optional<ConnectionSettings> connection;
};

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  /// `texts`: the configuration files in force (config::load_config_with_texts), for the tuning
  /// panel.
  MainWindow(std::unique_ptr<runtime::Engine> engine, io::ConfigTexts texts,
             const MainWindowOptions& options = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Esc in any other window or dialog of the application is the emergency stop too.
  bool eventFilter(QObject* watched, QEvent* event) override;

  [[nodiscard]] runtime::Engine& engine() { return *engine_; }
  [[nodiscard]] TargetPicker* picker() const { return picker_; }
  [[nodiscard]] TuningPanel* tuning() const { return tuning_; }
  [[nodiscard]] PlotPanel* plots() const { return plots_; }
  [[nodiscard]] bool using_gl() const { return view3d_ != nullptr && !gl_failed_; }
  [[nodiscard]] QWidget* boardView() const;
  [[nodiscard]] const runtime::Snapshot& lastSnapshot() const { return snap_; }
  /// Text of the state badge / reason / last-throw panel (tests).
  [[nodiscard]] QString stateText() const;
  [[nodiscard]] QString reasonText() const;
  [[nodiscard]] QString lastThrowText() const;
  [[nodiscard]] QString logText() const;
  /// Grabs the board view (GL framebuffer or the 2D widget).
  [[nodiscard]] QImage grabBoardView();
  /// The simulated-player group (disabled with a tooltip on a robot engine).
  [[nodiscard]] QGroupBox* simulatedPlayerGroup() const { return sim_group_; }
  [[nodiscard]] const ConnectionSettings& connectionSettings() const { return connection_; }

  /// Replaces the running engine (the old one is stopped and destroyed first); resets the
  /// last-throw panel and the plots, and shows `engine->info().description`.
  void setEngine(std::unique_ptr<runtime::Engine> engine, const ConnectionSettings& connection);
  /// Releases the engine, creates one for `c` with the factory — on a worker thread, while the
  /// window goes on drawing with its controls disabled and "connecting to …" shown (a robot that
  /// does not answer takes the NatNet connect timeout) — with the configuration in force and its
  /// texts (tuning included: later throw logs carry them). If that fails: an error dialog
  /// (object name "connection_error", not modal), and the window goes on with the embedded
  /// simulator. Returns whether `c` is now in force.
  bool connectTo(const ConnectionSettings& c);
  /// True while connectTo() waits for the factory.
  [[nodiscard]] bool connecting() const { return connecting_; }

  /// The replay and inspection window (docs/operator-app.md "Replay and inspection"), created
  /// on first use on the engine's log folder, or on `folder` if given; shown and raised.
  /// File ▸ Replay…, File ▸ Open log folder…, `dartcatch --replay DIR`.
  ReplayWindow* openReplay(const QString& folder = {});
  [[nodiscard]] ReplayWindow* replayWindow() const { return replay_.get(); }

 public slots:
  void enableDrives();
  void disableDrives();
  void arm();
  void disarm();
  void toggleArm();
  void emergencyStop();
  void resetFault();
  void throwNow();
  /// File ▸ Connection…: the dialog; OK saves the choice (QSettings) and calls connectTo().
  void openConnectionDialog();
  /// One UI frame: snapshot → widgets, telemetry → plots, and the status bar (the 60 Hz timer
  /// calls frame(), which updates the status bar at 10 Hz only).
  void tick();

 protected:
  /// Asks first (object name "close_armed") when the robot is armed, tracking, catching or
  /// holding; closing stops the engine (category-1 stop, drives disabled).
  void closeEvent(QCloseEvent* event) override;

 private:
  QWidget* build_operation_panel();
  void build_status_bar();
  void use_2d_view(const QString& why);
  void report(const QString& what, const runtime::CommandResult& r);
  void log(const QString& text, const QColor& color);
  void update_controls();
  void frame(bool status);  ///< one UI frame; `status`: the status bar too
  void update_engine_info();
  void poll_recorder();

  /// The factory on a worker thread; the event loop runs meanwhile. Throws what it throws.
  std::unique_ptr<runtime::Engine> create_engine(const ConnectionSettings& c,
                                                 const config::LoadedConfig& config);

  std::unique_ptr<runtime::Engine> engine_;  ///< null only while connectTo() waits
  bool connecting_ = false;
  runtime::EngineInfo info_;
  EngineFactory factory_;
  ConnectionSettings connection_;
  config::Config config_;
  runtime::Snapshot snap_{};
  bool have_snapshot_ = false;
  std::vector<runtime::TelemetrySample> telemetry_;

  QStackedWidget* views_ = nullptr;
  BoardView3D* view3d_ = nullptr;
  BoardView2D* view2d_ = nullptr;
  bool gl_failed_ = false;
  QString gl_message_;
  TargetPicker* picker_ = nullptr;
  TuningPanel* tuning_ = nullptr;
  PlotPanel* plots_ = nullptr;

  QLabel* state_ = nullptr;
  QLabel* reason_ = nullptr;
  QLabel* target_ = nullptr;
  QLabel* last_throw_ = nullptr;
  QLabel* session_ = nullptr;
  QPushButton* enable_ = nullptr;
  QPushButton* disable_ = nullptr;
  QPushButton* arm_ = nullptr;
  QPushButton* disarm_ = nullptr;
  QPushButton* reset_ = nullptr;
  QPushButton* stop_ = nullptr;
  QPushButton* throw_ = nullptr;
  QCheckBox* auto_throw_ = nullptr;
  QDoubleSpinBox* auto_period_ = nullptr;
  QComboBox* profile_ = nullptr;
  QGroupBox* sim_group_ = nullptr;
  QPlainTextEdit* log_ = nullptr;

  QLabel* status_engine_ = nullptr;
  QLabel* status_recorder_ = nullptr;
  QLabel* status_control_ = nullptr;
  QLabel* status_camera_ = nullptr;
  QLabel* status_drives_ = nullptr;
  QLabel* status_pending_ = nullptr;
  QLabel* status_view_ = nullptr;
  QTimer* timer_ = nullptr;
  static constexpr double kTargetFps = 60.0;  ///< the UI timer and the 3D view's target rate
  unsigned frames_ = 0;                       ///< UI timer ticks (status bar every 6th)
  QTimer* health_timer_ = nullptr;            ///< recorder health, 4 Hz
  int last_throw_index_ = -1;
  std::unique_ptr<ReplayWindow> replay_;  ///< second window (replay), created on first use
};

}  // namespace dartcatch::ui
