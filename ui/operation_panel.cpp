#include "ui/operation_panel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QGroupBox>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QVBoxLayout>
#include <cmath>

#include "ui/style.hpp"
#include "ui/target_picker.hpp"

namespace dartcatch::ui {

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

OperationPanel::OperationPanel(const model::BoardParams& board, QWidget* parent) : QWidget(parent) {
  auto* v = new QVBoxLayout(this);
  v->setContentsMargins(8, 8, 8, 8);
  v->setSpacing(8);
  // State (always visible) and fault reason.
  state_ = new QLabel(this);
  state_->setObjectName("state");
  state_->setAlignment(Qt::AlignCenter);
  state_->setMinimumHeight(40);
  v->addWidget(state_);
  reason_ = new QLabel(this);
  reason_->setObjectName("reason");
  reason_->setWordWrap(true);
  // Two lines reserved: a fault reason that wraps is never cut to its first line (the scroll
  // area does not always re-lay the panel out when the text grows).
  reason_->setMinimumHeight(2 * reason_->fontMetrics().lineSpacing() + 4);
  reason_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  reason_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  v->addWidget(reason_);
  v->addWidget(build_commands());
  v->addWidget(build_target(board));
  v->addWidget(build_simulated_player());
  v->addWidget(build_last_throw());
  v->addWidget(build_event_log(), 1);
}

QWidget* OperationPanel::build_commands() {
  auto* cmd = new QGroupBox(tr("Commands"), this);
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
  connect(enable_, &QPushButton::clicked, this, &OperationPanel::enableClicked);
  connect(disable_, &QPushButton::clicked, this, &OperationPanel::disableClicked);
  connect(arm_, &QPushButton::clicked, this, &OperationPanel::armClicked);
  connect(disarm_, &QPushButton::clicked, this, &OperationPanel::disarmClicked);
  connect(reset_, &QPushButton::clicked, this, &OperationPanel::resetClicked);
  connect(stop_, &QPushButton::clicked, this, &OperationPanel::stopClicked);
  for (QPushButton* b : {enable_, disable_, arm_, disarm_, reset_, stop_}) {
    b->setFocusPolicy(Qt::NoFocus);  // Space stays the arm key
  }
  return cmd;
}

QWidget* OperationPanel::build_target(const model::BoardParams& board) {
  auto* tgt = new QGroupBox(tr("Target"), this);
  auto* tl = new QVBoxLayout(tgt);
  picker_ = new TargetPicker(board, tgt);
  picker_->setMaximumHeight(290);  // the whole column fits a 1600×980 window without scrolling
  tl->addWidget(picker_);
  target_ = new QLabel(tgt);
  target_->setObjectName("target");
  target_->setWordWrap(true);  // "… — no point clear of the darts in the board" fits the column
  target_->setStyleSheet(QString("color: %1").arg(style::css(style::kTextDim)));
  tl->addWidget(target_);
  return tgt;
}

QWidget* OperationPanel::build_simulated_player() {
  auto* sim = new QGroupBox(tr("Simulated player"), this);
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
  sl->addWidget(throw_, 0, 0, 1, 3);
  sl->addWidget(auto_throw_, 1, 0, 1, 2);
  sl->addWidget(auto_period_, 1, 2);
  sl->addWidget(new QLabel(tr("thrower profile"), sim), 2, 0, 1, 2);
  sl->addWidget(profile_, 2, 2);
  connect(throw_, &QPushButton::clicked, this, &OperationPanel::throwClicked);
  connect(auto_throw_, &QCheckBox::toggled, this,
          [this](bool on) { emit autoThrowChanged(on, auto_period_->value()); });
  connect(auto_period_, &QDoubleSpinBox::editingFinished, this, [this] {
    if (auto_throw_->isChecked()) emit autoThrowChanged(true, auto_period_->value());
  });
  connect(profile_, &QComboBox::currentTextChanged, this, &OperationPanel::profileChosen);
  return sim;
}

QWidget* OperationPanel::build_last_throw() {
  auto* res = new QGroupBox(tr("Last throw"), this);
  auto* rl = new QVBoxLayout(res);
  last_throw_ = new QLabel(tr("no throw yet"), res);
  last_throw_->setObjectName("last_throw");
  last_throw_->setTextFormat(Qt::RichText);
  last_throw_->setWordWrap(true);
  session_ = new QLabel(res);
  session_->setObjectName("session");
  rl->addWidget(last_throw_);
  rl->addWidget(session_);
  return res;
}

QWidget* OperationPanel::build_event_log() {
  auto* lg = new QGroupBox(tr("Events"), this);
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
  return lg;
}

void OperationPanel::showSnapshot(const runtime::Snapshot& snap) {
  state_->setText(state_name(snap.state));
  style::set_style_sheet(
      state_, QString("background: %1; color: #111418; font-size: 15pt; font-weight: bold;"
                      " border-radius: 4px; padding: 4px;")
                  .arg(style::css(state_color(snap.state))));
  const QString reason = QString::fromUtf8(snap.reason.data());
  if (snap.state == CatchState::kFault || !reason.isEmpty()) {
    reason_->setText(tr("<b>%1</b>%2")
                         .arg(QString(runtime::to_string(snap.fault)).toHtmlEscaped(),
                              reason.isEmpty() ? QString() : ": " + reason.toHtmlEscaped()));
    style::set_style_sheet(reason_, QString("color: %1").arg(style::css(style::kFault)));
  } else {
    reason_->setText(tr("no fault"));
    style::set_style_sheet(reason_, QString("color: %1").arg(style::css(style::kTextDim)));
  }
  if (!snap.target_set) {
    target_->setText(tr("engine target: none — click an area, then Arm"));
    style::set_style_sheet(target_, QString("color: %1").arg(style::css(style::kTextDim)));
    return;
  }
  // Darts in the board may leave the area no point a dart could reach clear of them.
  const QString blocked =
      snap.target_blocked ? tr(" — no point clear of the darts in the board") : QString();
  target_->setText(tr("engine target: %1 (%2 pts)%3")
                       .arg(area_name(snap.target))
                       .arg(model::score(snap.target))
                       .arg(blocked));
  style::set_style_sheet(
      target_,
      QString("color: %1").arg(style::css(snap.target_blocked ? style::kWarn : style::kTextDim)));
  if (snap.state != CatchState::kReady && snap.state != CatchState::kDisabled) {
    picker_->setTarget(snap.target);
  }
}

void OperationPanel::showConnecting(const QString& what) {
  state_->setText(tr("CONNECTING"));
  reason_->setText(tr("connecting to the %1…").arg(what));
}

bool OperationPanel::showLastThrow(const runtime::ThrowResult& t) {
  if (!t.valid || t.index == last_throw_index_) return false;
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
  if (t.seen_minus_predicted.allFinite()) {  // the cameras saw the stuck dart (Seen impact)
    details << tr("seen − predicted (%1, %2) mm")
                   .arg(t.seen_minus_predicted.x() * 1e3, 0, 'f', 2)
                   .arg(t.seen_minus_predicted.y() * 1e3, 0, 'f', 2);
  }
  if (!t.armed) {  // the player threw while the board was not armed: nobody tried to catch it
    last_throw_->setText(tr("<span style='font-size:13pt'><b>#%1</b> &nbsp; <b style='color:%2'>"
                            "NOT ARMED</b> — uncaught, it hit %3</span><br>arm (Space) before "
                            "the next throw")
                             .arg(t.index)
                             .arg(style::css(style::kWarn))
                             .arg(area_name(t.area)));
    return true;
  }
  last_throw_->setText(tr("<span style='font-size:13pt'><b>#%1</b> &nbsp; target <b>%2</b> &nbsp; "
                          "hit <b style='color:%3'>%4 %5</b></span>%6<br>%7")
                           .arg(t.index)
                           .arg(area_name(t.target))
                           .arg(style::css(hit ? style::kOk : style::kFault))
                           .arg(area_name(t.area))
                           .arg(hit ? "✔" : "✘")
                           .arg(t.truth ? QString() : tr(" &nbsp;(estimated)"))
                           .arg(details.join(" · ")));
  return true;
}

void OperationPanel::resetLastThrow() {
  last_throw_index_ = -1;
  last_throw_->setText(tr("no throw yet"));
}

void OperationPanel::showSession(int hits, int throws) {
  session_->setText(tr("session: %1 / %2 hits").arg(hits).arg(throws));
}

void OperationPanel::setCommandStates(const CommandStates& c) {
  enable_->setEnabled(c.enable);
  disable_->setEnabled(c.disable);
  arm_->setEnabled(c.arm);
  disarm_->setEnabled(c.disarm);
  reset_->setEnabled(c.reset_fault);
  stop_->setEnabled(c.emergency_stop);
  throw_->setEnabled(c.throw_now);
}

void OperationPanel::setProfiles(const std::vector<std::string>& profiles) {
  const QSignalBlocker block(profile_);  // refilling is not the operator choosing a profile
  profile_->clear();
  for (const std::string& p : profiles) profile_->addItem(QString::fromStdString(p));
}

void OperationPanel::showAutoThrow(bool on) {
  const QSignalBlocker block(auto_throw_);
  auto_throw_->setChecked(on);
}

bool OperationPanel::autoThrow() const { return auto_throw_->isChecked(); }

void OperationPanel::setSimulated(bool simulated) {
  sim_group_->setEnabled(simulated);
  sim_group_->setToolTip(simulated ? QString() : tr("no simulated player on a real robot"));
}

void OperationPanel::log(const QString& stamp, const QString& text, const QColor& color) {
  log_->appendHtml(
      QString("<span style='color:%1'>%2</span>&nbsp;&nbsp;<span style='color:%3'>%4</span>")
          .arg(style::css(style::kTextDim), stamp, style::css(color), text.toHtmlEscaped()));
}

QString OperationPanel::stateText() const { return state_->text(); }
QString OperationPanel::reasonText() const { return reason_->text(); }
QString OperationPanel::lastThrowText() const { return last_throw_->text(); }
QString OperationPanel::logText() const { return log_->toPlainText(); }

}  // namespace dartcatch::ui
