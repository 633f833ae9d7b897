#include "ui/replay_window.hpp"

#include <QAction>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QEventLoop>
#include <QFileDialog>
#include <QFileInfo>
#include <QFontMetrics>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenuBar>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QShortcut>
#include <QSplitter>
#include <QStackedWidget>
#include <QStatusBar>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <cmath>

#include "ui/board_view_2d.hpp"
#include "ui/board_view_3d.hpp"
#include "ui/board_views.hpp"
#include "ui/dialogs.hpp"
#include "ui/replay_browser.hpp"
#include "ui/replay_plots.hpp"
#include "ui/replay_timeline.hpp"
#include "ui/scene.hpp"
#include "ui/style.hpp"

namespace dartcatch::ui {
namespace {

QString ms_text(double seconds) {
  return std::isfinite(seconds) ? QString("%1 ms").arg(seconds * 1e3, 0, 'f', 0) : QString("—");
}

}  // namespace

ReplayWindow::ReplayWindow(const config::Config& config, const ReplayWindowOptions& options,
                           QWidget* parent)
    : QMainWindow(parent), config_(config), board_(config.board) {
  setObjectName("replay_window");
  setWindowTitle(tr("Dartcatch — replay and inspection"));
  // 1680 × 1000, or what the screen has room for (it must fit a 1600 × 1000 screen: issue 19).
  const QSize room = screen() != nullptr ? screen()->availableGeometry().size() : QSize(1680, 1000);
  resize(QSize(1680, 1000).boundedTo(room));

  // Centre: title bar, view | plots splitter, transport.
  auto* centre = new QWidget(this);
  auto* cl = new QVBoxLayout(centre);
  cl->setContentsMargins(0, 0, 0, 0);
  cl->setSpacing(0);
  auto* head = new QWidget(centre);
  head->setStyleSheet(QString("background: %1").arg(style::css(style::kPanel)));
  auto* hl = new QHBoxLayout(head);
  hl->setContentsMargins(10, 4, 8, 4);
  title_ = new QLabel(tr("no throw open — double-click one in the list"), head);
  title_->setObjectName("replay_title");
  title_->setTextFormat(Qt::RichText);
  // The title may be long (file, target, area, profile): it is cut rather than widen the window
  // past a 1600-pixel screen; the whole text is in the tooltip.
  title_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  hl->addWidget(title_, 1);
  state_ = new QLabel(head);
  state_->setObjectName("replay_state");
  hl->addWidget(state_);

  views_ = new BoardViewStack(config_.robot, config_.board, options.force_2d, centre);
  views_->addPresets(hl, this);

  plots_ = new ReplayPlots(centre);
  auto* split = new QSplitter(Qt::Vertical, centre);
  split->addWidget(views_);
  split->addWidget(plots_);
  split->setChildrenCollapsible(false);
  plots_->setMinimumHeight(280);
  split->setSizes({560, 400});
  cl->addWidget(head);
  cl->addWidget(split, 1);
  build_transport(centre, cl);
  setCentralWidget(centre);

  // Left: the browser.
  browser_ = new ThrowBrowser(this);
  auto* bdock = new QDockWidget(tr("Throws"), this);
  bdock->setObjectName("replay_throws");
  bdock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  bdock->setWidget(browser_);
  browser_->setMinimumWidth(480);  // the window fits a 1600-pixel screen (issue 19)
  addDockWidget(Qt::LeftDockWidgetArea, bdock);
  connect(browser_, &ThrowBrowser::throwActivated, this,
          [this](const QString& p) { openThrow(p); });

  // Right: the throw, re-run, export.
  auto* idock = new QDockWidget(tr("Inspect"), this);
  idock->setObjectName("replay_inspect");
  idock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  auto* scroll = new QScrollArea(idock);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setWidget(build_inspector());
  scroll->setMinimumWidth(320);
  idock->setWidget(scroll);
  addDockWidget(Qt::RightDockWidgetArea, idock);

  build_menus();
  connect(plots_, &ReplayPlots::seekRequested, this, &ReplayWindow::seek);
  connect(plots_, &ReplayPlots::cursorsChanged, this,
          [this] { timeline_->setCursors(plots_->cursor(0), plots_->cursor(1)); });
  connect(timeline_, &ReplayTimeline::seekRequested, this, &ReplayWindow::seek);

  timer_ = new QTimer(this);
  timer_->setTimerType(Qt::PreciseTimer);
  timer_->setInterval(16);
  connect(timer_, &QTimer::timeout, this, &ReplayWindow::tick);
  timer_->start();
  wall_.start();
  show_time();
}

ReplayWindow::~ReplayWindow() {
  timer_->stop();
  if (worker_.joinable()) worker_.join();  // its queued report is dropped with this object
}

void ReplayWindow::build_transport(QWidget* parent, QVBoxLayout* layout) {
  auto* bar = new QWidget(parent);
  bar->setStyleSheet(QString("background: %1").arg(style::css(style::kPanel)));
  auto* v = new QVBoxLayout(bar);
  v->setContentsMargins(8, 2, 8, 4);
  v->setSpacing(0);
  timeline_ = new ReplayTimeline(bar);
  v->addWidget(timeline_);
  auto* h = new QHBoxLayout;
  h->setSpacing(4);
  v->addLayout(h);
  auto tool = [&](const QString& text, const QString& tip, auto slot) {
    auto* b = new QToolButton(bar);
    b->setText(text);
    b->setToolTip(tip);
    b->setFocusPolicy(Qt::NoFocus);
    b->setMinimumSize(34, 28);
    connect(b, &QToolButton::clicked, this, slot);
    h->addWidget(b);
    return b;
  };
  tool("|◀", tr("Start (Home)"), [this] { seek(clock_.begin()); });
  tool("◆◀", tr("Previous event ([)"), [this] { jumpEvent(-1); });
  tool("◁", tr("Previous camera frame (←)"), [this] { stepFrame(-1); });
  play_ = tool("▶", tr("Play / pause (Space)"), [this] { togglePlay(); });
  play_->setObjectName("replay_play");
  play_->setMinimumWidth(48);
  tool("▷", tr("Next camera frame (→)"), [this] { stepFrame(1); });
  tool("▶◆", tr("Next event (])"), [this] { jumpEvent(1); });
  tool("▶|", tr("End (End)"), [this] { seek(clock_.end()); });
  speed_ = new QDoubleSpinBox(bar);
  speed_->setObjectName("replay_speed");
  speed_->setRange(PlaybackClock::kMinSpeed, PlaybackClock::kMaxSpeed);
  speed_->setDecimals(2);
  speed_->setStepType(QAbstractSpinBox::AdaptiveDecimalStepType);
  speed_->setValue(1.0);
  speed_->setSuffix(" ×");
  speed_->setToolTip(tr("Playback speed 0.05× … 4× (+ / −: ×2 / ÷2)"));
  speed_->setFocusPolicy(Qt::ClickFocus);
  connect(speed_, &QDoubleSpinBox::valueChanged, this, [this](double x) { clock_.setSpeed(x); });
  h->addSpacing(10);
  h->addWidget(new QLabel(tr("speed"), bar));
  h->addWidget(speed_);
  for (const double preset : {0.05, 0.25, 1.0, 4.0}) {
    auto* b = tool(QString("%1×").arg(preset), tr("Play at %1×").arg(preset),
                   [this, preset] { setSpeed(preset); });
    b->setMinimumWidth(40);
  }
  time_label_ = new QLabel(bar);
  time_label_->setObjectName("replay_time");
  QFont mono("DejaVu Sans Mono");
  mono.setPointSizeF(9.5);
  time_label_->setFont(mono);
  time_label_->setMinimumWidth(QFontMetrics(mono).horizontalAdvance("t = 12.3456 s   (+1234"));
  time_label_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  h->addSpacing(10);
  h->addWidget(time_label_);
  h->addStretch(1);
  layout->addWidget(bar);
}

QWidget* ReplayWindow::build_inspector() {
  auto* panel = new QWidget;
  auto* v = new QVBoxLayout(panel);
  v->setContentsMargins(8, 8, 8, 8);
  v->setSpacing(8);

  auto* tg = new QGroupBox(tr("Throw"), panel);
  auto* tl = new QVBoxLayout(tg);
  info_ = new QLabel(tr("no throw open"), tg);
  info_->setObjectName("replay_info");
  info_->setTextFormat(Qt::RichText);
  info_->setWordWrap(true);
  info_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  tl->addWidget(info_);
  v->addWidget(tg);

  auto* rg = new QGroupBox(tr("Re-run"), panel);
  auto* rl = new QVBoxLayout(rg);
  auto* rtext = new QLabel(tr("Replays the logged camera frames through tracking and rotation "
                              "planning with the log's configuration plus the tuning panel's "
                              "current values, then re-simulates the board (control stage and "
                              "simulated plant); overlays the new set-point, prediction and "
                              "board pose (dashed, teal; a ghost board in the view) on the "
                              "recorded ones."),
                           rg);
  rtext->setWordWrap(true);
  rtext->setStyleSheet(QString("color: %1").arg(style::css(style::kTextDim)));
  rl->addWidget(rtext);
  rerun_button_ = new QPushButton(tr("Re-run with tuning   [Ctrl+R]"), rg);
  rerun_button_->setObjectName("replay_rerun");
  rerun_button_->setEnabled(false);
  rerun_button_->setMinimumHeight(28);
  connect(rerun_button_, &QPushButton::clicked, this, [this] { rerun(); });
  rl->addWidget(rerun_button_);
  rerun_label_ = new QLabel(rg);
  rerun_label_->setObjectName("replay_rerun_summary");
  rerun_label_->setTextFormat(Qt::RichText);
  rerun_label_->setWordWrap(true);
  rerun_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  rl->addWidget(rerun_label_);
  v->addWidget(rg);

  auto* eg = new QGroupBox(tr("Export"), panel);
  auto* el = new QVBoxLayout(eg);
  auto add = [&](const QString& text, auto slot) {
    auto* b = new QPushButton(text, eg);
    b->setFocusPolicy(Qt::NoFocus);
    connect(b, &QPushButton::clicked, this, slot);
    el->addWidget(b);
  };
  auto ask = [this](const QString& title, const QString& suffix, const QString& filter) {
    const QString stem =
        replay_ ? QFileInfo(QString::fromStdString(replay_->log.path.string())).completeBaseName()
                : QString("replay");
    return save_file_name(this, title, stem + suffix, filter);
  };
  add(tr("Shown signals as CSV…   [Ctrl+E]"), [this, ask] {
    const QString p = ask(tr("Export shown signals"), "_signals.csv", tr("CSV (*.csv)"));
    if (!p.isEmpty()) exportCsv(p);
  });
  add(tr("Plot as PNG…"), [this, ask] {
    const QString p = ask(tr("Save plot"), "_plot.png", tr("PNG (*.png)"));
    if (!p.isEmpty()) savePlotPng(p);
  });
  add(tr("View as PNG…"), [this, ask] {
    const QString p = ask(tr("Save view"), "_view.png", tr("PNG (*.png)"));
    if (!p.isEmpty()) saveViewPng(p);
  });
  v->addWidget(eg);
  v->addStretch(1);
  return panel;
}

void ReplayWindow::build_menus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("Open log folder…"), this, &ReplayWindow::openFolderDialog);
  open->setShortcut(QKeySequence::Open);
  file->addAction(tr("Open throw file…"), this, [this] {
    const QString p = open_file_name(this, tr("Open throw log"), folder(),
                                     tr("Throw logs (throw_*.h5);;All files (*)"));
    if (!p.isEmpty()) openThrow(p);
  });
  file->addSeparator();
  QAction* csv = file->addAction(tr("Export shown signals as CSV…"), this, [this] {
    const QString p = save_file_name(this, tr("Export shown signals"), {}, tr("CSV (*.csv)"));
    if (!p.isEmpty()) exportCsv(p);
  });
  csv->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
  file->addAction(tr("Save plot as PNG…"), this, [this] {
    const QString p = save_file_name(this, tr("Save plot"), {}, tr("PNG (*.png)"));
    if (!p.isEmpty()) savePlotPng(p);
  });
  file->addAction(tr("Save view as PNG…"), this, [this] {
    const QString p = save_file_name(this, tr("Save view"), {}, tr("PNG (*.png)"));
    if (!p.isEmpty()) saveViewPng(p);
  });
  file->addSeparator();
  QAction* close_action = file->addAction(tr("Close"), this, &QWidget::close);
  close_action->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_W));

  QMenu* play = menuBar()->addMenu(tr("&Playback"));
  auto act = [&](const QString& text, const QKeySequence& key, auto slot) {
    QAction* a = play->addAction(text, this, slot);
    a->setShortcut(key);
    a->setShortcutContext(Qt::WindowShortcut);
    return a;
  };
  act(tr("Play / pause"), QKeySequence(Qt::Key_Space), [this] { togglePlay(); });
  act(tr("Previous frame"), QKeySequence(Qt::Key_Left), [this] { stepFrame(-1); });
  act(tr("Next frame"), QKeySequence(Qt::Key_Right), [this] { stepFrame(1); });
  act(tr("Previous event"), QKeySequence(Qt::Key_BracketLeft), [this] { jumpEvent(-1); });
  act(tr("Next event"), QKeySequence(Qt::Key_BracketRight), [this] { jumpEvent(1); });
  act(tr("Start"), QKeySequence(Qt::Key_Home), [this] { seek(clock_.begin()); });
  act(tr("End"), QKeySequence(Qt::Key_End), [this] { seek(clock_.end()); });
  act(tr("Faster (×2)"), QKeySequence(Qt::Key_Plus), [this] { setSpeed(clock_.speed() * 2); });
  act(tr("Slower (÷2)"), QKeySequence(Qt::Key_Minus), [this] { setSpeed(clock_.speed() / 2); });
  play->addSeparator();
  act(tr("Cursor A here"), QKeySequence(Qt::Key_A),
      [this] { plots_->setCursor(0, clock_.time()); });
  act(tr("Cursor B here"), QKeySequence(Qt::Key_B),
      [this] { plots_->setCursor(1, clock_.time()); });
  QMenu* rr = menuBar()->addMenu(tr("&Re-run"));
  QAction* r =
      rr->addAction(tr("Re-run with the tuning panel's parameters"), this, [this] { rerun(); });
  r->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
}

