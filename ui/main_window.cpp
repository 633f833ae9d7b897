#include "ui/main_window.hpp"

#include <spdlog/spdlog.h>

#include <QApplication>
#include <QCloseEvent>
#include <QCoreApplication>
#include <QDir>
#include <QDockWidget>
#include <QEventLoop>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSettings>
#include <QShortcut>
#include <QStatusBar>
#include <QTimer>
#include <QVBoxLayout>
#include <exception>
#include <thread>

#include "ui/board_views.hpp"
#include "ui/calibration_wizard.hpp"
#include "ui/connection_dialog.hpp"
#include "ui/dialogs.hpp"
#include "ui/frame_rate.hpp"
#include "ui/operation_panel.hpp"
#include "ui/plot_panel.hpp"
#include "ui/replay_window.hpp"
#include "ui/scene.hpp"
#include "ui/seen_impact_panel.hpp"
#include "ui/status_fields.hpp"
#include "ui/style.hpp"
#include "ui/target_picker.hpp"
#include "ui/tuning_panel.hpp"
#include "ui/turn_panel.hpp"

namespace dartcatch::ui {

using runtime::CatchState;

MainWindow::MainWindow(std::unique_ptr<runtime::Engine> engine, io::ConfigTexts texts,
                       const MainWindowOptions& options, QWidget* parent)
    : QMainWindow(parent), presenter_(std::move(engine)), factory_(options.engine_factory) {
  connection_ = options.connection.value_or(ConnectionSettings::defaults(presenter_.config()));
  resize(1600, 980);
  telemetry_.resize(8192);
  setCentralWidget(build_centre(options.force_2d));
  build_docks(std::move(texts));
  status_ = new StatusFields(statusBar());
  build_menu();
  build_shortcuts();
  start_timers();
  update_engine_info();
  log(tr("engine started (%1); configuration loaded")
          .arg(QString::fromStdString(presenter_.info().description)),
      style::kTextDim);
  if (!gl_message_.isEmpty()) log(gl_message_, style::kWarn);
  tick();
}

MainWindow::~MainWindow() {
  qApp->removeEventFilter(this);
  timer_->stop();
  presenter_.set_engine(nullptr);  // the category-1 stop before the widgets go
}

// Centre: view presets above the board view.
QWidget* MainWindow::build_centre(bool force_2d) {
  const config::Config& config = presenter_.config();
  auto* centre = new QWidget(this);
  auto* cl = new QVBoxLayout(centre);
  cl->setContentsMargins(0, 0, 0, 0);
  cl->setSpacing(0);
  auto* presets = new QWidget(centre);
  presets->setStyleSheet(QString("background: %1").arg(style::css(style::kPanel)));
  auto* pl = new QHBoxLayout(presets);
  pl->setContentsMargins(8, 4, 8, 4);
  pl->addWidget(new QLabel(tr("View"), presets));
  views_ = new BoardViewStack(config.robot, config.board, force_2d, centre);
  connect(views_, &BoardViewStack::fellBackTo2d, this, &MainWindow::use_2d_view);
  if (!views_->usingGl()) use_2d_view(views_->fallbackReason());
  views_->addPresets(pl, this);
  pl->addStretch(1);
  status_view_ = new QLabel(presets);
  status_view_->setObjectName("status_view");  // the 3D view's frame rate (tests)
  status_view_->setStyleSheet(QString("color: %1").arg(style::css(style::kTextDim)));
  pl->addWidget(status_view_);
  cl->addWidget(presets);
  cl->addWidget(views_, 1);
  return centre;
}

// Left: operation; right: tuning; bottom: plots.
void MainWindow::build_docks(io::ConfigTexts texts) {
  auto* op_dock = new QDockWidget(tr("Operation"), this);
  op_dock->setObjectName("operation");
  op_dock->setFeatures(QDockWidget::DockWidgetMovable);
  auto* scroll = new QScrollArea(op_dock);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  panel_ = new OperationPanel(presenter_.config().board);
  panel_->setProfiles(presenter_.engine().profiles());
  scroll->setWidget(panel_);
  scroll->setMinimumWidth(380);
  op_dock->setWidget(scroll);
  addDockWidget(Qt::LeftDockWidgetArea, op_dock);
  connect_operation_panel();
  // The operation column runs the full height (the last throw and the event log stay visible
  // without scrolling); the plots span the view and the tuning column.
  setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);

