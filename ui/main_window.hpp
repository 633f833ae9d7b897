#pragma once
// MainWindow (issue 8 "Main window"): the operator application around one runtime::Engine.
// Centre: the 3D view (or the 2D fallback). Left: state and fault reason (always visible), the
// target picker, Enable/Arm/Disarm/Reset and the emergency stop, the simulated player (Throw,
// auto-throw, profile), the last throw, an event log. Docks: live plots, tuning. Status bar:
// control rate and overruns, camera rate and latency, drive states, pending parameters.
// A 60 Hz timer pulls the latest snapshot and the telemetry; the window only presents them and
// sends commands (thin window: no physics here).
// Shortcuts: Esc = emergency stop (application-wide, always), Space = arm/disarm,
// T = throw (simulation), 1–4 = view presets, Ctrl+Return = apply tuning.

#include <QMainWindow>
#include <QString>
#include <memory>
#include <vector>

#include "io/config.hpp"
#include "runtime/engine_api.hpp"

class QLabel;
class QPushButton;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QPlainTextEdit;
class QStackedWidget;
class QTimer;

namespace dartcatch::ui {

class BoardView2D;
class BoardView3D;
class PlotPanel;
class TargetPicker;
class TuningPanel;

struct MainWindowOptions {
  bool force_2d = false;  ///< --no-gl: never create the OpenGL view
};

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  /// `texts`: the configuration files in force (io::load_config_with_texts), for the tuning panel.
  MainWindow(std::unique_ptr<runtime::Engine> engine, io::ConfigTexts texts,
             const MainWindowOptions& options = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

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

 public slots:
  void enableDrives();
  void disableDrives();
  void arm();
  void disarm();
  void toggleArm();
  void emergencyStop();
  void resetFault();
  void throwNow();
  /// One UI frame: snapshot → widgets, telemetry → plots (the 60 Hz timer calls it).
  void tick();

 private:
  QWidget* build_operation_panel();
  void build_status_bar();
  void use_2d_view(const QString& why);
  void report(const QString& what, const runtime::CommandResult& r);
  void log(const QString& text, const QColor& color);
  void update_controls();

  std::unique_ptr<runtime::Engine> engine_;
  io::Config config_;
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
  QPlainTextEdit* log_ = nullptr;

  QLabel* status_control_ = nullptr;
  QLabel* status_camera_ = nullptr;
  QLabel* status_drives_ = nullptr;
  QLabel* status_pending_ = nullptr;
  QLabel* status_view_ = nullptr;
  QTimer* timer_ = nullptr;
  int last_throw_index_ = -1;
};

}  // namespace dartcatch::ui