void ReplayWindow::message(const QString& text, bool error) {
  if (error) error_ = text;
  statusBar()->showMessage(text, error ? 0 : 6000);
  statusBar()->setStyleSheet(error ? QString("color: %1").arg(style::css(style::kFault))
                                   : QString());
}

void ReplayWindow::setFolder(const QString& folder) {
  browser_->setFolder(folder);
  if (!folder.isEmpty() && !QFileInfo(folder).isDir()) {
    message(tr("log folder %1 does not exist (yet): it is watched").arg(folder), false);
  }
}

QString ReplayWindow::folder() const { return browser_->folder(); }

void ReplayWindow::openFolderDialog() {
  const QString d = existing_directory(this, tr("Open log folder"), folder());
  if (!d.isEmpty()) setFolder(d);
}

bool ReplayWindow::openThrow(const QString& path) {
  std::shared_ptr<const ReplayLog> r;
  try {
    r = std::make_shared<const ReplayLog>(open_replay_log(path.toStdString()));
  } catch (const std::exception& e) {
    message(tr("cannot open: %1").arg(QString::fromUtf8(e.what())), true);
    return false;
  }
  error_.clear();
  replay_ = std::move(r);
  rerun_.reset();  // a re-run still running is of the previous throw: rerun_done drops it
  motion_.reset();
  rerun_label_->clear();
  rerun_button_->setEnabled(!rerunRunning());
  clock_.pause();
  clock_.setRange(replay_->begin, replay_->end);
  clock_.seek(replay_->begin);
  const ThrowEntry e = summarize_throw(replay_->log);
  const io::ThrowLog& log = replay_->log;
  const QString result = !e.has_outcome ? tr("no outcome")
                         : !e.thrown    ? tr("no throw")
                                        : QString("<b style='color:%1'>%2 %3</b>")
                                           .arg(style::css(e.hit ? style::kOk : style::kFault),
                                                e.area, e.hit ? "✔" : "✘");
  title_->setText(tr("<b>#%1</b> &nbsp; %2 &nbsp; target <b>%3</b> &nbsp; hit %4 &nbsp; "
                     "<span style='color:%5'>%6</span>")
                      .arg(e.index)
                      .arg(e.wall_time.toString("yyyy-MM-dd HH:mm:ss"), e.target, result,
                           style::css(style::kTextDim), e.file));
  title_->setToolTip(title_->text());
  info_->setText(
      tr("target <b>%1</b>, hit %2<br>miss distance <b>%3</b><br>profile %4, seed %5%6<br>"
         "<br><u>after the %7</u><br>throw detected: %8<br>first valid prediction: %9<br>"
         "board settled: %10<br>impact: %11<br><br>%12 cycles, %13 frames, %14 events<br>"
         "dropped: %15 cycles, %16 frames<br>software %17")
          .arg(e.target, result,
               std::isfinite(e.miss_distance)
                   ? QString("%1 mm").arg(e.miss_distance * 1e3, 0, 'f', 1)
                   : QString("—"),
               e.profile.isEmpty() ? QString("—") : e.profile)
          .arg(log.header.seed)
          .arg(log.header.simulated ? tr(" (simulated)") : QString())
          .arg(e.from_release ? tr("release") : tr("throw start"), ms_text(e.detection),
               ms_text(e.first_prediction), ms_text(e.settled), ms_text(e.impact))
          .arg(e.cycles)
          .arg(e.frames)
          .arg(log.events.size())
          .arg(log.cycles_dropped)
          .arg(log.frames_dropped)
          .arg(QString::fromStdString(log.software_version).toHtmlEscaped()));
  if (!replay_->config_note.empty()) {  // an older log: keys it predates take the defaults
    info_->setText(info_->text() + "<br><br><span style='color:" + style::css(style::kWarn) + "'>" +
                   QString::fromStdString(replay_->config_note).toHtmlEscaped() + "</span>");
    message(QString::fromStdString(replay_->config_note), false);
  }
  std::vector<TimelineMarker> markers;
  for (const io::EventSample& ev : replay_->events) {
    if (!is_marker_event(ev.kind)) continue;
    markers.push_back({ev.time, event_color(ev.kind), event_label(ev.kind)});
  }
  timeline_->setRange(replay_->begin, replay_->end);
  timeline_->setMarkers(markers);
  plots_->setMarkers(markers);
  plots_->setCursor(0, std::nullopt);
  plots_->setCursor(1, std::nullopt);
  set_charts();
  browser_->select(e.file);
  message(tr("opened %1").arg(e.file), false);
  show_time();
  return true;
}