  tuning_ = new TuningPanel(std::move(texts), this);
  auto* tune_dock = new QDockWidget(tr("Tuning"), this);
  tune_dock->setObjectName("tuning");
  auto* tscroll = new QScrollArea(tune_dock);
  tscroll->setWidgetResizable(true);
  tscroll->setFrameShape(QFrame::NoFrame);
  tscroll->setWidget(tuning_);
  tscroll->setMinimumWidth(330);
  tune_dock->setWidget(tscroll);
  addDockWidget(Qt::RightDockWidgetArea, tune_dock);
  connect(tuning_, &TuningPanel::applyRequested, this,
          [this](const config::LoadedConfig& tuned) { apply_tuning(tuned, tr("apply tuning")); });

  // Below the tuning, one tab each: the turn of three darts, and what the cameras saw after
  // each impact (its Apply feeds the tuning's rotation.aim_offset). The turn in front.
  turn_ = new TurnPanel(this);
  auto* turn_dock = new QDockWidget(tr("Turn"), this);
  turn_dock->setObjectName("turn");
  turn_dock->setWidget(turn_);
  addDockWidget(Qt::RightDockWidgetArea, turn_dock);
  splitDockWidget(tune_dock, turn_dock, Qt::Vertical);
  seen_ = new SeenImpactPanel(this);
  auto* seen_dock = new QDockWidget(tr("Seen impact"), this);
  seen_dock->setObjectName("seen_impact");
  seen_dock->setWidget(seen_);
  tabifyDockWidget(turn_dock, seen_dock);
  turn_dock->raise();
  connect_turn();
  connect(seen_, &SeenImpactPanel::applyRequested, this, [this](const Vec2& aim) {
    const QString key = "prediction.rotation.aim_offset";
    const QString value = QString("[%1, %2]").arg(aim.x(), 0, 'g', 6).arg(aim.y(), 0, 'g', 6);
    const QString before = tuning_->value(key);
    std::optional<config::LoadedConfig> tuned;
    if (tuning_->setValue(key, value)) tuned = tuning_->validate();
    if (!tuned) {
      QString why = tuning_->errorText(key);
      if (before.isEmpty())
        why = tr("the configuration in force has no prediction.yaml rotation.aim_offset");
      log(tr("aim offset %1 refused: %2").arg(value, why.isEmpty() ? tr("invalid") : why),
          style::kFault);
      if (!before.isEmpty()) (void)tuning_->setValue(key, before);  // the field as it was
      return;
    }
    apply_tuning(*tuned, tr("aim offset %1 m").arg(value));
  });

  plots_ = new PlotPanel(30000, this);
  auto* plot_dock = new QDockWidget(tr("Live plots"), this);
  plot_dock->setObjectName("plots");
  plot_dock->setWidget(plots_);
  addDockWidget(Qt::BottomDockWidgetArea, plot_dock);
  resizeDocks({plot_dock}, {300}, Qt::Vertical);
}

void MainWindow::apply_tuning(const config::LoadedConfig& tuned, const QString& what) {
  const runtime::CommandResult r = presenter_.apply_tuning(tuned);
  report(what, r);
  const QString msg = r.kind == runtime::CommandResult::Kind::kAccepted ? tr("applied")
                      : r.kind == runtime::CommandResult::Kind::kQueued
                          ? tr("queued: applied at the next safe state")
                          : tr("refused: %1").arg(QString::fromStdString(r.message));
  tuning_->setApplyResult(msg, r.ok());
}

