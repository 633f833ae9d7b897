#pragma once
// File ▸ Connection… (docs/operator-app.md "Connection"): embedded simulator, or a robot — the
// NatNet camera server HOST[:PORT] with unicast or multicast (natnet.yaml's two transports) and
// the drive-bus peer HOST[:PORT]. Every field is checked as it is typed (ui/connection_settings)
// with the reason in red under it; OK stays disabled while a field is invalid.

#include <QDialog>
#include <QString>

#include "ui/connection_settings.hpp"

class QComboBox;
class QDialogButtonBox;
class QFormLayout;
class QGroupBox;
class QLabel;
class QLineEdit;
class QRadioButton;

namespace dartcatch::ui {

class ConnectionDialog : public QDialog {
  Q_OBJECT

 public:
  /// `initial`: what the fields show; ports default to `defaults` when typed without ":PORT".
  ConnectionDialog(const ConnectionSettings& initial, const ConnectionSettings& defaults,
                   QWidget* parent = nullptr);

  /// The settings as entered; nullopt while a field is invalid.
  [[nodiscard]] std::optional<ConnectionSettings> settings() const;
  /// The message under a field ("camera", "multicast_group", "drives"); "" when valid.
  [[nodiscard]] QString errorText(const QString& field) const;

 public slots:
  /// Re-checks every field, updates the messages and the OK button; true if all are valid.
  bool validate();

 private:
  ConnectionSettings initial_;
  ConnectionSettings defaults_;
  QRadioButton* simulator_ = nullptr;
  QRadioButton* robot_ = nullptr;
  QGroupBox* robot_box_ = nullptr;
  QFormLayout* form_ = nullptr;
  QLineEdit* camera_ = nullptr;
  QComboBox* transport_ = nullptr;
  QLineEdit* group_ = nullptr;
  QLineEdit* drives_ = nullptr;
  QLabel* camera_error_ = nullptr;
  QLabel* group_error_ = nullptr;
  QLabel* drives_error_ = nullptr;
  QDialogButtonBox* buttons_ = nullptr;
};

}  // namespace dartcatch::ui
