#pragma once
// OperationPanel: the operator column of the main window (issue 8 "Main window"): the state badge
// and fault reason (always visible), Enable/Disable/Reset, Arm/Disarm and the emergency stop, the
// target picker, the simulated player (Throw, auto-throw, profile), the last throw and the
// session, the event log. It presents what it is given and emits what the operator clicked; the
// window sends the commands through its OperatorPresenter (which also says which are enabled).

#include <QColor>
#include <QString>
#include <QWidget>
#include <string>
#include <vector>

#include "model/dartboard.hpp"
#include "runtime/engine_api.hpp"
#include "ui/operator_presenter.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QLabel;
class QPlainTextEdit;
class QPushButton;

namespace dartcatch::ui {

class TargetPicker;

/// The badge colour of a catch state.
[[nodiscard]] QColor state_color(runtime::CatchState s);
/// "READY", "ARMED", …
[[nodiscard]] QString state_name(runtime::CatchState s);
/// "T20", "BULL", …
[[nodiscard]] QString area_name(const model::TargetArea& a);

class OperationPanel : public QWidget {
  Q_OBJECT

 public:
  explicit OperationPanel(const model::BoardParams& board, QWidget* parent = nullptr);

  [[nodiscard]] TargetPicker* picker() const { return picker_; }
  [[nodiscard]] QGroupBox* simulatedPlayerGroup() const { return sim_group_; }

  /// Badge, fault reason and engine target of a snapshot (the picker follows an armed target).
  void showSnapshot(const runtime::Snapshot& snap);
  /// "CONNECTING" and what to (no engine meanwhile).
  void showConnecting(const QString& what);
  /// The last throw, if it is a new one (index not shown yet); returns whether it was.
  bool showLastThrow(const runtime::ThrowResult& t);
  void resetLastThrow();
  void showSession(int hits, int throws);
  void setCommandStates(const CommandStates& c);
  /// The thrower profiles (refilling emits nothing).
  void setProfiles(const std::vector<std::string>& profiles);
  /// Shows the auto-throw state without emitting autoThrowChanged.
  void showAutoThrow(bool on);
  [[nodiscard]] bool autoThrow() const;
  /// The simulated player: enabled on a simulated engine, else disabled with the reason.
  void setSimulated(bool simulated);
  /// One line of the event log: time stamp, text in `color`.
  void log(const QString& stamp, const QString& text, const QColor& color);

  [[nodiscard]] QString stateText() const;
  [[nodiscard]] QString reasonText() const;
  [[nodiscard]] QString lastThrowText() const;
  [[nodiscard]] QString logText() const;

 signals:
  void enableClicked();
  void disableClicked();
  void armClicked();
  void disarmClicked();
  void resetClicked();
  void stopClicked();
  void throwClicked();
  /// Auto-throw switched, or its period edited while on.
  void autoThrowChanged(bool on, double period);
  void profileChosen(const QString& profile);

 private:
  QWidget* build_commands();
  QWidget* build_target(const model::BoardParams& board);
  QWidget* build_simulated_player();
  QWidget* build_last_throw();
  QWidget* build_event_log();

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
  TargetPicker* picker_ = nullptr;
  int last_throw_index_ = -1;
};

}  // namespace dartcatch::ui