void MainWindow::connect_turn() {
  TurnPanel* turn = turn_;
  connect(turn, &TurnPanel::turnStarted, this, [this, turn] {
    log(tr("turn started: %1").arg(turn->proposalText().remove(QRegularExpression("<[^>]*>"))),
        style::kAccent);
    turn_arm_time_ = turn_command_time_ = -1.0;
    // The turn's darts stay in the board until its end (the simulated player's; a robot's
    // player does so anyway).
    if (presenter_.info().simulated) {
      report(tr("darts stay in the board"), presenter_.set_darts_per_turn(model::kDartsPerTurn));
    }
    present_turn(presenter_.snapshot());  // stay armed and the first dart's target at once
  });
  connect(turn, &TurnPanel::pullClicked, this, [this] {
    if (presenter_.has_engine()) report(tr("pull darts"), presenter_.pull_darts());
  });
  connect(turn, &TurnPanel::turnEnded, this, [this, turn] {
    QString last = turn->resultText().split("<br>").last();
    log(last.remove(QRegularExpression("<[^>]*>")), style::kAccent);
    if (!presenter_.has_engine()) return;
    report(tr("stay armed off"), presenter_.set_stay_armed(false));
    if (presenter_.info().simulated) (void)presenter_.set_darts_per_turn(1);  // pulled after it
    const CatchState s = presenter_.snapshot().state;
    // The engine may have re-armed for a dart the turn no longer has; a dart in the air or in
    // the board's hold is left to finish.
    if (s == CatchState::kArmed || s == CatchState::kTracking || s == CatchState::kReturning) {
      (void)presenter_.disarm();
    }
  });
}

void MainWindow::connect_operation_panel() {
  connect(panel_, &OperationPanel::enableClicked, this, &MainWindow::enableDrives);
  connect(panel_, &OperationPanel::disableClicked, this, &MainWindow::disableDrives);
  connect(panel_, &OperationPanel::armClicked, this, &MainWindow::arm);
  connect(panel_, &OperationPanel::disarmClicked, this, &MainWindow::disarm);
  connect(panel_, &OperationPanel::resetClicked, this, &MainWindow::resetFault);
  connect(panel_, &OperationPanel::stopClicked, this, &MainWindow::emergencyStop);
  connect(panel_, &OperationPanel::throwClicked, this, &MainWindow::throwNow);
  connect(panel_, &OperationPanel::autoThrowChanged, this, [this](bool on, double period) {
    if (!presenter_.has_engine()) return;  // connectTo() waits (a disabled spin box emits)
    report(on ? tr("auto-throw on") : tr("auto-throw off"), presenter_.set_auto_throw(on, period));
  });
  connect(panel_, &OperationPanel::profileChosen, this, [this](const QString& p) {
    if (!presenter_.has_engine()) return;
    report(tr("profile %1").arg(p), presenter_.set_profile(p.toStdString()));
  });
  connect(panel_->picker(), &TargetPicker::targetChosen, this, &MainWindow::on_target_chosen);
}

void MainWindow::build_menu() {
  auto* file = menuBar()->addMenu(tr("&File"));
  QAction* connection =
      file->addAction(tr("&Connection…"), this, &MainWindow::openConnectionDialog);
  connection->setObjectName("action_connection");
  connection->setEnabled(static_cast<bool>(factory_));
  connection->setToolTip(tr("Embedded simulator or a robot (camera server, drive bus)"));
  file->addSeparator();
  QAction* replay = file->addAction(tr("&Replay and inspection…"), this, [this] { openReplay(); });
  replay->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
  replay->setToolTip(tr("Browse, play back, re-run and export the logged throws"));
  QAction* open_logs =
      file->addAction(tr("&Open log folder…"), this, [this] { openReplay()->openFolderDialog(); });
  open_logs->setShortcut(QKeySequence::Open);
  file->addSeparator();
  QAction* commissioning =
      file->addAction(tr("Co&mmissioning…"), this, [this] { (void)openCommissioning(); });
  commissioning->setObjectName("action_commissioning");
  commissioning->setToolTip(
      tr("Calibration wizard: cameras, board, frame mode, latency, dart (dartcatch-cli "
         "calibrate), in a simulated world"));
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);
}

