#pragma once
// MainWindow (issue 8 "Main window"): the operator application around one runtime::Engine.
// Centre: the 3D view (or the 2D fallback). Left: state and fault reason (always visible), the
// target picker, Enable/Arm/Disarm/Reset and the emergency stop, the simulated player (Throw,
// auto-throw, profile; disabled on a robot engine), the last throw, an event log. Docks: live
// plots, tuning. Status bar: what the engine is connected to, the flight recorder, control rate
// and overruns, camera rate, latency and link, drive states and link, pending parameters.
// File ▸ Connection… switches between the embedded simulator and a robot (setEngine).
// A 60 Hz timer pulls the latest snapshot and the telemetry through the OperatorPresenter,
// which owns the engine, sends the commands and says which are enabled; the window and its
// parts (OperationPanel, StatusFields, BoardViewStack, PlotPanel) only present (thin window).
// Shortcuts: Esc = emergency stop (application-wide, always), Space = arm/disarm,
// T = throw (simulation), 1–4 = view presets, Ctrl+Return = apply tuning.

#include <QMainWindow>
#include <QString>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "runtime/engine_api.hpp"
#include "ui/connection_settings.hpp"
#include "ui/operator_presenter.hpp"

class QColor;
class QGroupBox;
class QLabel;
class QTimer;

namespace dartcatch::ui {

class BoardViewStack;
class CalibrationWizard;
class OperationPanel;
class PlotPanel;
class StatusFields;
class TargetPicker;
class TuningPanel;
class ReplayWindow;
class SeenImpactPanel;
class TurnPanel;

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

  [[nodiscard]] runtime::Engine& engine() { return presenter_.engine(); }
  [[nodiscard]] OperatorPresenter& presenter() { return presenter_; }
  [[nodiscard]] TargetPicker* picker() const;
  [[nodiscard]] TuningPanel* tuning() const { return tuning_; }
  [[nodiscard]] SeenImpactPanel* seenImpact() const { return seen_; }
  [[nodiscard]] TurnPanel* turn() const { return turn_; }
  [[nodiscard]] PlotPanel* plots() const { return plots_; }
  [[nodiscard]] bool using_gl() const;
  [[nodiscard]] QWidget* boardView() const;
  [[nodiscard]] const runtime::Snapshot& lastSnapshot() const { return presenter_.snapshot(); }
  /// Text of the state badge / reason / last-throw panel (tests).
  [[nodiscard]] QString stateText() const;
  [[nodiscard]] QString reasonText() const;
  [[nodiscard]] QString lastThrowText() const;
  [[nodiscard]] QString logText() const;
  /// Grabs the board view (GL framebuffer or the 2D widget).
  [[nodiscard]] QImage grabBoardView();
  /// The simulated-player group (disabled with a tooltip on a robot engine).
  [[nodiscard]] QGroupBox* simulatedPlayerGroup() const;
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
  /// File ▸ Commissioning…: the calibration wizard (calibration_wizard.hpp) on the
  /// configuration in force, its steps run by the dartcatch-cli beside this executable.
  CalibrationWizard* openCommissioning();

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
  // The parts of the window (constructor).
  QWidget* build_centre(bool force_2d);
  void build_docks(io::ConfigTexts texts);
  void build_menu();
  void build_shortcuts();
  void start_timers();
  void connect_operation_panel();
  /// A validated tuning to the engine (the tuning panel's Apply, the seen impact's Apply).
  void apply_tuning(const config::LoadedConfig& tuned, const QString& what);

  void use_2d_view(const QString& why);
  void report(const QString& what, const runtime::CommandResult& r);
  void log(const QString& text, const QColor& color);
  void update_controls();
  /// One UI frame; `status`: the status bar too. Its phases below.
  void frame(bool status);
  void present_state(const OperatorPresenter::Frame& f);
  void present_views_and_plots(const runtime::Snapshot& snap);
  void present_status(const runtime::Snapshot& snap);
  void present_turn(const runtime::Snapshot& snap);
  void connect_turn();
  void update_engine_info();
  void poll_recorder();
  void on_target_chosen(const model::TargetArea& a);
  void set_controls_enabled(bool on);  ///< while connectTo() waits: nothing to command

  /// The factory on a worker thread; the event loop runs meanwhile. Throws what it throws.
  std::unique_ptr<runtime::Engine> create_engine(const ConnectionSettings& c,
                                                 const config::LoadedConfig& config);

  OperatorPresenter presenter_;  ///< owns the engine; no engine only while connectTo() waits
  bool connecting_ = false;
  EngineFactory factory_;
  ConnectionSettings connection_;
  std::vector<runtime::TelemetrySample> telemetry_;

  BoardViewStack* views_ = nullptr;
  OperationPanel* panel_ = nullptr;
  StatusFields* status_ = nullptr;
  TuningPanel* tuning_ = nullptr;
  SeenImpactPanel* seen_ = nullptr;
  TurnPanel* turn_ = nullptr;
  PlotPanel* plots_ = nullptr;
  QLabel* status_view_ = nullptr;
  QString gl_message_;

  double turn_arm_time_ = -1.0;      ///< engine time of the turn's last arm [s]
  double turn_command_time_ = -1.0;  ///< … of its last stay-armed command [s]

  QTimer* timer_ = nullptr;
  static constexpr double kTargetFps = 60.0;  ///< the UI timer and the 3D view's target rate
  unsigned frames_ = 0;                       ///< UI timer ticks (status bar every 6th)
  QTimer* health_timer_ = nullptr;            ///< recorder health, 4 Hz
  std::unique_ptr<CalibrationWizard> commissioning_;  ///< created on first use
  std::unique_ptr<ReplayWindow> replay_;  ///< second window (replay), created on first use
};

}  // namespace dartcatch::ui
