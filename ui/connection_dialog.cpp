#include "ui/connection_dialog.hpp"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QVBoxLayout>

#include "ui/style.hpp"

namespace dartcatch::ui {

ConnectionDialog::ConnectionDialog(const ConnectionSettings& initial,
                                   const ConnectionSettings& defaults, QWidget* parent)
    : QDialog(parent), initial_(initial), defaults_(defaults) {
  setWindowTitle(tr("Connection"));
  setObjectName("connection_dialog");
  setMinimumWidth(520);
  auto* v = new QVBoxLayout(this);

  simulator_ = new QRadioButton(
      tr("Embedded simulator (plant, drives, cameras and player in this process)"), this);
  robot_ = new QRadioButton(tr("Robot: external camera server and drive bus"), this);
  simulator_->setObjectName("mode_simulator");
  robot_->setObjectName("mode_robot");
  v->addWidget(simulator_);
  v->addWidget(robot_);

  robot_box_ = new QGroupBox(tr("Robot"), this);
  auto* form = new QFormLayout(robot_box_);
  form_ = form;
  form->setFieldGrowthPolicy(QFormLayout::ExpandingFieldsGrow);
  const auto error_label = [this](const char* name) {
    auto* l = new QLabel(robot_box_);
    l->setObjectName(name);
    l->setStyleSheet(QString("color: %1").arg(style::css(style::kFault)));
    return l;
  };
  const auto field = [this](const char* name, const QString& text, const QString& placeholder,
                            const QString& tip) {
    auto* e = new QLineEdit(text, robot_box_);
    e->setObjectName(name);
    e->setPlaceholderText(placeholder);
    e->setToolTip(tip);
    return e;
  };
  camera_ = field("camera", initial.camera.text(),
                  tr("HOST[:PORT], e.g. 127.0.0.1:%1").arg(defaults.camera.port),
                  tr("NatNet server (Motive, or dartcatch-sim's virtual cameras): IPv4 address and "
                     "command port (default %1)")
                      .arg(defaults.camera.port));
  camera_error_ = error_label("camera_error");
  transport_ = new QComboBox(robot_box_);
  transport_->setObjectName("transport");
  transport_->addItem(tr("unicast (dartcatch-sim's default)"), false);
  transport_->addItem(tr("multicast"), true);
  transport_->setCurrentIndex(initial.camera_multicast ? 1 : 0);
  transport_->setToolTip(tr("Motive's streaming \"Transmission Type\" (natnet.yaml transport)"));
  group_ = field("multicast_group", initial.multicast_group, tr("e.g. 239.255.42.99"),
                 tr("IPv4 multicast group (224.0.0.0/4) the server streams to"));
  group_error_ = error_label("multicast_group_error");
  drives_ = field("drives", initial.drives.text(),
                  tr("HOST[:PORT], e.g. 127.0.0.1:%1").arg(defaults.drives.port),
                  tr("UDP drive-bus peer (dartcatch-sim, a drive gateway): IPv4 address and port "
                     "(default %1)")
                      .arg(defaults.drives.port));
  drives_error_ = error_label("drives_error");
  form->addRow(tr("Camera server"), camera_);
  form->addRow(QString(), camera_error_);
  form->addRow(tr("Frames by"), transport_);
  form->addRow(tr("Multicast group"), group_);
  form->addRow(QString(), group_error_);
  form->addRow(tr("Drive peer"), drives_);
  form->addRow(QString(), drives_error_);
  v->addWidget(robot_box_);

  auto* note = new QLabel(tr("OK restarts the engine with this connection and saves it as the "
                             "choice for the next start (the command line's --camera / --drives / "
                             "--simulator win over it)."),
                          this);
  note->setWordWrap(true);
  note->setStyleSheet(QString("color: %1").arg(style::css(style::kTextDim)));
  v->addWidget(note);

  buttons_ = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  v->addWidget(buttons_);
  connect(buttons_, &QDialogButtonBox::accepted, this, [this] {
    if (validate()) accept();
  });
  connect(buttons_, &QDialogButtonBox::rejected, this, &QDialog::reject);

  (initial.mode == ConnectionSettings::Mode::kRobot ? robot_ : simulator_)->setChecked(true);
  for (QLineEdit* e : {camera_, group_, drives_}) {
    connect(e, &QLineEdit::textChanged, this, &ConnectionDialog::validate);
  }
  connect(transport_, &QComboBox::currentIndexChanged, this, &ConnectionDialog::validate);
  connect(robot_, &QRadioButton::toggled, this, &ConnectionDialog::validate);
  validate();
}

bool ConnectionDialog::validate() {
  const bool robot = robot_->isChecked();
  const bool multicast = transport_->currentData().toBool();
  robot_box_->setEnabled(robot);
  group_->setEnabled(multicast);
  bool all_ok = true;
  const auto show = [&](QLineEdit* edit, QLabel* label, const QString& message) {
    const bool bad = robot && !message.isEmpty();
    label->setText(bad ? message : QString());
    form_->setRowVisible(label, bad);  // the whole row: no empty gap while valid
    edit->setStyleSheet(bad ? QString("border: 1px solid %1").arg(style::css(style::kFault))
                            : QString());
    if (bad) all_ok = false;
  };
  QString why;
  show(camera_, camera_error_,
       parse_endpoint(camera_->text(), defaults_.camera.port, &why) ? QString() : why);
  why.clear();
  show(drives_, drives_error_,
       parse_endpoint(drives_->text(), defaults_.drives.port, &why) ? QString() : why);
  const QString group = group_->text().trimmed();
  show(group_, group_error_,
       !multicast || is_multicast_group(group)
           ? QString()
           : tr("'%1' is not an IPv4 multicast group (224.0.0.0 – 239.255.255.255)").arg(group));
  buttons_->button(QDialogButtonBox::Ok)->setEnabled(all_ok);
  return all_ok;
}

std::optional<ConnectionSettings> ConnectionDialog::settings() const {
  ConnectionSettings c = initial_;
  c.mode =
      robot_->isChecked() ? ConnectionSettings::Mode::kRobot : ConnectionSettings::Mode::kSimulator;
  const auto camera = parse_endpoint(camera_->text(), defaults_.camera.port, nullptr);
  const auto drives = parse_endpoint(drives_->text(), defaults_.drives.port, nullptr);
  const QString group = group_->text().trimmed();
  const bool multicast = transport_->currentData().toBool();
  const bool valid = camera && drives && (!multicast || is_multicast_group(group));
  if (c.mode == ConnectionSettings::Mode::kRobot && !valid) return std::nullopt;
  // Simulator: valid robot fields are kept for the next time, invalid ones stay as opened.
  if (camera) c.camera = *camera;
  if (drives) c.drives = *drives;
  if (is_multicast_group(group)) c.multicast_group = group;
  c.camera_multicast = multicast;
  return c;
}

QString ConnectionDialog::errorText(const QString& field) const {
  if (field == "camera") return camera_error_->text();
  if (field == "multicast_group") return group_error_->text();
  if (field == "drives") return drives_error_->text();
  return {};
}

}  // namespace dartcatch::ui