// Esc: one key, always, wherever the focus is — in this window by the shortcut, in any other
// window or dialog of the application by eventFilter() (a modal dialog shadows an application
// shortcut; none of ours is modal, but a style's or Qt's own may be).
void MainWindow::build_shortcuts() {
  auto* esc = new QShortcut(QKeySequence(Qt::Key_Escape), this);
  esc->setContext(Qt::ApplicationShortcut);
  connect(esc, &QShortcut::activated, this, &MainWindow::emergencyStop);
  qApp->installEventFilter(this);
  auto* space = new QShortcut(QKeySequence(Qt::Key_Space), this);
  connect(space, &QShortcut::activated, this, &MainWindow::toggleArm);
  auto* t = new QShortcut(QKeySequence(Qt::Key_T), this);
  connect(t, &QShortcut::activated, this, &MainWindow::throwNow);
}

void MainWindow::start_timers() {
  timer_ = new QTimer(this);
  timer_->setTimerType(Qt::PreciseTimer);
  timer_->setInterval(int(1000 / kTargetFps));                                     // ≈ 60 Hz
  connect(timer_, &QTimer::timeout, this, [this] { frame(++frames_ % 6 == 0); });  // status 10 Hz
  timer_->start();
  health_timer_ = new QTimer(this);
  health_timer_->setInterval(250);  // the recorder's counters: 4 Hz is plenty, not every frame
  connect(health_timer_, &QTimer::timeout, this, &MainWindow::poll_recorder);
  health_timer_->start();
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
  // Esc pressed in another window of the application (a dialog, the replay window): the
  // emergency stop too. In this window the Esc shortcut has taken the key before any KeyPress.
  if (event->type() == QEvent::KeyPress) {
    auto* key = static_cast<QKeyEvent*>(event);
    auto* w = qobject_cast<QWidget*>(watched);
    if (key->key() == Qt::Key_Escape && !key->isAutoRepeat() && w != nullptr &&
        w->window() != this) {
      emergencyStop();
      return true;  // Esc is the emergency stop here: it does not also cancel the dialog
    }
  }
  return QMainWindow::eventFilter(watched, event);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  // A closing window stops the robot (Engine::stop: the category-1 stop, drives disabled); ask
  // first if it is armed or catching.
  if (presenter_.busy()) {
    const runtime::CatchState s = presenter_.engine().snapshot().state;
    QMessageBox box(QMessageBox::Warning, tr("Close Dartcatch"),
                    tr("The robot is %1. Closing stops it (controlled stop, drives disabled).")
                        .arg(QString(runtime::to_string(s))),
                    QMessageBox::Close | QMessageBox::Cancel, this);
    box.setObjectName("close_armed");
    box.setDefaultButton(QMessageBox::Cancel);
    if (exec_without_blocking(box) != QMessageBox::Close) {
      event->ignore();
      return;
    }
  }
  event->accept();
}

