#pragma once
// TurnPanel (issue 19 item 4): a turn of three darts in the operation column. Two modes: a
// checkout of 501 with double out — the operator enters the remaining score, the planner
// (model/checkout.hpp) proposes the turn (170 → T20 T20 BULL), and after each dart the rest of the
// turn is planned again from what the dart really hit — or the same target for all three darts
// (the picker's). "Play turn" starts it: the window arms the first dart's target with the
// engine's stay-armed on (Engine::set_stay_armed), and after each throw the panel names the next
// dart's target, which the window arms while the engine re-arms at home. The panel shows each
// dart, the turn's score and its end: checked out, bust, or three darts thrown.
//
// The darts stay in the board during the turn (the window sets the simulated player's darts per
// turn to three while it lasts, Engine::set_darts_per_turn, and back to one after it); Pull
// darts has the player pull them at once.
//
// The panel holds the turn's bookkeeping only; it never talks to the engine: the window reads
// nextTarget() and active() each frame and sends the commands.

#include <QString>
#include <QWidget>
#include <optional>

#include "model/checkout.hpp"
#include "runtime/engine_api.hpp"

class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace dartcatch::ui {

class TurnPanel : public QWidget {
  Q_OBJECT

 public:
  enum class Mode : std::uint8_t { kCheckout, kSameTarget };

  explicit TurnPanel(QWidget* parent = nullptr);

  void setMode(Mode m);
  [[nodiscard]] Mode mode() const;
  /// The remaining score of the 501 game (checkout mode).
  void setRemaining(int remaining);
  [[nodiscard]] int remaining() const;
  /// The picker's target (same-target mode; none: Play is disabled there).
  void setPickerTarget(std::optional<model::TargetArea> t);
  /// Play is offered only when the engine could arm (ready or armed, not in a turn).
  void setPlayAllowed(bool allowed);

  /// The proposal shown for the next turn ("T20 T20 BULL"), empty when none.
  [[nodiscard]] QString proposalText() const;
  [[nodiscard]] QString resultText() const;
  [[nodiscard]] bool active() const { return turn_.has_value() && !ended_; }
  /// The target of the turn's next dart (while active).
  [[nodiscard]] std::optional<model::TargetArea> nextTarget() const;
  [[nodiscard]] QPushButton* playButton() const { return play_; }
  [[nodiscard]] QPushButton* endButton() const { return end_; }
  [[nodiscard]] QPushButton* pullButton() const { return pull_; }

  /// A throw result of the snapshot, taken once per index: the turn's next dart if one is active.
  void showSnapshot(const runtime::Snapshot& snap);
  /// Ends an active turn (End turn, the operator's disarm, a fault): `why` is shown.
  void endTurn(const QString& why);

 signals:
  /// Play turn clicked: the turn has begun (nextTarget() is its first dart).
  void turnStarted();
  /// The turn is over (checked out, bust, three darts) or the operator ended it.
  void turnEnded();
  /// Pull darts clicked: the player pulls the darts out of the board (Engine::pull_darts).
  void pullClicked();

 private:
  void start();
  void refresh();
  [[nodiscard]] std::vector<model::TargetArea> planned() const;

  QComboBox* mode_ = nullptr;
  QSpinBox* remaining_ = nullptr;
  QLabel* proposal_ = nullptr;
  QLabel* result_ = nullptr;
  QPushButton* play_ = nullptr;
  QPushButton* end_ = nullptr;
  QPushButton* pull_ = nullptr;
  std::optional<model::TargetArea> picker_target_;
  std::optional<model::Turn> turn_;
  std::optional<model::TargetArea> same_target_;  ///< same-target mode: the turn's target
  QStringList darts_;                             ///< one line per dart thrown in the turn
  int last_index_ = -1;                           ///< the last throw index seen
  int start_index_ = 0;                           ///< throws before the turn began
  bool ended_ = false;
  bool play_allowed_ = false;
};

}  // namespace dartcatch::ui
