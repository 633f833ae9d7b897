#include "ui/main_window.hpp"

#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDateTime>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QEventLoop>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QShortcut>
#include <QStackedWidget>
#include <QStatusBar>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <cmath>
#include <exception>
#include <thread>

#include "common/cia402.hpp"
#include "ui/board_view_2d.hpp"
#include "ui/board_view_3d.hpp"
#include "ui/connection_dialog.hpp"
#include "ui/dialogs.hpp"
#include "ui/plot_panel.hpp"
#include "ui/replay_window.hpp"
#include "ui/scene.hpp"
#include "ui/style.hpp"
#include "ui/target_picker.hpp"
#include "ui/tuning_panel.hpp"

namespace dartcatch::ui {
namespace {

using runtime::CatchState;

QColor state_color(CatchState s) {
  switch (s) {
    case CatchState::kDisabled:
      return QColor(0x6b, 0x72, 0x7b);
    case CatchState::kEnabling:
      return style::kWarn;
    case CatchState::kReady:
      return style::kOk;
    case CatchState::kArmed:
      return style::kAccent;
    case CatchState::kTracking:
      return style::kEstimate;
    case CatchState::kCatching:
      return style::kImpact;
    case CatchState::kHold:
      return QColor(0xa7, 0x8b, 0xfa);
    case CatchState::kReturning:
      return QColor(0x2d, 0xd4, 0xbf);
    case CatchState::kFault:
      return style::kFault;
  }
  return style::kText;
}

QString state_name(CatchState s) { return QString(runtime::to_string(s)).toUpper(); }

QString area_name(const model::TargetArea& a) {
  return QString::fromStdString(model::to_string(a));
}

// CiA 402 statusword → the short state name (one decoding: common/cia402.hpp).
QString drive_state(std::uint16_t sw) { return cia402::short_name(cia402::state_of(sw)); }

}  // namespace

MainWindow::MainWindow(std::unique_ptr<runtime::Engine> engine, io::ConfigTexts texts,
                       const MainWindowOptions& options, QWidget* parent)
    : QMainWindow(parent),
      engine_(std::move(engine)),
      info_(engine_->info()),
      factory_(options.engine_factory),
      config_(engine_->config()) {
  connection_ = options.connection.value_or(ConnectionSettings::defaults(config_));
  resize(1600, 980);
  telemetry_.resize(8192);

  // Centre: view presets above the board view.
  auto* centre = new QWidget(this);
  auto* cl = new QVBoxLayout(centre);
  cl->setContentsMargins(0, 0, 0, 0);
  cl->setSpacing(0);
  auto* presets = new QWidget(centre);
  presets->setStyleSheet(QString("background: %1").arg(style::css(style::kPanel)));
  auto* pl = new QHBoxLayout(presets);
  pl->setContentsMargins(8, 4, 8, 4);
  pl->addWidget(new QLabel(tr("View"), presets));
  views_ = new QStackedWidget(centre);
  const BoardViews bv = make_board_views(views_, config_.robot, config_.board, options.force_2d);
  view2d_ = bv.view2d;
  view3d_ = bv.view3d;
  if (view3d_ != nullptr) {
    connect(view3d_, &BoardView3D::glFailed, this,
            [this](const QString& why) { use_2d_view(why); });
  } else {
    use_2d_view(options.force_2d ? tr("--no-gl") : bv.why_not);
  }
  add_view_presets(pl, this, view3d_);
  pl->addStretch(1);
  status_view_ = new QLabel(presets);
  status_view_->setObjectName("status_view");  // the 3D view's frame rate (tests)
  status_view_->setStyleSheet(QString("color: %1").arg(style::css(style::kTextDim)));
  pl->addWidget(status_view_);
  cl->addWidget(presets);
  cl->addWidget(views_, 1);
  setCentralWidget(centre);

  // Left: operation.
  auto* op_dock = new QDockWidget(tr("Operation"), this);
  op_dock->setObjectName("operation");
  op_dock->setFeatures(QDockWidget::DockWidgetMovable);
  auto* scroll = new QScrollArea(op_dock);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setWidget(build_operation_panel());
  scroll->setMinimumWidth(380);
  op_dock->setWidget(scroll);
  addDockWidget(Qt::LeftDockWidgetArea, op_dock);
  // The operation column runs the full height (the last throw and the event log stay visible
  // without scrolling); the plots span the view and the tuning column.
  setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);