CalibrationWizard* MainWindow::openCommissioning() {
  if (!commissioning_) {
    if (!presenter_.has_engine()) {
      log(tr("commissioning: wait until the engine is connected"), style::kWarn);
      return nullptr;
    }
    CalibrationWizardOptions o;
    o.cli = QDir(QCoreApplication::applicationDirPath()).filePath("dartcatch-cli");
    o.texts = presenter_.engine().config_texts();  // the configuration in force, tuning included
    if (connection_.mode == ConnectionSettings::Mode::kRobot) {  // commission that robot
      o.robot_camera = connection_.camera.text();
      if (connection_.camera_multicast) o.robot_multicast = connection_.multicast_group;
      o.robot_drives = connection_.drives.text();
    }
    // The robot serves one master: a step that moves it takes it from this window's engine,
    // which goes on with the embedded simulator until File ▸ Connection… connects it again.
    o.release_robot = [this] {
      if (connection_.mode != ConnectionSettings::Mode::kRobot) return;
      ConnectionSettings simulator = connection_;
      simulator.mode = ConnectionSettings::Mode::kSimulator;
      log(tr("commissioning: the robot is handed to the calibration wizard; the window runs the "
             "embedded simulator (File ▸ Connection… connects the robot again)"),
          style::kWarn);
      (void)connectTo(simulator);
    };
    commissioning_ = std::make_unique<CalibrationWizard>(std::move(o));
    connect(
        commissioning_.get(), &CalibrationWizard::configurationWritten, this,
        [this](const QString& folder) {
          log(tr("commissioning: configuration written to %1 (start with --config %1)").arg(folder),
              style::kAccent);
        });
  }
  commissioning_->show();
  commissioning_->raise();
  commissioning_->activateWindow();
  return commissioning_.get();
}

ReplayWindow* MainWindow::openReplay(const QString& folder) {
  if (!replay_) {
    ReplayWindowOptions o;
    o.force_2d = !using_gl();
    replay_ = std::make_unique<ReplayWindow>(presenter_.config(), o);
    // Re-run: the log's configuration plus the tuning panel's fields as they stand now.
    replay_->setTuningSource([this] { return tuning_->assignments(); });
    if (folder.isEmpty()) {
      replay_->setFolder(QString::fromStdString(presenter_.info().log_folder.string()));
    }
  }
  if (!folder.isEmpty()) replay_->setFolder(folder);
  replay_->show();
  replay_->raise();
  replay_->activateWindow();
  return replay_.get();
}

void MainWindow::use_2d_view(const QString& why) {
  gl_message_ = tr("OpenGL unavailable (%1): 2D view").arg(why);
  if (panel_) log(gl_message_, style::kWarn);
}

bool MainWindow::using_gl() const { return views_->usingGl(); }
TargetPicker* MainWindow::picker() const { return panel_->picker(); }
QGroupBox* MainWindow::simulatedPlayerGroup() const { return panel_->simulatedPlayerGroup(); }
QWidget* MainWindow::boardView() const { return views_->currentWidget(); }
QImage MainWindow::grabBoardView() { return views_->grabView(); }

QString MainWindow::stateText() const { return panel_->stateText(); }
QString MainWindow::reasonText() const { return panel_->reasonText(); }
QString MainWindow::lastThrowText() const { return panel_->lastThrowText(); }
QString MainWindow::logText() const { return panel_->logText(); }

void MainWindow::log(const QString& text, const QColor& color) {
  const QString stamp = presenter_.have_snapshot()
                            ? QString::asprintf("%8.3f s", presenter_.snapshot().time)
                            : QString("       -  ");
  panel_->log(stamp, text, color);
}

void MainWindow::report(const QString& what, const runtime::CommandResult& r) {
  const QString msg = QString::fromStdString(r.message);
  switch (r.kind) {
    case runtime::CommandResult::Kind::kAccepted:
      log(what + (msg.isEmpty() ? "" : ": " + msg), style::kText);
      break;
    case runtime::CommandResult::Kind::kQueued:
      log(what + tr(" queued") + (msg.isEmpty() ? "" : ": " + msg), style::kWarn);
      break;
    case runtime::CommandResult::Kind::kRefused:
      log(what + tr(" refused: ") + msg, style::kFault);
      statusBar()->showMessage(what + tr(" refused: ") + msg, 5000);
      break;
  }
}

