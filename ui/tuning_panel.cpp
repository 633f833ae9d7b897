#include "ui/tuning_panel.hpp"

#include <yaml-cpp/yaml.h>

#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QStandardPaths>
#include <QTimer>
#include <QVBoxLayout>
#include <fstream>
#include <map>
#include <sstream>

#include "common/config_node.hpp"
#include "ui/style.hpp"

namespace dartcatch::ui {
namespace {

struct Spec {
  const char* key;
  const char* label;
  const char* unit;
  const char* group;
  QStringList choices;
  /// The key may be missing from a configuration (one from before it existed): no field then.
  bool optional = false;
};

// The tuned keys (issue 8): "<file stem>.<key path>" as config::apply_override takes them.
const std::vector<Spec>& specs() {
  static const std::vector<Spec> s = {
      {"motion.limits.v_max", "v_max", "m/s", "Trajectory limits (Eq. 4.2/4.3)", {}},
      {"motion.limits.a_max", "a_max", "m/s²", "Trajectory limits (Eq. 4.2/4.3)", {}},
      {"motion.limits.omega_max", "ω_max", "rad/s", "Trajectory limits (Eq. 4.2/4.3)", {}},
      {"motion.limits.omega_dot_max", "ω_dot_max", "rad/s²", "Trajectory limits (Eq. 4.2/4.3)", {}},
      {"motion.jerk_filter.type",
       "filter",
       "",
       "Jerk filter (Sect. 4.3.3)",
       {"none", "fir", "iir"}},
      {"motion.jerk_filter.jerk_step", "j_step", "m/s³", "Jerk filter (Sect. 4.3.3)", {}},
      {"motion.jerk_filter.iir_order", "IIR order n", "1", "Jerk filter (Sect. 4.3.3)", {}},
      {"motion.jerk_filter.iir_pole", "IIR pole p", "1/s", "Jerk filter (Sect. 4.3.3)", {}},
      {"shaper.type",
       "shaper",
       "",
       "Input shaper (ch. 5)",
       {"none", "notch", "zv", "zvd", "ei", "robust"}},
      {"shaper.frequency", "f₀", "Hz", "Input shaper (ch. 5)", {}},
      {"shaper.damping", "ζ", "1", "Input shaper (ch. 5)", {}},
      {"shaper.notch.bandwidth", "Δf", "Hz", "Input shaper (ch. 5)", {}},
      {"shaper.ei.tolerance", "V_tol (EI)", "1", "Input shaper (ch. 5)", {}},
      {"shaper.robust.band", "band δ", "1", "Input shaper (ch. 5)", {}},
      {"shaper.robust.tolerance", "V_tol (band)", "1", "Input shaper (ch. 5)", {}},
      {"prediction.rotation.k_phi", "K_φ", "1", "Rotation && observer", {}},
      {"prediction.rotation.aim_offset",
       "aim offset [x, y]",
       "m",
       "Rotation && observer",
       {},
       true},
      {"observer.ekf.r_mk", "R_mk (noise)", "m", "Rotation && observer", {}},
  };
  return s;
}

// "motion.limits.v_max" → ("motion.yaml", "limits.v_max").
std::pair<std::string, std::string> split_key(const QString& key) {
  const int dot = key.indexOf('.');
  return {(key.left(dot) + ".yaml").toStdString(), key.mid(dot + 1).toStdString()};
}

QString read_value(const io::ConfigTexts& texts, const QString& key) {
  const auto [file, path] = split_key(key);
  const auto it = texts.find(file);
  if (it == texts.end()) return {};
  try {
    YAML::Node n = YAML::Load(it->second);
    std::stringstream ss(path);
    std::string part;
    while (std::getline(ss, part, '.')) {
      if (!n.IsMap()) return {};
      n.reset(n[part]);  // reset, not operator= (which would assign into the tree)
    }
    if (n.IsScalar()) return QString::fromStdString(n.as<std::string>());
    if (!n.IsSequence()) return {};
    QStringList items;  // a list of numbers, as "[a, b]" (rotation.aim_offset)
    for (const auto& e : n) {
      if (!e.IsScalar()) return {};
      items << QString::fromStdString(e.as<std::string>());
    }
    return "[" + items.join(", ") + "]";
  } catch (const YAML::Exception&) {
    return {};
  }
}

}  // namespace

TuningPanel::TuningPanel(io::ConfigTexts texts, QWidget* parent)
    : QWidget(parent), texts_(std::move(texts)) {
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(8, 8, 8, 8);
  outer->setSpacing(8);
  fields_.reserve(specs().size());
  QGroupBox* box = nullptr;
  QGridLayout* grid = nullptr;
  QString group;
  for (const Spec& s : specs()) {
    if (group != s.group) {
      group = s.group;
      box = new QGroupBox(group, this);
      grid = new QGridLayout(box);
      grid->setHorizontalSpacing(8);
      grid->setVerticalSpacing(2);
      grid->setColumnStretch(1, 1);
      outer->addWidget(box);
    }
    Field f;
    f.key = s.key;
    f.label = s.label;
    f.unit = s.unit;
    f.initial = read_value(texts_, f.key);
    if (s.optional && f.initial.isEmpty()) continue;
    const int row = grid->rowCount();
    auto* label = new QLabel(f.label, box);
    label->setToolTip(f.key);
    label->setObjectName("label:" + f.key);
    grid->addWidget(label, row, 0);
    if (!s.choices.isEmpty()) {
      f.combo = new QComboBox(box);
      f.combo->addItems(s.choices);
      f.combo->setCurrentText(f.initial);
      f.combo->setObjectName(f.key);
      grid->addWidget(f.combo, row, 1);
    } else {
      f.edit = new QLineEdit(f.initial, box);
      f.edit->setObjectName(f.key);
      f.edit->setAlignment(Qt::AlignRight);
      f.edit->setToolTip(f.key);
      grid->addWidget(f.edit, row, 1);
    }
    auto* unit =
        new QLabel(f.unit.isEmpty() || f.unit == "1" ? QString() : "[" + f.unit + "]", box);
    unit->setObjectName("unit:" + f.key);
    unit->setMinimumWidth(52);
    unit->setStyleSheet(QString("color: %1").arg(style::css(style::kTextDim)));
    grid->addWidget(unit, row, 2);
    f.error = new QLabel(box);
    f.error->setWordWrap(true);
    f.error->setStyleSheet(QString("color: %1; font-size: 8.5pt").arg(style::css(style::kFault)));
    f.error->setVisible(false);
    grid->addWidget(f.error, row + 1, 0, 1, 3);
    fields_.push_back(f);
  }

  pending_ = new QLabel(tr("PENDING — applied at the next safe state"), this);
  pending_->setStyleSheet(QString("background: %1; color: #1d2127; padding: 3px 6px; "
                                  "border-radius: 3px; font-weight: bold")
                              .arg(style::css(style::kWarn)));
  pending_->setVisible(false);
  outer->addWidget(pending_);
  result_ = new QLabel(this);
  result_->setWordWrap(true);
  outer->addWidget(result_);

  auto* buttons = new QHBoxLayout;
  apply_ = new QPushButton(tr("Apply"), this);
  apply_->setObjectName("apply");
  apply_->setToolTip(tr("Validate and hand the parameters to the engine (Ctrl+Return)"));
  apply_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Return));
  auto* revert_button = new QPushButton(tr("Revert"), this);
  auto* save_button = new QPushButton(tr("Save"), this);
  save_button->setToolTip(tr("Save the tuned keys to %1").arg(overlay_path()));
  auto* load_button = new QPushButton(tr("Load"), this);
  load_button->setToolTip(tr("Load the tuned keys from %1").arg(overlay_path()));
  buttons->addWidget(apply_);
  buttons->addWidget(revert_button);
  buttons->addStretch(1);
  buttons->addWidget(save_button);
  buttons->addWidget(load_button);
  outer->addLayout(buttons);
  outer->addStretch(1);

  debounce_ = new QTimer(this);
  debounce_->setSingleShot(true);
  debounce_->setInterval(250);
  connect(debounce_, &QTimer::timeout, this, [this] { validate(); });
  for (Field& f : fields_) {
    if (f.edit) connect(f.edit, &QLineEdit::textEdited, debounce_, qOverload<>(&QTimer::start));
    if (f.combo) {
      connect(f.combo, &QComboBox::currentTextChanged, this, [this] {
        update_visibility();
        debounce_->start();
      });
    }
  }
  connect(apply_, &QPushButton::clicked, this, [this] {
    if (auto cfg = validate()) emit applyRequested(*cfg);
  });
  connect(revert_button, &QPushButton::clicked, this, &TuningPanel::revert);
  connect(save_button, &QPushButton::clicked, this, [this] { save(); });
  connect(load_button, &QPushButton::clicked, this, [this] { load(); });
  update_visibility();
}