  // Right: tuning; bottom: plots.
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
  connect(tuning_, &TuningPanel::applyRequested, this, [this](const config::LoadedConfig& tuned) {
    if (!engine_) return;
    const runtime::CommandResult r = engine_->apply_tuning(tuned);
    report(tr("apply tuning"), r);
    const QString msg = r.kind == runtime::CommandResult::Kind::kAccepted ? tr("applied")
                        : r.kind == runtime::CommandResult::Kind::kQueued
                            ? tr("queued: applied at the next safe state")
                            : tr("refused: %1").arg(QString::fromStdString(r.message));
    tuning_->setApplyResult(msg, r.ok());
  });

  plots_ = new PlotPanel(30000, this);
  auto* plot_dock = new QDockWidget(tr("Live plots"), this);
  plot_dock->setObjectName("plots");
  plot_dock->setWidget(plots_);
  addDockWidget(Qt::BottomDockWidgetArea, plot_dock);
  resizeDocks({plot_dock}, {300}, Qt::Vertical);

  build_status_bar();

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
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

  // Shortcuts. Esc: one key, always, wherever the focus is — in this window by the shortcut, in
  // any other window or dialog of the application by eventFilter() (a modal dialog shadows an
  // application shortcut; none of ours is modal, but a style's or Qt's own may be).
  auto* esc = new QShortcut(QKeySequence(Qt::Key_Escape), this);
  esc->setContext(Qt::ApplicationShortcut);
  connect(esc, &QShortcut::activated, this, &MainWindow::emergencyStop);
  qApp->installEventFilter(this);
  auto* space = new QShortcut(QKeySequence(Qt::Key_Space), this);
  connect(space, &QShortcut::activated, this, &MainWindow::toggleArm);
  auto* t = new QShortcut(QKeySequence(Qt::Key_T), this);
  connect(t, &QShortcut::activated, this, &MainWindow::throwNow);

  timer_ = new QTimer(this);
  timer_->setTimerType(Qt::PreciseTimer);
  timer_->setInterval(int(1000 / kTargetFps));                                     // ≈ 60 Hz
  connect(timer_, &QTimer::timeout, this, [this] { frame(++frames_ % 6 == 0); });  // status 10 Hz
  timer_->start();
  health_timer_ = new QTimer(this);
  health_timer_->setInterval(250);  // the recorder's counters: 4 Hz is plenty, not every frame
  connect(health_timer_, &QTimer::timeout, this, &MainWindow::poll_recorder);
  health_timer_->start();
  update_engine_info();
  log(tr("engine started (%1); configuration loaded")
          .arg(QString::fromStdString(info_.description)),
      style::kTextDim);
  if (!gl_message_.isEmpty()) log(gl_message_, style::kWarn);
  tick();
}