// While connectTo() waits there is no engine: the controls are disabled, and a shortcut that
// still fires does nothing.
void MainWindow::enableDrives() {
  if (presenter_.has_engine()) report(tr("enable"), presenter_.enable());
}
void MainWindow::disableDrives() {
  if (presenter_.has_engine()) report(tr("disable"), presenter_.disable());
}
void MainWindow::arm() {
  if (!presenter_.has_engine()) return;
  const auto t = picker()->target();
  if (!t) {
    log(tr("arm: choose a target area first"), style::kWarn);
    statusBar()->showMessage(tr("Choose a target area first"), 4000);
    return;
  }
  report(tr("arm %1").arg(area_name(*t)), presenter_.arm(*t));
}
void MainWindow::disarm() {
  if (presenter_.has_engine()) report(tr("disarm"), presenter_.disarm());
  turn_->endTurn(tr("disarmed"));
}
void MainWindow::toggleArm() {
  const auto c = presenter_.arm_toggle();
  if (c == runtime::OperatorCommand::kDisarm) disarm();
  if (c == runtime::OperatorCommand::kArm) arm();
}
void MainWindow::emergencyStop() {
  if (presenter_.has_engine()) report(tr("EMERGENCY STOP"), presenter_.emergency_stop());
}
void MainWindow::resetFault() {
  if (presenter_.has_engine()) report(tr("reset fault"), presenter_.reset_fault());
}
void MainWindow::throwNow() {
  if (presenter_.has_engine()) report(tr("throw"), presenter_.throw_now());
}

void MainWindow::on_target_chosen(const model::TargetArea& a) {
  log(tr("target %1 chosen").arg(area_name(a)), style::kText);
  if (presenter_.retarget_on_choice()) {  // change the armed target at once
    report(tr("disarm"), presenter_.disarm());
    report(tr("arm %1").arg(area_name(a)), presenter_.arm(a));
  }
  update_controls();
}

void MainWindow::setEngine(std::unique_ptr<runtime::Engine> engine,
                           const ConnectionSettings& connection) {
  presenter_.set_engine(std::move(engine));
  connection_ = connection;
  panel_->resetLastThrow();
  plots_->clear();
  panel_->setProfiles(presenter_.engine().profiles());
  panel_->showAutoThrow(false);
  update_engine_info();
  log(tr("engine: %1").arg(QString::fromStdString(presenter_.info().description)), style::kText);
  tick();
}

std::unique_ptr<runtime::Engine> MainWindow::create_engine(const ConnectionSettings& c,
                                                           const config::LoadedConfig& config) {
  std::unique_ptr<runtime::Engine> made;
  std::exception_ptr failure;
  QEventLoop loop;
  std::thread worker([&] {
    try {
      made = factory_(c, config);
    } catch (...) {
      failure = std::current_exception();
    }
    QMetaObject::invokeMethod(&loop, &QEventLoop::quit, Qt::QueuedConnection);
  });
  loop.exec();  // returns early only if the application quits; the join below still waits
  worker.join();
  if (failure) std::rethrow_exception(failure);
  return made;
}

void MainWindow::set_controls_enabled(bool on) {
  centralWidget()->setEnabled(on);
  for (QDockWidget* dock : findChildren<QDockWidget*>()) dock->setEnabled(on);
  menuBar()->setEnabled(on);
}