void ReplayWindow::set_charts() {
  if (!replay_) return;
  fill_replay_store(store_, *replay_, rerun_.get(), motion_.get());
  plots_->setCharts(&store_, replay_charts(rerun_ != nullptr, motion_ != nullptr), replay_->begin,
                    replay_->end);
}

void ReplayWindow::advance(double wall_seconds) {
  if (!replay_ || !clock_.playing()) return;
  clock_.advance(wall_seconds);
  show_time();
}

void ReplayWindow::seek(double t) {
  clock_.seek(t);
  show_time();
}

void ReplayWindow::play() {
  if (!replay_) return;
  clock_.play();
  wall_.restart();
  show_time();
}

void ReplayWindow::pause() {
  clock_.pause();
  show_time();
}

void ReplayWindow::togglePlay() { clock_.playing() ? pause() : play(); }

void ReplayWindow::setSpeed(double speed) {
  clock_.setSpeed(speed);
  const QSignalBlocker block(speed_);
  speed_->setValue(clock_.speed());
}

void ReplayWindow::stepFrame(int direction) {
  if (!replay_ || replay_->frame_times.empty()) return;
  pause();
  const std::vector<double>& ft = replay_->frame_times;
  const double t = clock_.time();
  if (direction > 0) {
    const auto it = std::upper_bound(ft.begin(), ft.end(), t);
    if (it != ft.end()) seek(*it);
  } else {
    const auto it = std::lower_bound(ft.begin(), ft.end(), t);
    if (it != ft.begin()) seek(*(it - 1));
  }
}