TuningPanel::Field* TuningPanel::find(const QString& key) {
  for (Field& f : fields_) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

const TuningPanel::Field* TuningPanel::find(const QString& key) const {
  for (const Field& f : fields_) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

bool TuningPanel::setValue(const QString& key, const QString& text) {
  Field* f = find(key);
  if (!f) return false;
  if (f->edit) f->edit->setText(text);
  if (f->combo) f->combo->setCurrentText(text);
  return true;
}

QString TuningPanel::value(const QString& key) const {
  const Field* f = find(key);
  if (!f) return {};
  return f->edit ? f->edit->text().trimmed() : f->combo->currentText();
}

QString TuningPanel::errorText(const QString& key) const {
  const Field* f = find(key);
  return f && f->error->isVisible() ? f->error->text() : QString();
}

void TuningPanel::clear_errors() {
  for (Field& f : fields_) {
    f.error->clear();
    f.error->setVisible(false);
    if (f.edit) {
      f.edit->setProperty("invalid", false);
      f.edit->style()->unpolish(f.edit);
      f.edit->style()->polish(f.edit);
    }
  }
}

void TuningPanel::update_visibility() {
  const QString jerk = value("motion.jerk_filter.type");
  const QString shaper = value("shaper.type");
  auto show = [this](const QString& key, bool on) {
    Field* f = find(key);
    if (!f) return;
    if (f->edit) f->edit->setVisible(on);
    if (auto* l = findChild<QLabel*>("label:" + key)) l->setVisible(on);
    if (auto* u = findChild<QLabel*>("unit:" + key)) u->setVisible(on);
    if (!on) f->error->setVisible(false);
  };
  show("motion.jerk_filter.jerk_step", jerk == "fir");
  show("motion.jerk_filter.iir_order", jerk == "iir");
  show("motion.jerk_filter.iir_pole", jerk == "iir");
  show("shaper.frequency", shaper != "none");
  show("shaper.damping", shaper != "none" && shaper != "notch");
  show("shaper.notch.bandwidth", shaper == "notch");
  show("shaper.ei.tolerance", shaper == "ei");
  show("shaper.robust.band", shaper == "robust");
  show("shaper.robust.tolerance", shaper == "robust");
}

std::vector<std::string> TuningPanel::assignments() const {
  std::vector<std::string> out;
  for (const Field& f : fields_) out.push_back((f.key + "=" + value(f.key)).toStdString());
  return out;
}

std::optional<config::LoadedConfig> TuningPanel::validate() {
  clear_errors();
  result_->clear();
  io::ConfigTexts texts = texts_;
  auto mark = [this](Field& f, const QString& text) {
    f.error->setText(text);
    f.error->setVisible(true);
    if (f.edit) {
      f.edit->setProperty("invalid", true);
      f.edit->style()->unpolish(f.edit);
      f.edit->style()->polish(f.edit);
    }
  };
  for (Field& f : fields_) {
    const QString v = value(f.key);
    if (v.isEmpty()) {
      mark(f, tr("a value is required"));
      return std::nullopt;
    }
    try {
      config::apply_override(texts, (f.key + "=" + v).toStdString());
    } catch (const ConfigError& e) {
      mark(f, QString::fromUtf8(e.what()));
      return std::nullopt;
    }
  }
  try {
    config::Config config = config::load_config_from_texts(texts, "tuning: ");
    return config::LoadedConfig{std::move(config), std::move(texts)};
  } catch (const std::exception& e) {
    // The parser names file and key ("tuning: motion.yaml: key 'limits.v_max' = …"): show the
    // message at the field it names.
    const QString msg = QString::fromUtf8(e.what());
    Field* best = nullptr;
    for (Field& f : fields_) {
      const auto [file, path] = split_key(f.key);
      if (!msg.contains(QString::fromStdString(file))) continue;
      const QString p = QString::fromStdString(path);
      if (msg.contains("'" + p + "'") || msg.contains(p)) {
        if (!best || std::size_t(p.size()) > split_key(best->key).second.size()) best = &f;
      }
    }
    if (best) {
      mark(*best, msg);
    } else {
      result_->setStyleSheet(QString("color: %1").arg(style::css(style::kFault)));
      result_->setText(msg);
    }
    return std::nullopt;
  }
}

void TuningPanel::setPending(bool pending) { pending_->setVisible(pending); }

void TuningPanel::setApplyResult(const QString& text, bool ok) {
  result_->setStyleSheet(QString("color: %1").arg(style::css(ok ? style::kOk : style::kFault)));
  result_->setText(text);
}

QString TuningPanel::overlay_path() {
  return QStandardPaths::writableLocation(QStandardPaths::AppConfigLocation) + "/tuning.yaml";
}

namespace {

/// The overlay as a tree of keys (file → section → key → value), emitted as nested maps.
struct KeyTree {
  std::map<std::string, KeyTree> children;
  std::string value;
  void write(YAML::Emitter& out) const {
    if (children.empty()) {
      out << value;
      return;
    }
    out << YAML::BeginMap;
    for (const auto& [k, c] : children) {
      out << YAML::Key << k << YAML::Value;
      c.write(out);
    }
    out << YAML::EndMap;
  }
};

}  // namespace

bool TuningPanel::save(const QString& path_in) {
  const QString path = path_in.isEmpty() ? overlay_path() : path_in;
  QDir().mkpath(QFileInfo(path).absolutePath());
  KeyTree root;
  for (const Field& f : fields_) {
    KeyTree* node = &root;
    for (const QString& part : f.key.split('.')) node = &node->children[part.toStdString()];
    node->value = value(f.key).toStdString();
  }
  YAML::Emitter emitted;
  root.write(emitted);
  std::ofstream out(path.toStdString());
  out << "# Dartcatch tuning overlay: <file>: <key>: value, applied over resources/config.\n"
      << emitted.c_str() << "\n";
  const bool ok = static_cast<bool>(out);
  setApplyResult(ok ? tr("saved to %1").arg(path) : tr("cannot write %1").arg(path), ok);
  return ok;
}

bool TuningPanel::load(const QString& path_in) {
  const QString path = path_in.isEmpty() ? overlay_path() : path_in;
  try {
    const YAML::Node root = YAML::LoadFile(path.toStdString());
    for (Field& f : fields_) {
      const QStringList parts = f.key.split('.');
      YAML::Node n = root;
      bool found = true;
      for (const QString& part : parts) {
        if (!n.IsMap() || !n[part.toStdString()]) {
          found = false;
          break;
        }
        n.reset(n[part.toStdString()]);
      }
      if (found && n.IsScalar()) setValue(f.key, QString::fromStdString(n.as<std::string>()));
    }
  } catch (const YAML::Exception& e) {
    setApplyResult(tr("cannot load %1: %2").arg(path, QString::fromStdString(e.msg)), false);
    return false;
  }
  update_visibility();
  const bool ok = validate().has_value();
  if (ok) setApplyResult(tr("loaded %1 (not applied yet)").arg(path), true);
  return ok;
}

void TuningPanel::revert() {
  for (Field& f : fields_) setValue(f.key, f.initial);
  update_visibility();
  clear_errors();
  result_->clear();
}

}  // namespace dartcatch::ui