bool MainWindow::connectTo(const ConnectionSettings& c) {
  if (!factory_ || connecting_) return false;
  // The old engine goes first: a robot engine holds the drive bus's UDP port. Its configuration
  // (tuning included) and the files it came from go on in the new one.
  const config::LoadedConfig config{presenter_.engine().config(),
                                    presenter_.engine().config_texts()};
  presenter_.set_engine(nullptr);
  // The window keeps drawing while the factory works on a worker thread; nothing can be
  // commanded meanwhile (there is no engine): the controls are disabled and say why.
  connecting_ = true;
  panel_->showConnecting(c.description());
  log(tr("connecting to the %1…").arg(c.description()), style::kTextDim);
  set_controls_enabled(false);
  QApplication::setOverrideCursor(Qt::BusyCursor);
  std::unique_ptr<runtime::Engine> next;
  QString error;
  try {
    next = create_engine(c, config);
  } catch (const std::exception& e) {
    error = QString::fromUtf8(e.what());
  }
  ConnectionSettings in_force = c;
  if (!next) {
    in_force.mode = ConnectionSettings::Mode::kSimulator;
    try {
      next = create_engine(in_force, config);
    } catch (const std::exception& e) {  // cannot happen with a valid configuration
      error +=
          tr("\nThe embedded simulator did not start either: %1").arg(QString::fromUtf8(e.what()));
    }
  }
  QApplication::restoreOverrideCursor();
  set_controls_enabled(true);
  connecting_ = false;
  const bool running = next != nullptr;
  if (running) {
    setEngine(std::move(next), in_force);
  } else {  // no engine at all: nothing to show or command any more
    timer_->stop();
    health_timer_->stop();
  }
  if (error.isEmpty()) return true;
  log(tr("connection to %1 failed: %2").arg(c.description(), error), style::kFault);
  auto* box = new QMessageBox(QMessageBox::Critical, tr("Connection failed"),
                              tr("Could not connect to the %1.").arg(c.description()),
                              QMessageBox::Ok, this);
  box->setObjectName("connection_error");
  box->setInformativeText(
      error + (running ? tr("\n\nThe window goes on with the embedded simulator.") : QString()));
  box->setAttribute(Qt::WA_DeleteOnClose);
  if (!running) connect(box, &QMessageBox::finished, this, &QWidget::close);
  box->show();  // not modal: the engine keeps being shown, the E-stop button stays usable
  return false;
}

void MainWindow::openConnectionDialog() {
  if (!factory_) return;
  ConnectionDialog dialog(connection_, ConnectionSettings::defaults(presenter_.config()), this);
  if (exec_without_blocking(dialog) != QDialog::Accepted) return;
  const std::optional<ConnectionSettings> c = dialog.settings();
  if (!c) return;  // OK is disabled while a field is invalid
  QSettings settings;
  save_connection_settings(settings, *c);
  connectTo(*c);
}

void MainWindow::update_engine_info() {
  const runtime::EngineInfo& info = presenter_.info();
  setWindowTitle(tr("Dartcatch — operator — %1").arg(QString::fromStdString(info.description)));
  status_->showEngine(info);
  panel_->setSimulated(info.simulated);
  poll_recorder();
}

void MainWindow::poll_recorder() {
  if (!presenter_.has_engine()) return;
  status_->showRecorder(presenter_.info(), presenter_.engine().recorder_health(),
                        presenter_.snapshot().frames_unlogged);
}

void MainWindow::update_controls() {
  panel_->setCommandStates(presenter_.commands(picker()->target().has_value()));
}

void MainWindow::tick() { frame(true); }

void MainWindow::frame(bool status) {
  if (!presenter_.has_engine()) return;  // connectTo() waits for the next engine
  const OperatorPresenter::Frame& f = presenter_.poll();
  present_state(f);
  present_views_and_plots(f.snapshot);
  tuning_->setPending(f.snapshot.params_pending);
  update_controls();
  // Status bar: at 10 Hz from the timer (numbers that change every frame are unreadable at 60 Hz
  // and each new text lays the status bar out again), every call of tick().
  if (status) present_status(f.snapshot);
}