void ReplayWindow::jumpEvent(int direction) {
  if (!replay_) return;
  const double t = clock_.time();
  const std::vector<TimelineMarker>& m = timeline_->markers();
  if (direction > 0) {
    for (const TimelineMarker& k : m) {
      if (k.time > t + 1e-9) return seek(k.time);
    }
  } else {
    for (auto it = m.rbegin(); it != m.rend(); ++it) {
      if (it->time < t - 1e-9) return seek(it->time);
    }
  }
}

void ReplayWindow::tick() {
  const double wall = double(wall_.nsecsElapsed()) * 1e-9;
  wall_.restart();
  if (clock_.playing()) advance(wall);
}

void ReplayWindow::show_time() {
  play_->setText(clock_.playing() ? "❚❚" : "▶");
  if (!replay_) {
    time_label_->setText(tr("—"));
    return;
  }
  const double t = clock_.time();
  shown_cycle_ = index_at(replay_->cycle_times, t);
  shown_frame_ = index_at(replay_->frame_times, t);
  if (shown_frame_ >= 0 && replay_->frame_times[std::size_t(shown_frame_)] > t) shown_frame_ = -1;
  snap_ = snapshot_at(*replay_, t, board_);
  SceneFrame scene = make_scene(snap_, config_.robot, config_.board, config_.dart);
  if (rerun_ && shown_frame_ >= 0 && std::size_t(shown_frame_) < rerun_->frames.size()) {
    const replay::ReplayFrameRun& rr = rerun_->frames[std::size_t(shown_frame_)].replayed;
    scene.rerun_impact_valid = rr.impact_valid;
    scene.rerun_impact = Vec3(rr.impact.x(), rr.impact.y(), config_.board.surface_z);
  }
  if (motion_) {
    if (const std::optional<Pose> g = rerun_pose_at(*motion_, t)) {
      scene.rerun_board_valid = true;
      scene.rerun_board = *g;
    }
  }
  views_->setScene(scene);
  timeline_->setTime(t);
  plots_->setTime(t);
  time_label_->setText(QString("t = %1 s   (+%2 of %3 ms)")
                           .arg(t, 0, 'f', 4)
                           .arg((t - replay_->begin) * 1e3, 0, 'f', 0)
                           .arg((replay_->end - replay_->begin) * 1e3, 0, 'f', 0));
  state_->setText(
      QString("<span style='color:%1'>%2</span>")
          .arg(style::css(style::kTextDim), QString(runtime::to_string(snap_.state)).toUpper()));
}

