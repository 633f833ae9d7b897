#include "ui/turn_panel.hpp"

#include <QComboBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>

#include "ui/operation_panel.hpp"  // area_name
#include "ui/style.hpp"

namespace dartcatch::ui {
namespace {

QString names(const std::vector<model::TargetArea>& darts) {
  QStringList s;
  for (const model::TargetArea& a : darts) s << area_name(a);
  return s.join(" ");
}

}  // namespace

TurnPanel::TurnPanel(QWidget* parent) : QWidget(parent) {
  auto* g = new QGridLayout(this);
  g->setContentsMargins(8, 8, 8, 8);
  g->setSpacing(6);
  mode_ = new QComboBox(this);
  mode_->setObjectName("turn_mode");
  mode_->addItem(tr("Checkout (501, double out)"));
  mode_->addItem(tr("Same target ×3"));
  mode_->setFocusPolicy(Qt::ClickFocus);  // the window's single-key shortcuts stay in reach
  g->addWidget(mode_, 0, 0, 1, 3);
  g->addWidget(new QLabel(tr("Remaining"), this), 1, 0);
  remaining_ = new QSpinBox(this);
  remaining_->setObjectName("turn_remaining");
  remaining_->setRange(2, model::kGameStart);
  remaining_->setValue(model::kGameStart);
  remaining_->setFocusPolicy(Qt::ClickFocus);
  g->addWidget(remaining_, 1, 1);
  proposal_ = new QLabel(this);
  proposal_->setObjectName("turn_proposal");
  proposal_->setTextFormat(Qt::RichText);
  g->addWidget(proposal_, 1, 2);
  play_ = new QPushButton(tr("Play turn"), this);
  play_->setObjectName("turn_play");
  play_->setToolTip(
      tr("Arm the first dart's target; after each dart the engine stays armed and "
         "the next dart's target is armed"));
  end_ = new QPushButton(tr("End turn"), this);
  end_->setObjectName("turn_end");
  pull_ = new QPushButton(tr("Pull darts"), this);
  pull_->setObjectName("turn_pull");
  pull_->setToolTip(
      tr("The player pulls the darts out of the board now (the simulated player does it by "
         "itself one second after a turn's last dart)"));
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(play_);
  buttons->addWidget(end_);
  buttons->addWidget(pull_);
  g->addLayout(buttons, 2, 0, 1, 3);
  result_ = new QLabel(tr("no turn yet"), this);
  result_->setObjectName("turn_result");
  result_->setTextFormat(Qt::RichText);
  result_->setWordWrap(true);
  g->addWidget(result_, 3, 0, 1, 3);
  g->setColumnStretch(2, 1);
  g->setRowStretch(4, 1);
  connect(mode_, &QComboBox::currentIndexChanged, this, [this] { refresh(); });
  connect(remaining_, &QSpinBox::valueChanged, this, [this] { refresh(); });
  connect(play_, &QPushButton::clicked, this, [this] { start(); });
  connect(end_, &QPushButton::clicked, this, [this] { endTurn(tr("ended by the operator")); });
  connect(pull_, &QPushButton::clicked, this, &TurnPanel::pullClicked);
  refresh();
}

void TurnPanel::setMode(Mode m) { mode_->setCurrentIndex(m == Mode::kCheckout ? 0 : 1); }

TurnPanel::Mode TurnPanel::mode() const {
  return mode_->currentIndex() == 0 ? Mode::kCheckout : Mode::kSameTarget;
}

void TurnPanel::setRemaining(int remaining) { remaining_->setValue(remaining); }
int TurnPanel::remaining() const { return remaining_->value(); }

void TurnPanel::setPickerTarget(std::optional<model::TargetArea> t) {
  if (t == picker_target_) return;
  picker_target_ = t;
  refresh();
}

void TurnPanel::setPlayAllowed(bool allowed) {
  if (allowed == play_allowed_) return;
  play_allowed_ = allowed;
  refresh();
}

std::vector<model::TargetArea> TurnPanel::planned() const {
  if (mode() == Mode::kSameTarget) {
    if (!picker_target_) return {};
    return std::vector<model::TargetArea>(model::kDartsPerTurn, *picker_target_);
  }
  return model::plan_turn(remaining_->value());
}

QString TurnPanel::proposalText() const { return proposal_->text(); }
QString TurnPanel::resultText() const { return result_->text(); }

std::optional<model::TargetArea> TurnPanel::nextTarget() const {
  if (!active()) return std::nullopt;
  if (same_target_) return same_target_;
  const std::vector<model::TargetArea> p = turn_->plan();
  if (p.empty()) return std::nullopt;
  return p.front();
}

void TurnPanel::start() {
  if (active()) return;
  const std::vector<model::TargetArea> p = planned();
  if (p.empty()) return;
  // Same target: the points are counted (501 cannot bust in three darts).
  turn_.emplace(mode() == Mode::kCheckout ? remaining_->value() : model::kGameStart);
  same_target_.reset();
  if (mode() == Mode::kSameTarget) same_target_ = p.front();
  darts_.clear();
  start_index_ = last_index_;
  ended_ = false;
  refresh();
  emit turnStarted();
}

void TurnPanel::endTurn(const QString& why) {
  if (!active()) return;
  ended_ = true;
  darts_ << tr("<b>turn over</b>: %1").arg(why);
  refresh();
  emit turnEnded();
}

void TurnPanel::showSnapshot(const runtime::Snapshot& snap) {
  const runtime::ThrowResult& t = snap.last_throw;
  if (!t.valid || t.index == last_index_) return;
  last_index_ = t.index;
  if (!active()) return;
  const std::optional<model::TargetArea> aimed = nextTarget();
  const model::Turn::State st = turn_->add(t.area);
  const bool hit = aimed && t.area == *aimed;
  darts_ << tr("dart %1: %2 → <b style='color:%3'>%4</b> (%5)%6")
                .arg(turn_->darts_thrown())
                .arg(aimed ? area_name(*aimed) : QString("—"))
                .arg(style::css(hit ? style::kOk : style::kFault))
                .arg(area_name(t.area))
                .arg(model::score(t.area))
                .arg(t.armed ? QString() : tr(" — not armed, uncaught"));
  switch (st) {
    case model::Turn::State::kInProgress:
      refresh();
      return;
    case model::Turn::State::kCheckedOut:
      if (mode() == Mode::kCheckout) remaining_->setValue(model::kGameStart);  // a new game
      endTurn(tr("<span style='color:%1'>CHECKED OUT %2</span> — game shot")
                  .arg(style::css(style::kOk))
                  .arg(turn_->start()));
      return;
    case model::Turn::State::kBust:
      endTurn(tr("<span style='color:%1'>BUST</span> — %2 remaining")
                  .arg(style::css(style::kFault))
                  .arg(turn_->remaining()));
      return;
    case model::Turn::State::kOver:
      if (mode() == Mode::kCheckout) {
        remaining_->setValue(turn_->remaining());
        endTurn(tr("scored %1, %2 remaining").arg(turn_->scored()).arg(turn_->remaining()));
      } else {
        endTurn(tr("scored %1").arg(turn_->scored()));
      }
      return;
  }
}

void TurnPanel::refresh() {
  const std::vector<model::TargetArea> p = planned();
  if (mode() == Mode::kCheckout) {
    const bool finish = model::checkout(remaining_->value()).has_value();
    proposal_->setText(tr("<b>%1</b>%2").arg(names(p), finish ? tr(" (checkout)") : QString()));
  } else {
    proposal_->setText(p.empty() ? tr("choose a target on the picker")
                                 : tr("<b>%1</b>").arg(names(p)));
  }
  remaining_->setEnabled(mode() == Mode::kCheckout && !active());
  mode_->setEnabled(!active());
  play_->setEnabled(play_allowed_ && !active() && !p.empty());
  end_->setEnabled(active());
  QString r;
  if (turn_) {
    r = darts_.join("<br>");
    if (active()) {
      const auto next = nextTarget();
      const QString left =
          mode() == Mode::kCheckout ? tr(", %1 remaining").arg(turn_->remaining()) : QString();
      r += (r.isEmpty() ? "" : "<br>") + tr("turn: %1 scored%2 · next: <b>%3</b>")
                                             .arg(turn_->scored())
                                             .arg(left)
                                             .arg(next ? area_name(*next) : QString("—"));
    }
  } else {
    r = tr("no turn yet");
  }
  result_->setText(r);
}

}  // namespace dartcatch::ui