// State badge, reason, target, the last throw and the session; the event log.
void MainWindow::present_state(const OperatorPresenter::Frame& f) {
  const runtime::Snapshot& snap = f.snapshot;
  if (f.first && panel_->autoThrow() != snap.auto_throw) {
    panel_->showAutoThrow(snap.auto_throw);  // started with --auto-throw: show it, send nothing
  }
  if (f.state_changed) {
    log(tr("state %1 → %2").arg(state_name(f.before), state_name(snap.state)),
        state_color(snap.state));
  }
  panel_->showSnapshot(snap);
  const runtime::ThrowResult& t = snap.last_throw;
  if (panel_->showLastThrow(t)) {
    if (!t.armed) {  // nobody tried to catch it: say so, here and in the session log
      log(tr("throw #%1 while not armed: uncaught, it hit %2").arg(t.index).arg(area_name(t.area)),
          style::kWarn);
      spdlog::warn("throw #{} while not armed: uncaught, it hit {}", t.index,
                   area_name(t.area).toStdString());
    } else {
      QString seen;
      if (t.seen_minus_predicted.allFinite()) {
        seen = tr(", seen − predicted (%1, %2) mm")
                   .arg(t.seen_minus_predicted.x() * 1e3, 0, 'f', 2)
                   .arg(t.seen_minus_predicted.y() * 1e3, 0, 'f', 2);
      }
      log(tr("throw #%1: target %2, hit %3, miss %4 mm%5")
              .arg(t.index)
              .arg(area_name(t.target), area_name(t.area))
              .arg(t.miss_distance * 1e3, 0, 'f', 1)
              .arg(seen),
          t.area == t.target ? style::kOk : style::kFault);
    }
  }
  panel_->showSession(snap.hits, snap.throws);
  seen_->showSnapshot(snap);
  seen_->setApplyAllowed(presenter_.has_engine());
  present_turn(snap);
}

// The turn (turn_panel.hpp): the panel keeps the score, the window arms each dart's target.
void MainWindow::present_turn(const runtime::Snapshot& snap) {
  TurnPanel* turn = turn_;
  turn->setPickerTarget(picker()->target());
  turn->showSnapshot(snap);
  const bool can_arm = snap.state == CatchState::kReady || snap.state == CatchState::kArmed;
  turn->setPlayAllowed(presenter_.has_engine() && can_arm);
  if (turn->active() && snap.state == CatchState::kFault) {
    turn->endTurn(tr("fault: %1").arg(QString::fromUtf8(snap.reason.data())));
  }
  if (!turn->active() || !presenter_.has_engine()) return;
  const std::optional<model::TargetArea> next = turn->nextTarget();
  if (!next) return;
  if (!snap.stay_armed && snap.time - turn_command_time_ > 0.5) {
    turn_command_time_ = snap.time;
    report(tr("stay armed"), presenter_.set_stay_armed(true));
  }
  // Ready (the first dart, or a dart thrown while not armed), or armed — or returning to be
  // armed again at home — on another target: the next dart's target. At most twice a second.
  const bool other = !snap.target_set || snap.target != *next;
  const bool wrong = snap.state == CatchState::kReady ||
                     (snap.state == CatchState::kArmed && other) ||
                     (snap.state == CatchState::kReturning && snap.stay_armed && other);
  if (wrong && snap.time - turn_arm_time_ > 0.5) {
    turn_arm_time_ = snap.time;
    report(tr("turn: arm %1").arg(area_name(*next)), presenter_.arm(*next));
  }
}

void MainWindow::present_views_and_plots(const runtime::Snapshot& snap) {
  const config::Config& config = presenter_.config();
  views_->setScene(make_scene(snap, config.robot, config.board, config.dart));
  picker()->setDartsInBoard(
      std::span(snap.stuck.data(), std::size_t(std::clamp(snap.stuck_darts, 0, 3))),
      config.dart.body);
  const std::size_t n = presenter_.engine().drain_telemetry(telemetry_);
  plots_->append(std::span<const runtime::TelemetrySample>(telemetry_.data(), n));
  plots_->setForceLimits(snap.force_min, snap.force_max);
}

void MainWindow::present_status(const runtime::Snapshot& snap) {
  status_->showHealth(snap, drive_state_names(snap));
  // The frame rate the 3D view really presents (frameSwapped), amber when it cannot keep up.
  const double fps = views_->framesPerSecond();
  status_view_->setText(using_gl() ? frame_rate_text(tr("OpenGL 3D"), fps, kTargetFps)
                                   : tr("2D view (no OpenGL)"));
  const QString css =
      QString("color: %1")
          .arg(style::css(using_gl() && fps < 0.9 * kTargetFps ? style::kWarn : style::kTextDim));
  style::set_style_sheet(status_view_, css);
}

}  // namespace dartcatch::ui