long ReplayWindow::exportCsv(const QString& path) {
  const std::vector<ReplaySeries> s = plots_->shownSeries();
  if (s.empty()) {
    message(tr("nothing to export: open a throw first"), true);
    return -1;
  }
  const auto [t0, t1] = plots_->shownRange();
  try {
    const std::size_t rows = write_series_csv(path.toStdString(), s, t0, t1);
    message(tr("%1 rows of %2 signals written to %3").arg(rows).arg(s.size()).arg(path), false);
    return long(rows);
  } catch (const std::exception& e) {
    message(QString::fromUtf8(e.what()), true);
    return -1;
  }
}

bool ReplayWindow::savePlotPng(const QString& path) {
  QWidget* w = plots_->shownChartWidget();
  const bool ok = w != nullptr && w->grab().save(path);
  message(ok ? tr("plot saved to %1").arg(path) : tr("cannot save %1").arg(path), !ok);
  return ok;
}

QImage ReplayWindow::grabView() { return views_->grabView(); }
bool ReplayWindow::using_gl() const { return views_->usingGl(); }

bool ReplayWindow::saveViewPng(const QString& path) {
  const bool ok = grabView().save(path);
  message(ok ? tr("view saved to %1").arg(path) : tr("cannot save %1").arg(path), !ok);
  return ok;
}

}  // namespace dartcatch::ui
