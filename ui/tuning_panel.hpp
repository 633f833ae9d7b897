#pragma once
// TuningPanel (issue 8 "Tuning panel"): OTG limits, jerk filter, input shaper, rotation weight
// K_φ and observer noise. Every field is one `<file>.<key>` of the configuration; a value is
// validated by the engine's own parsers (config::apply_override + config::load_config_from_texts),
// and the parser's message is shown next to the field it names. "Apply" hands the validated
// config::Config to Engine::apply_tuning (at once in a safe state, else queued: "pending").
// Save/Load: a YAML overlay of the tuned keys in the user's configuration folder (QStandardPaths
// AppConfigLocation/tuning.yaml).

#include <QString>
#include <QWidget>
#include <optional>
#include <vector>

#include "runtime/engine_api.hpp"

class QLabel;
class QLineEdit;
class QComboBox;
class QPushButton;
class QTimer;

namespace dartcatch::ui {

class TuningPanel : public QWidget {
  Q_OBJECT

 public:
  /// `texts`: the YAML texts of the configuration in force (config::load_config_with_texts).
  explicit TuningPanel(io::ConfigTexts texts, QWidget* parent = nullptr);

  /// Sets a field by its override key ("motion.limits.v_max") as typed text; false if unknown.
  bool setValue(const QString& key, const QString& text);
  [[nodiscard]] QString value(const QString& key) const;
  /// The message shown next to a field ("" when valid).
  [[nodiscard]] QString errorText(const QString& key) const;
  /// Validates all fields now; the Config if every value is accepted.
  std::optional<config::LoadedConfig> validate();
  /// The overlay file of Save/Load.
  [[nodiscard]] static QString overlay_path();
  /// The tuned keys as assignments "<file>.<key>=<value>" (what Save writes, as YAML).
  [[nodiscard]] std::vector<std::string> assignments() const;

 public slots:
  /// Shows the engine's "pending" flag (a change waits for a safe state).
  void setPending(bool pending);
  /// Shows the engine's answer to the last apply.
  void setApplyResult(const QString& text, bool ok);
  bool save(const QString& path = {});
  bool load(const QString& path = {});
  /// Back to the values of the texts given at construction.
  void revert();

 signals:
  /// "Apply" with a valid configuration.
  void applyRequested(const dartcatch::config::LoadedConfig& tuned);

 private:
  struct Field {
    QString key;  ///< override key: file stem + key path
    QString label;
    QString unit;
    QLineEdit* edit = nullptr;
    QComboBox* combo = nullptr;
    QLabel* error = nullptr;
    QString initial;
  };
  QWidget* make_field(Field& f, const QStringList& choices = {});
  Field* find(const QString& key);
  [[nodiscard]] const Field* find(const QString& key) const;
  void clear_errors();
  void update_visibility();

  io::ConfigTexts texts_;
  std::vector<Field> fields_;
  QLabel* pending_ = nullptr;
  QLabel* result_ = nullptr;
  QPushButton* apply_ = nullptr;
  QTimer* debounce_ = nullptr;
};

}  // namespace dartcatch::ui
