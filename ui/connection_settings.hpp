#pragma once
// What the window's engine is connected to (issue 8 "Out of the box": "Connecting to a real camera
// server and drive bus instead is a settings dialog or command-line choice"): the embedded
// simulator, or a robot — a NatNet camera server (Motive, or dartcatch-sim's virtual cameras) and
// a UDP drive-bus peer (dartcatch-sim, a drive gateway). Parsed and checked here, shown by
// ui/connection_dialog, stored in the user's QSettings, turned into runtime::RobotEngineOptions
// by to_robot_engine(). No engine is created here.

#include <QString>
#include <optional>

#include "runtime/engine_api.hpp"

class QSettings;

namespace dartcatch::ui {

/// "HOST[:PORT]" with HOST an IPv4 dotted quad (natnet.yaml and drives.yaml take IPv4 only: the
/// client drops datagrams from any other address) and PORT in 1–65535 (io/endpoint.hpp).
struct Endpoint {
  QString host;
  int port = 0;
  [[nodiscard]] QString text() const { return QString("%1:%2").arg(host).arg(port); }
};

/// io::parse_endpoint for the widgets: "HOST[:PORT]"; without ":PORT" the port is `default_port`.
/// On error returns nullopt and sets `*error` to io's sentence naming the problem.
[[nodiscard]] std::optional<Endpoint> parse_endpoint(const QString& text, int default_port,
                                                     QString* error);

/// True for an IPv4 address in 224.0.0.0/4.
[[nodiscard]] bool is_multicast_group(const QString& text);

struct ConnectionSettings {
  enum class Mode { kSimulator, kRobot };
  Mode mode = Mode::kSimulator;
  Endpoint camera;                ///< NatNet server: host and command port
  bool camera_multicast = false;  ///< frames by multicast (else unicast, as dartcatch-sim serves)
  QString multicast_group;        ///< used when camera_multicast
  Endpoint drives;                ///< drive-bus peer: host and UDP port

  /// Robot defaults from the configuration: natnet.yaml server:command_port, its transport and
  /// group; drives.yaml bus.peer_host:peer_port. Mode simulator.
  [[nodiscard]] static ConnectionSettings defaults(const config::Config& config);
  /// "embedded simulator" or "robot: cameras 10.0.0.5:1510 (unicast), drives 10.0.0.7:3402".
  [[nodiscard]] QString description() const;
};

/// Group "connection" of the user's settings; missing keys keep `defaults`. Invalid stored values
/// (edited by hand) fall back to `defaults` for that field.
[[nodiscard]] ConnectionSettings load_connection_settings(QSettings& settings,
                                                          const ConnectionSettings& defaults);
void save_connection_settings(QSettings& settings, const ConnectionSettings& c);

/// The robot engine's options for `c`: camera server, multicast group (unicast if none), drive
/// peer; auto_enable false (the operator presses Enable).
[[nodiscard]] runtime::RobotEngineOptions to_robot_engine(const ConnectionSettings& c);

}  // namespace dartcatch::ui
