#include "ui/connection_settings.hpp"

#include <QObject>
#include <QSettings>
#include <stdexcept>

namespace dartcatch::ui {

std::optional<Endpoint> parse_endpoint(const QString& text, int default_port, QString* error) {
  try {
    const io::Endpoint e =
        io::parse_endpoint(text.toStdString(), static_cast<std::uint16_t>(default_port));
    return Endpoint{QString::fromStdString(e.host), e.port};
  } catch (const std::invalid_argument& e) {
    if (error) *error = QString::fromStdString(e.what());
    return std::nullopt;
  }
}

bool is_multicast_group(const QString& text) { return io::is_ipv4_multicast(text.toStdString()); }

ConnectionSettings ConnectionSettings::defaults(const config::Config& config) {
  ConnectionSettings c;
  c.camera = {QString::fromStdString(config.natnet.server_address), config.natnet.command_port};
  c.camera_multicast = config.natnet.transport == io::natnet::Transport::kMulticast;
  c.multicast_group = QString::fromStdString(config.natnet.multicast_group);
  c.drives = {QString::fromStdString(config.drive_bus.peer_host), config.drive_bus.peer_port};
  return c;
}

QString ConnectionSettings::description() const {
  if (mode == Mode::kSimulator) return QObject::tr("embedded simulator");
  return QObject::tr("robot: cameras %1 (%2), drives %3")
      .arg(camera.text(),
           camera_multicast ? QObject::tr("multicast %1").arg(multicast_group)
                            : QObject::tr("unicast"),
           drives.text());
}

ConnectionSettings load_connection_settings(QSettings& s, const ConnectionSettings& defaults) {
  ConnectionSettings c = defaults;
  s.beginGroup("connection");
  c.mode =
      s.value("mode", defaults.mode == ConnectionSettings::Mode::kRobot ? "robot" : "simulator")
                  .toString() == "robot"
          ? ConnectionSettings::Mode::kRobot
          : ConnectionSettings::Mode::kSimulator;
  if (const auto e = parse_endpoint(s.value("camera", defaults.camera.text()).toString(),
                                    defaults.camera.port, nullptr)) {
    c.camera = *e;
  }
  c.camera_multicast = s.value("camera_multicast", defaults.camera_multicast).toBool();
  const QString group = s.value("multicast_group", defaults.multicast_group).toString();
  if (is_multicast_group(group)) c.multicast_group = group;
  if (const auto e = parse_endpoint(s.value("drives", defaults.drives.text()).toString(),
                                    defaults.drives.port, nullptr)) {
    c.drives = *e;
  }
  s.endGroup();
  return c;
}

void save_connection_settings(QSettings& s, const ConnectionSettings& c) {
  s.beginGroup("connection");
  s.setValue("mode", c.mode == ConnectionSettings::Mode::kRobot ? "robot" : "simulator");
  s.setValue("camera", c.camera.text());
  s.setValue("camera_multicast", c.camera_multicast);
  s.setValue("multicast_group", c.multicast_group);
  s.setValue("drives", c.drives.text());
  s.endGroup();
  s.sync();
}

runtime::RobotEngineOptions to_robot_engine(const ConnectionSettings& c) {
  runtime::RobotEngineOptions o;
  o.camera_server = c.camera.text().toStdString();
  if (c.camera_multicast) o.camera_multicast = c.multicast_group.toStdString();
  o.drive_peer = c.drives.text().toStdString();
  o.auto_enable = false;
  return o;
}

}  // namespace dartcatch::ui
