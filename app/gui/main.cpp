// dartcatch: the operator application (docs/operator-app.md), on the embedded simulator or a
// robot (an external NatNet camera server and UDP drive bus, e.g. dartcatch-sim).
//   dartcatch [--config DIR] [--no-gl] [--profile NAME] [--seed N] [--auto-throw]
//             [--enable] [--arm AREA] [--log DIR] [--screenshot FILE --quit-after S]
//             [--camera HOST[:PORT] [--multicast GROUP]] [--drives HOST[:PORT]] [--simulator]
//             [--replay DIR]
// Without --camera / --drives / --simulator the connection saved by File ▸ Connection… is used.
#include <QApplication>
#include <QCommandLineParser>
#include <QMessageBox>
#include <QSettings>
#include <QTimer>
#include <cstdio>
#include <optional>

#include "io/config.hpp"
#include "runtime/engine_api.hpp"
#include "ui/board_view_3d.hpp"
#include "ui/main_window.hpp"
#include "ui/target_picker.hpp"
#include "ui/style.hpp"

int main(int argc, char** argv) {
  using namespace dartcatch;
  ui::set_default_gl_format();  // before QApplication: core 3.3 for every GL widget
  QApplication app(argc, argv);
  QApplication::setApplicationName("dartcatch");
  QApplication::setOrganizationName("dartcatch");
  QApplication::setApplicationVersion("0.1");
  ui::style::apply(app);

  QCommandLineParser cli;
  cli.setApplicationDescription(
      "Dartcatch operator application: the embedded simulator, or a robot with --camera/--drives");
  cli.addHelpOption();
  cli.addVersionOption();
  const QCommandLineOption config_opt("config", "Configuration folder (default: the shipped one).",
                                      "DIR", QString::fromStdString(io::default_config_dir().string()));
  const QCommandLineOption no_gl("no-gl", "Never use OpenGL: the 2D QPainter view.");
  const QCommandLineOption profile("profile", "Simulated thrower profile.", "NAME", "amateur");
  const QCommandLineOption seed("seed", "Seed of the simulation.", "N", "1");
  const QCommandLineOption auto_throw("auto-throw", "Start with a throw every few seconds.");
  const QCommandLineOption log_dir("log", "Flight recorder folder (throw logs).", "DIR");
  const QCommandLineOption shot("screenshot", "Save the window as PNG before quitting.", "FILE");
  const QCommandLineOption quit("quit-after", "Quit after S seconds (with --screenshot).", "S");
  const QCommandLineOption camera(
      "camera", "Robot: NatNet camera server (Motive, dartcatch-sim), IPv4 and command port.",
      "HOST[:PORT]");
  const QCommandLineOption multicast(
      "multicast", "Robot: camera frames by multicast to GROUP (default with --camera: unicast).",
      "GROUP");
  const QCommandLineOption drives("drives", "Robot: UDP drive-bus peer (dartcatch-sim), IPv4 and port.",
                                  "HOST[:PORT]");
  const QCommandLineOption enable("enable",
                                  "Robot: enable the drives at start (else press Enable).");
  const QCommandLineOption arm_at("arm", "Choose AREA (T20, D16, BULL …) and arm once ready.",
                                   "AREA");
  const QCommandLineOption simulator("simulator",
                                     "The embedded simulator, whatever File > Connection saved.");
  const QCommandLineOption replay("replay", "Open the replay window on the throw logs of DIR.",
                                  "DIR");
  cli.addOptions({config_opt, no_gl, profile, seed, auto_throw, log_dir, shot, quit, camera,
                  multicast, drives, simulator, enable, arm_at, replay});
  cli.process(app);
  const auto usage_error = [](const QString& what) {
    std::fprintf(stderr, "dartcatch: %s\n", qPrintable(what));
    return 2;
  };

  io::LoadedConfig loaded;
  try {
    loaded = io::load_config_with_texts(cli.value(config_opt).toStdString());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dartcatch: %s\n", e.what());
    QMessageBox::critical(nullptr, "Dartcatch", QString::fromUtf8(e.what()));
    return 2;
  }

  // The connection: command line, else the user's saved choice, else the embedded simulator.
  const ui::ConnectionSettings defaults = ui::ConnectionSettings::defaults(loaded.config);
  QSettings settings;
  ui::ConnectionSettings connection = ui::load_connection_settings(settings, defaults);
  if (cli.isSet(simulator)) connection.mode = ui::ConnectionSettings::Mode::kSimulator;
  if (cli.isSet(camera) || cli.isSet(drives)) {
    connection = defaults;  // what is not given comes from natnet.yaml / drives.yaml
    connection.mode = ui::ConnectionSettings::Mode::kRobot;
    QString why;
    if (cli.isSet(camera)) {
      const auto e = ui::parse_endpoint(cli.value(camera), defaults.camera.port, &why);
      if (!e) return usage_error("--camera " + cli.value(camera) + ": " + why);
      connection.camera = *e;
      connection.camera_multicast = false;  // dartcatch-sim serves unicast (natnet_server.yaml)
    }
    if (cli.isSet(multicast)) {
      if (!ui::is_multicast_group(cli.value(multicast))) {
        return usage_error("--multicast " + cli.value(multicast) +
                           ": not an IPv4 multicast group (224.0.0.0/4)");
      }
      connection.camera_multicast = true;
      connection.multicast_group = cli.value(multicast);
    }
    if (cli.isSet(drives)) {
      const auto e = ui::parse_endpoint(cli.value(drives), defaults.drives.port, &why);
      if (!e) return usage_error("--drives " + cli.value(drives) + ": " + why);
      connection.drives = *e;
    }
  } else if (cli.isSet(multicast)) {
    return usage_error("--multicast needs --camera");
  }
  std::optional<model::TargetArea> arm_area;
  if (cli.isSet(arm_at)) {
    arm_area = model::parse_target(cli.value(arm_at).toStdString());
    if (!arm_area) return usage_error("--arm " + cli.value(arm_at) + ": not a board area (T20, D16, SO5, BULL, OB)");
  }

  runtime::SimulatedEngineOptions options;
  options.seed = cli.value(seed).toULongLong();
  options.profile = cli.value(profile).toStdString();
  options.auto_throw = cli.isSet(auto_throw);
  options.log_folder = cli.value(log_dir).toStdString();
  const ui::EngineFactory factory = ui::make_engine_factory(options);
  // The window always starts on the simulator; a robot is connected next, so that a robot that
  // does not answer is an error dialog over a usable window (MainWindow::connectTo).
  ui::ConnectionSettings start = connection;
  start.mode = ui::ConnectionSettings::Mode::kSimulator;
  std::unique_ptr<runtime::Engine> engine;
  try {
    engine = factory(start, loaded);  // its texts go into every throw log
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dartcatch: cannot start the engine: %s\n", e.what());
    QMessageBox::critical(nullptr, "Dartcatch", QString::fromUtf8(e.what()));
    return 2;
  }
  ui::MainWindowOptions window_options;
  window_options.force_2d = cli.isSet(no_gl);
  window_options.engine_factory = factory;
  window_options.connection = start;
  ui::MainWindow window(std::move(engine), std::move(loaded.texts), window_options);
  window.show();
  if (connection.mode == ui::ConnectionSettings::Mode::kRobot) {
    if (!window.connectTo(connection)) {
      std::fprintf(stderr, "dartcatch: %s: not connected, running the embedded simulator\n",
                   qPrintable(connection.description()));
    } else if (cli.isSet(enable)) {
      window.enableDrives();
    }
  }
  if (arm_area) {  // arm as soon as the drives are ready (the robot: after Enable)
    window.picker()->setTarget(*arm_area);
    auto* wait = new QTimer(&window);
    QObject::connect(wait, &QTimer::timeout, &window, [&window, wait] {
      if (window.lastSnapshot().state != runtime::CatchState::kReady) return;
      window.arm();
      wait->stop();
    });
    wait->start(100);
  }
  if (cli.isSet(replay)) (void)window.openReplay(cli.value(replay));
  if (cli.isSet(quit)) {
    QTimer::singleShot(int(cli.value(quit).toDouble() * 1000), &window, [&] {
      if (cli.isSet(shot)) window.grab().save(cli.value(shot));
      QApplication::quit();
    });
  }
  return QApplication::exec();
}