MainWindow::~MainWindow() {
  qApp->removeEventFilter(this);
  timer_->stop();
  if (engine_) engine_->stop();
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
  if (engine_) {
    const runtime::CatchState s = engine_->snapshot().state;
    if (s == CatchState::kArmed || s == CatchState::kTracking || s == CatchState::kCatching ||
        s == CatchState::kHold) {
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
  }
  event->accept();
}

ReplayWindow* MainWindow::openReplay(const QString& folder) {
  if (!replay_) {
    ReplayWindowOptions o;
    o.force_2d = !using_gl();
    replay_ = std::make_unique<ReplayWindow>(config_, o);
    // Re-run: the log's configuration plus the tuning panel's fields as they stand now.
    replay_->setTuningSource([this] { return tuning_->assignments(); });
    if (folder.isEmpty()) replay_->setFolder(QString::fromStdString(info_.log_folder.string()));
  }
  if (!folder.isEmpty()) replay_->setFolder(folder);
  replay_->show();
  replay_->raise();
  replay_->activateWindow();
  return replay_.get();
}

QWidget* MainWindow::build_operation_panel() {
  auto* panel = new QWidget;
  auto* v = new QVBoxLayout(panel);
  v->setContentsMargins(8, 8, 8, 8);
  v->setSpacing(8);

  // State (always visible) and fault reason.
  state_ = new QLabel(panel);
  state_->setObjectName("state");
  state_->setAlignment(Qt::AlignCenter);
  state_->setMinimumHeight(40);
  v->addWidget(state_);
  reason_ = new QLabel(panel);
  reason_->setObjectName("reason");
  reason_->setWordWrap(true);
  // Two lines reserved: a fault reason that wraps is never cut to its first line (the scroll
  // area does not always re-lay the panel out when the text grows).
  reason_->setMinimumHeight(2 * reason_->fontMetrics().lineSpacing() + 4);
  reason_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  reason_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  v->addWidget(reason_);

  // Commands.
  auto* cmd = new QGroupBox(tr("Commands"), panel);
  auto* g = new QGridLayout(cmd);
  g->setSpacing(6);
  enable_ = new QPushButton(tr("Enable drives"), cmd);
  disable_ = new QPushButton(tr("Disable"), cmd);
  disable_->setToolTip(tr("Disable the drives (ready or fault)"));
  arm_ = new QPushButton(tr("Arm   [Space]"), cmd);
  disarm_ = new QPushButton(tr("Disarm"), cmd);
  disarm_->setToolTip(tr("Disarm [Space]"));
  reset_ = new QPushButton(tr("Reset fault"), cmd);
  stop_ = new QPushButton(tr("EMERGENCY STOP   [Esc]"), cmd);
  stop_->setObjectName("estop");
  stop_->setMinimumHeight(46);
  stop_->setStyleSheet(
      "QPushButton#estop { background: #b91c1c; color: white; font-weight: bold; font-size: 11pt;"
      " border: 1px solid #7f1d1d; border-radius: 4px; }"
      "QPushButton#estop:hover { background: #dc2626; }");
  arm_->setStyleSheet("QPushButton:enabled { background: #0e7490; font-weight: bold; }");
  for (QPushButton* b : {enable_, disable_, arm_, disarm_, reset_}) b->setMinimumHeight(28);
  // Three columns: drives (enable, disable, reset), arming, and the stop across (compact: the
  // last throw and the event log stay in view).
  g->addWidget(enable_, 0, 0);
  g->addWidget(disable_, 0, 1);
  g->addWidget(reset_, 0, 2);
  g->addWidget(arm_, 1, 0, 1, 2);
  g->addWidget(disarm_, 1, 2);
  g->addWidget(stop_, 2, 0, 1, 3);
  connect(enable_, &QPushButton::clicked, this, &MainWindow::enableDrives);
  connect(disable_, &QPushButton::clicked, this, &MainWindow::disableDrives);
  connect(arm_, &QPushButton::clicked, this, &MainWindow::arm);
  connect(disarm_, &QPushButton::clicked, this, &MainWindow::disarm);
  connect(reset_, &QPushButton::clicked, this, &MainWindow::resetFault);
  connect(stop_, &QPushButton::clicked, this, &MainWindow::emergencyStop);
  for (QPushButton* b : {enable_, disable_, arm_, disarm_, reset_, stop_}) {
    b->setFocusPolicy(Qt::NoFocus);  // Space stays the arm key
  }

  // Target.
  auto* tgt = new QGroupBox(tr("Target"), panel);
  auto* tl = new QVBoxLayout(tgt);
  picker_ = new TargetPicker(config_.board, tgt);
  picker_->setMaximumHeight(290);  // the whole column fits a 1600×980 window without scrolling
  tl->addWidget(picker_);
  target_ = new QLabel(tgt);
  target_->setObjectName("target");
  target_->setStyleSheet(QString("color: %1").arg(style::css(style::kTextDim)));
  tl->addWidget(target_);
  connect(picker_, &TargetPicker::targetChosen, this, [this](const model::TargetArea& a) {
    log(tr("target %1 chosen").arg(area_name(a)), style::kText);
    if (engine_ && snap_.state == CatchState::kArmed) {  // change the armed target at once
      report(tr("disarm"), engine_->disarm());
      report(tr("arm %1").arg(area_name(a)), engine_->arm(a));
    }
    update_controls();
  });

  // Simulated player.
  auto* sim = new QGroupBox(tr("Simulated player"), panel);
  sim->setObjectName("simulated_player");
  sim_group_ = sim;
  auto* sl = new QGridLayout(sim);
  throw_ = new QPushButton(tr("Throw   [T]"), sim);
  throw_->setFocusPolicy(Qt::NoFocus);
  throw_->setMinimumHeight(28);
  auto_throw_ = new QCheckBox(tr("auto-throw every"), sim);
  auto_period_ = new QDoubleSpinBox(sim);
  auto_period_->setRange(1.0, 60.0);
  auto_period_->setValue(4.0);
  auto_period_->setSuffix(" s");
  auto_period_->setDecimals(1);
  profile_ = new QComboBox(sim);
  for (const std::string& p : engine_->profiles()) profile_->addItem(QString::fromStdString(p));
  sl->addWidget(throw_, 0, 0, 1, 3);
  sl->addWidget(auto_throw_, 1, 0, 1, 2);
  sl->addWidget(auto_period_, 1, 2);
  sl->addWidget(new QLabel(tr("thrower profile"), sim), 2, 0, 1, 2);
  sl->addWidget(profile_, 2, 2);
  connect(throw_, &QPushButton::clicked, this, &MainWindow::throwNow);
  auto send_auto = [this] {
    if (!engine_) return;  // connectTo() waits (a disabled spin box emits editingFinished)
    report(auto_throw_->isChecked() ? tr("auto-throw on") : tr("auto-throw off"),
           engine_->set_auto_throw(auto_throw_->isChecked(), auto_period_->value()));
  };
  connect(auto_throw_, &QCheckBox::toggled, this, send_auto);
  connect(auto_period_, &QDoubleSpinBox::editingFinished, this, [this, send_auto] {
    if (auto_throw_->isChecked()) send_auto();
  });
  connect(profile_, &QComboBox::currentTextChanged, this, [this](const QString& p) {
    if (!engine_) return;
    report(tr("profile %1").arg(p), engine_->set_profile(p.toStdString()));
  });

  // Last throw.
  auto* res = new QGroupBox(tr("Last throw"), panel);
  auto* rl = new QVBoxLayout(res);
  last_throw_ = new QLabel(tr("no throw yet"), res);
  last_throw_->setObjectName("last_throw");
  last_throw_->setTextFormat(Qt::RichText);
  last_throw_->setWordWrap(true);
  session_ = new QLabel(res);
  session_->setObjectName("session");
  rl->addWidget(last_throw_);
  rl->addWidget(session_);

  // Event log.
  auto* lg = new QGroupBox(tr("Events"), panel);
  auto* ll = new QVBoxLayout(lg);
  log_ = new QPlainTextEdit(lg);
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(500);
  log_->setMinimumHeight(110);
  log_->setFocusPolicy(Qt::ClickFocus);
  QFont mono("DejaVu Sans Mono");
  mono.setPointSizeF(8.5);
  log_->setFont(mono);
  ll->addWidget(log_);

  v->addWidget(cmd);
  v->addWidget(tgt);
  v->addWidget(sim);
  v->addWidget(res);
  v->addWidget(lg, 1);
  return panel;
}

void MainWindow::build_status_bar() {
  auto make = [this](const QString& name) {
    auto* l = new QLabel(this);
    l->setObjectName(name);
    statusBar()->addPermanentWidget(l);
    return l;
  };
  status_engine_ = new QLabel(this);  // left, stretching: what the engine is connected to
  status_engine_->setObjectName("status_engine");
  // Takes what the permanent fields leave (a long robot description must not clip them).
  status_engine_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  statusBar()->addWidget(status_engine_, 1);
  status_recorder_ = make("status_recorder");
  status_control_ = make("status_control");
  status_camera_ = make("status_camera");
  status_drives_ = make("status_drives");
  status_pending_ = make("status_pending");
}

void MainWindow::use_2d_view(const QString& why) {
  gl_failed_ = view3d_ != nullptr;
  views_->setCurrentWidget(view2d_);
  view2d_->setMessage(tr("OpenGL 3.3 unavailable (%1): showing the 2D front view").arg(why));
  gl_message_ = tr("OpenGL unavailable (%1): 2D view").arg(why);
  if (log_) log(gl_message_, style::kWarn);
}

QWidget* MainWindow::boardView() const { return views_->currentWidget(); }

QImage MainWindow::grabBoardView() {
  if (using_gl() && views_->currentWidget() == view3d_) return view3d_->grabFramebuffer();
  return view2d_->grab().toImage();
}

QString MainWindow::stateText() const { return state_->text(); }
QString MainWindow::reasonText() const { return reason_->text(); }
QString MainWindow::lastThrowText() const { return last_throw_->text(); }
QString MainWindow::logText() const { return log_->toPlainText(); }

void MainWindow::log(const QString& text, const QColor& color) {
  const QString stamp =
      have_snapshot_ ? QString::asprintf("%8.3f s", snap_.time) : QString("       -  ");
  log_->appendHtml(
      QString("<span style='color:%1'>%2</span>&nbsp;&nbsp;<span style='color:%3'>%4</span>")
          .arg(style::css(style::kTextDim), stamp, style::css(color), text.toHtmlEscaped()));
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
  if (engine_) report(tr("enable"), engine_->enable());
}
void MainWindow::disableDrives() {
  if (engine_) report(tr("disable"), engine_->disable());
}
void MainWindow::arm() {
  if (!engine_) return;
  const auto t = picker_->target();
  if (!t) {
    log(tr("arm: choose a target area first"), style::kWarn);
    statusBar()->showMessage(tr("Choose a target area first"), 4000);
    return;
  }
  report(tr("arm %1").arg(area_name(*t)), engine_->arm(*t));
}
void MainWindow::disarm() {
  if (engine_) report(tr("disarm"), engine_->disarm());
}
void MainWindow::toggleArm() {
  if (snap_.state == CatchState::kArmed || snap_.state == CatchState::kTracking) {
    disarm();
  } else if (snap_.state == CatchState::kReady) {
    arm();
  }
}
void MainWindow::emergencyStop() {
  if (engine_) report(tr("EMERGENCY STOP"), engine_->emergency_stop());
}
void MainWindow::resetFault() {
  if (engine_) report(tr("reset fault"), engine_->reset_fault());
}
void MainWindow::throwNow() {
  if (engine_) report(tr("throw"), engine_->throw_now());
}

void MainWindow::setEngine(std::unique_ptr<runtime::Engine> engine,
                           const ConnectionSettings& connection) {
  if (engine_) engine_->stop();
  engine_ = std::move(engine);
  info_ = engine_->info();
  connection_ = connection;
  config_ = engine_->config();
  have_snapshot_ = false;
  snap_ = {};
  last_throw_index_ = -1;
  last_throw_->setText(tr("no throw yet"));
  plots_->clear();
  {
    const QSignalBlocker block(profile_);  // refilling is not the operator choosing a profile
    profile_->clear();
    for (const std::string& p : engine_->profiles()) profile_->addItem(QString::fromStdString(p));
  }
  const QSignalBlocker block(auto_throw_);
  auto_throw_->setChecked(false);
  update_engine_info();
  log(tr("engine: %1").arg(QString::fromStdString(info_.description)), style::kText);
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

bool MainWindow::connectTo(const ConnectionSettings& c) {
  if (!factory_ || connecting_) return false;
  // The old engine goes first: a robot engine holds the drive bus's UDP port. Its configuration
  // (tuning included) and the files it came from go on in the new one.
  const config::LoadedConfig config{engine_->config(), engine_->config_texts()};
  engine_->stop();
  engine_.reset();
  // The window keeps drawing while the factory works on a worker thread; nothing can be
  // commanded meanwhile (there is no engine): the controls are disabled and say why.
  connecting_ = true;
  state_->setText(tr("CONNECTING"));
  reason_->setText(tr("connecting to the %1…").arg(c.description()));
  log(tr("connecting to the %1…").arg(c.description()), style::kTextDim);
  centralWidget()->setEnabled(false);
  for (QDockWidget* dock : findChildren<QDockWidget*>()) dock->setEnabled(false);
  menuBar()->setEnabled(false);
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
  centralWidget()->setEnabled(true);
  for (QDockWidget* dock : findChildren<QDockWidget*>()) dock->setEnabled(true);
  menuBar()->setEnabled(true);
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
  ConnectionDialog dialog(connection_, ConnectionSettings::defaults(config_), this);
  if (exec_without_blocking(dialog) != QDialog::Accepted) return;
  const std::optional<ConnectionSettings> c = dialog.settings();
  if (!c) return;  // OK is disabled while a field is invalid
  QSettings settings;
  save_connection_settings(settings, *c);
  connectTo(*c);
}

void MainWindow::update_engine_info() {
  const QString description = QString::fromStdString(info_.description);
  setWindowTitle(tr("Dartcatch — operator — %1").arg(description));
  status_engine_->setText(description);
  status_engine_->setToolTip(
      description + "\n" +
      (info_.log_folder.empty()
           ? tr("not recording (start with --log DIR)")
           : tr("throw logs in %1").arg(QString::fromStdString(info_.log_folder.string()))));
  sim_group_->setEnabled(info_.simulated);
  sim_group_->setToolTip(info_.simulated ? QString() : tr("no simulated player on a real robot"));
  poll_recorder();
}

void MainWindow::poll_recorder() {
  if (!engine_) return;
  if (info_.log_folder.empty()) {
    status_recorder_->setText(tr("recorder off"));
    status_recorder_->setStyleSheet(QString("color: %1").arg(style::css(style::kTextDim)));
    return;
  }
  const io::RecorderHealth h = engine_->recorder_health();
  // The engine's own tracking → control ring loses frames for the log too (Snapshot).
  const std::uint64_t drops = h.cycles_dropped + h.frames_dropped + h.events_dropped +
                              h.markers_dropped + snap_.frames_unlogged;
  const bool failing = h.state != io::RecorderState::kOk;
  QString text = (h.throws_written == 1 ? tr("recorder %1 throw · drops %2")
                                        : tr("recorder %1 throws · drops %2"))
                     .arg(h.throws_written)
                     .arg(drops);
  if (h.throws_failed > 0) text += tr(" · %1 failed").arg(h.throws_failed);
  if (failing) {
    text = tr("recorder %1: %2 · %3")
               .arg(io::to_string(h.state), QString::fromStdString(h.message), text);
  }
  status_recorder_->setText(text);
  status_recorder_->setToolTip(
      tr("flight recorder: throws written, samples dropped (a ring full: %1 cycles, %2 frames, "
         "%3 events, %4 markers in the recorder, %5 frames between tracking and control), last "
         "file %6")
          .arg(h.cycles_dropped)
          .arg(h.frames_dropped)
          .arg(h.events_dropped)
          .arg(h.markers_dropped)
          .arg(snap_.frames_unlogged)
          .arg(QString::fromStdString(h.last_file.string())));
  status_recorder_->setStyleSheet(failing || drops > 0 || h.throws_failed > 0
                                      ? QString("color: %1; font-weight: bold")
                                            .arg(style::css(failing ? style::kFault : style::kWarn))
                                      : QString());
}

void MainWindow::update_controls() {
  const CatchState s = snap_.state;
  enable_->setEnabled(s == CatchState::kDisabled);
  disable_->setEnabled(s == CatchState::kReady || s == CatchState::kFault);
  arm_->setEnabled(s == CatchState::kReady && picker_->target().has_value());
  disarm_->setEnabled(s == CatchState::kArmed || s == CatchState::kTracking);
  reset_->setEnabled(s == CatchState::kFault);
  stop_->setEnabled(true);  // always
  throw_->setEnabled(s == CatchState::kReady || s == CatchState::kArmed);
}

void MainWindow::tick() { frame(true); }

void MainWindow::frame(bool status) {
  if (!engine_) return;  // connectTo() waits for the next engine
  engine_->heartbeat();  // the window shows life (runtime.yaml watchdog.operator_timeout)
  // A style sheet set again, even the same one, re-polishes the widget and lays it out again:
  // only when it changes (this runs at 60 Hz).
  const auto set_style = [](QWidget* w, const QString& css) {
    if (w->styleSheet() != css) w->setStyleSheet(css);
  };
  const runtime::Snapshot snap = engine_->snapshot();
  const bool state_changed = !have_snapshot_ || snap.state != snap_.state;
  if (!have_snapshot_ && auto_throw_->isChecked() != snap.auto_throw) {
    const QSignalBlocker block(auto_throw_);  // started with --auto-throw: show it, send nothing
    auto_throw_->setChecked(snap.auto_throw);
  }
  const CatchState before = snap_.state;
  snap_ = snap;
  have_snapshot_ = true;
  if (state_changed) {
    log(tr("state %1 → %2").arg(state_name(before), state_name(snap.state)),
        state_color(snap.state));
  }

  // State badge and reason (always visible).
  const QColor sc = state_color(snap.state);
  state_->setText(state_name(snap.state));
  set_style(state_, QString("background: %1; color: #111418; font-size: 15pt; font-weight: bold;"
                            " border-radius: 4px; padding: 4px;")
                        .arg(style::css(sc)));
  const QString reason = QString::fromUtf8(snap.reason.data());
  if (snap.state == CatchState::kFault || !reason.isEmpty()) {
    reason_->setText(tr("<b>%1</b>%2")
                         .arg(QString(runtime::to_string(snap.fault)).toHtmlEscaped(),
                              reason.isEmpty() ? QString() : ": " + reason.toHtmlEscaped()));
    set_style(reason_, QString("color: %1").arg(style::css(style::kFault)));
  } else {
    reason_->setText(tr("no fault"));
    set_style(reason_, QString("color: %1").arg(style::css(style::kTextDim)));
  }
  if (snap.target_set) {
    target_->setText(tr("engine target: %1 (%2 pts)")
                         .arg(area_name(snap.target))
                         .arg(model::score(snap.target)));
    if (snap.state != CatchState::kReady && snap.state != CatchState::kDisabled) {
      picker_->setTarget(snap.target);
    }
  } else {
    target_->setText(tr("engine target: none — click an area, then Arm"));
  }

  // Last throw.
  const runtime::ThrowResult& t = snap.last_throw;
  if (t.valid && t.index != last_throw_index_) {
    last_throw_index_ = t.index;
    const bool hit = t.area == t.target;
    // A robot's result is estimated (last prediction and x̂); its timings after release are NaN
    // (unknown) and left out.
    QStringList details{tr("miss %1 mm").arg(t.miss_distance * 1e3, 0, 'f', 1)};
    const std::pair<QString, double> timings[] = {
        {tr("detected"), t.release_to_detection},
        {tr("first prediction"), t.release_to_first_prediction},
        {tr("settled"), t.release_to_settled},
        {tr("impact"), t.release_to_impact}};
    for (const auto& [name, seconds] : timings) {
      if (std::isfinite(seconds)) details << tr("%1 %2 ms").arg(name).arg(seconds * 1e3, 0, 'f', 0);
    }
    last_throw_->setText(
        tr("<span style='font-size:13pt'><b>#%1</b> &nbsp; target <b>%2</b> &nbsp; "
           "hit <b style='color:%3'>%4 %5</b></span>%6<br>%7")
            .arg(t.index)
            .arg(area_name(t.target))
            .arg(style::css(hit ? style::kOk : style::kFault))
            .arg(area_name(t.area))
            .arg(hit ? "✔" : "✘")
            .arg(t.truth ? QString() : tr(" &nbsp;(estimated)"))
            .arg(details.join(" · ")));
    log(tr("throw #%1: target %2, hit %3, miss %4 mm")
            .arg(t.index)
            .arg(area_name(t.target), area_name(t.area))
            .arg(t.miss_distance * 1e3, 0, 'f', 1),
        hit ? style::kOk : style::kFault);
  }
  session_->setText(tr("session: %1 / %2 hits").arg(snap.hits).arg(snap.throws));

  // Views and plots.
  const SceneFrame scene = make_scene(snap, config_.robot, config_.board);
  if (using_gl()) view3d_->setScene(scene);
  if (!using_gl() || views_->currentWidget() == view2d_) view2d_->setScene(scene);
  const std::size_t n = engine_->drain_telemetry(telemetry_);
  plots_->append(std::span<const runtime::TelemetrySample>(telemetry_.data(), n));
  plots_->setForceLimits(snap.force_min, snap.force_max);

  tuning_->setPending(snap.params_pending);
  update_controls();
  // Status bar: at 10 Hz from the timer (numbers that change every frame are unreadable at 60 Hz
  // and each new text lays the status bar out again), every call of tick().
  if (!status) return;
  status_control_->setText(tr("control %1 kHz · overruns %2")
                               .arg(snap.control_rate * 1e-3, 0, 'f', 2)
                               .arg(snap.overruns));
  const auto link_style = [](bool ok) {
    return ok ? QString() : QString("color: %1; font-weight: bold").arg(style::css(style::kFault));
  };
  status_camera_->setText(snap.camera_link_ok ? tr("camera %1 fps · latency %2 ms")
                                                    .arg(snap.camera_rate, 0, 'f', 0)
                                                    .arg(snap.camera_latency * 1e3, 0, 'f', 1)
                                              : tr("camera LINK LOST (no frames)"));
  set_style(status_camera_, link_style(snap.camera_link_ok));
  QStringList drives;
  for (std::uint16_t sw : snap.statusword) drives << drive_state(sw);
  status_drives_->setText(snap.drive_link_ok
                              ? tr("drives %1").arg(drives.join(' '))
                              : tr("drives LINK LOST (no feedback) %1").arg(drives.join(' ')));
  set_style(status_drives_, link_style(snap.drive_link_ok));
  status_drives_->setToolTip(
      tr("CiA 402 state per axis: OE operation enabled, SO switched on, "
         "RTSO ready to switch on, SOD switch-on disabled, QS quick stop"));
  status_pending_->setText(snap.params_pending ? tr("PARAMETERS PENDING")
                                               : tr("parameters in force"));
  set_style(status_pending_,
            snap.params_pending
                ? QString("color: %1; font-weight: bold").arg(style::css(style::kWarn))
                : QString("color: %1").arg(style::css(style::kTextDim)));
  // The frame rate the 3D view really presents (frameSwapped), amber when it cannot keep up.
  const double fps = using_gl() ? view3d_->frames_per_second() : 0.0;
  status_view_->setText(using_gl() ? frame_rate_text(tr("OpenGL 3D"), fps, kTargetFps)
                                   : tr("2D view (no OpenGL)"));
  set_style(
      status_view_,
      QString("color: %1")
          .arg(style::css(using_gl() && fps < 0.9 * kTargetFps ? style::kWarn : style::kTextDim)));
}

}  // namespace dartcatch::ui
