// dartcatch: the operator application (docs/operator-app.md), on the embedded simulator or a
// robot (an external NatNet camera server and UDP drive bus, e.g. dartcatch-sim).
//   dartcatch [--config DIR] [--no-gl] [--profile NAME] [--seed N] [--world NAME|FILE]
//             [--auto-throw]
//             [--enable] [--arm AREA] [--log DIR] [--screenshot FILE --quit-after S]
//             [--camera HOST[:PORT] [--multicast GROUP]] [--drives HOST[:PORT]] [--simulator]
//             [--replay DIR] [--size WxH] [--fps-report S [--hide-plots | --hide-3d]]
// Without --camera / --drives / --simulator the connection saved by File ▸ Connection… is used.
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFile>
#include <QMessageBox>
#include <QSettings>
#include <QTimer>
#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include "common/session_log.hpp"
#include "config/config.hpp"
#include "runtime/engine_api.hpp"
#include "ui/board_view_3d.hpp"
#include "ui/board_views.hpp"
#include "ui/main_window.hpp"
#include "ui/plot_panel.hpp"
#include "ui/replay_window.hpp"
#include "ui/style.hpp"
#include "ui/target_picker.hpp"

namespace {

// The load average (/proc/loadavg, first three fields), for the frame-rate report.
QString load_average() {
  QFile f("/proc/loadavg");
  if (!f.open(QIODevice::ReadOnly)) return "?";
  return QString::fromLatin1(f.readAll()).section(' ', 0, 2);
}

// CPU time [s] used so far by the threads of this process, from /proc/self/task/*/schedstat
// (scheduler run time, exact, unlike tick-sampled %CPU): the GUI thread, Mesa's llvmpipe
// rasteriser threads, and all others (the engine's control, tracking and logger threads).
struct ThreadCpu {
  double gui = 0, llvmpipe = 0, other = 0;
};
ThreadCpu thread_cpu() {
  ThreadCpu t;
  const QString self = QString::number(QCoreApplication::applicationPid());
  for (const QString& tid : QDir("/proc/self/task").entryList(QDir::Dirs | QDir::NoDotAndDotDot)) {
    QFile stat("/proc/self/task/" + tid + "/schedstat"), comm("/proc/self/task/" + tid + "/comm");
    if (!stat.open(QIODevice::ReadOnly) || !comm.open(QIODevice::ReadOnly)) continue;
    const double s = QString::fromLatin1(stat.readAll()).section(' ', 0, 0).toDouble() * 1e-9;
    if (tid == self) {
      t.gui += s;
    } else if (comm.readAll().startsWith("llvmpipe")) {
      t.llvmpipe += s;
    } else {
      t.other += s;
    }
  }
  return t;
}

// --fps-report: after a 2 s warm-up, counts the frames the 3D view and the plots presented in
// each second of `seconds`, prints mean and minimum per second on stdout, and the CPU time the
// GUI thread, llvmpipe and the other threads used, and quits.
void start_fps_report(dartcatch::ui::MainWindow& window, double seconds) {
  using dartcatch::ui::BoardView3D;
  struct Counts {
    std::vector<double> view, plots;
    qint64 view0 = 0, plots0 = 0;
    QString load0;
    ThreadCpu cpu0;
    QElapsedTimer wall;
  };
  auto counts = std::make_shared<Counts>();
  const auto view_frames = [&window] {
    auto* v = qobject_cast<BoardView3D*>(window.boardView());
    return v != nullptr ? v->frames_drawn() : qint64(0);
  };
  QTimer::singleShot(2000, &window, [&window, counts, view_frames, seconds] {
    counts->view0 = view_frames();
    counts->plots0 = window.plots()->frames_drawn();
    counts->load0 = load_average();
    counts->cpu0 = thread_cpu();
    counts->wall.start();
    auto* every = new QTimer(&window);
    every->setTimerType(Qt::PreciseTimer);
    QObject::connect(
        every, &QTimer::timeout, &window, [&window, counts, view_frames, seconds, every] {
          const qint64 v = view_frames(), p = window.plots()->frames_drawn();
          counts->view.push_back(double(v - counts->view0));
          counts->plots.push_back(double(p - counts->plots0));
          counts->view0 = v;
          counts->plots0 = p;
          if (double(counts->view.size()) < seconds) return;
          every->stop();
          const auto line = [](const char* what, const std::vector<double>& per_s) {
            double sum = 0, mn = per_s.front();
            for (double x : per_s) {
              sum += x;
              mn = std::min(mn, x);
            }
            std::printf("%-8s mean %5.1f fps, min %3.0f fps (per second over %zu s)\n", what,
                        sum / double(per_s.size()), mn, per_s.size());
          };
          std::printf("fps report: window %dx%d, %s, load %s at start, %s at end\n", window.width(),
                      window.height(), window.using_gl() ? "OpenGL 3D view" : "2D view (no OpenGL)",
                      qPrintable(counts->load0), qPrintable(load_average()));
          line("3D view", counts->view);
          line("plots", counts->plots);
          const double wall = 1e-9 * double(counts->wall.nsecsElapsed());
          const ThreadCpu cpu = thread_cpu();
          const double gui = cpu.gui - counts->cpu0.gui, gl = cpu.llvmpipe - counts->cpu0.llvmpipe;
          const double other = cpu.other - counts->cpu0.other;
          double frames = 0;
          for (double x : counts->view) frames += x;
          std::printf(
              "CPU      GUI thread %3.0f %%, llvmpipe %3.0f %%, engine and others %3.0f %% of "
              "one core\n",
              100 * gui / wall, 100 * gl / wall, 100 * other / wall);
          if (frames > 0) {
            std::printf("per 3D frame: GUI thread %.1f ms + llvmpipe %.1f ms CPU\n",
                        1e3 * gui / frames, 1e3 * gl / frames);
          }
          std::fflush(stdout);
          QApplication::quit();
        });
    every->start(1000);
  });
}

}  // namespace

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
  const QCommandLineOption config_opt(
      "config", "Configuration folder (default: the shipped one).", "DIR",
      QString::fromStdString(config::default_config_dir().string()));
  const QCommandLineOption no_gl("no-gl", "Never use OpenGL: the 2D QPainter view.");
  const QCommandLineOption profile("profile", "Simulated thrower profile.", "NAME", "amateur");
  const QCommandLineOption seed("seed", "Seed of the simulation.", "N", "1");
  const QCommandLineOption world(
      "world",
      "Simulated world: nominal, typical_lab, rough_lab (resources/worlds) or a world file; the "
      "engine keeps its configuration (docs/simulator.md \"Worlds\").",
      "NAME|FILE", "nominal");
  const QCommandLineOption auto_throw("auto-throw", "Start with a throw every few seconds.");
  const QCommandLineOption log_dir("log", "Flight recorder folder (throw logs).", "DIR");
  const QCommandLineOption shot(
      "screenshot", "Save the window (with --replay: the replay window) as PNG before quitting.",
      "FILE");
  const QCommandLineOption quit("quit-after", "Quit after S seconds (with --screenshot).", "S");
  const QCommandLineOption camera(
      "camera", "Robot: NatNet camera server (Motive, dartcatch-sim), IPv4 and command port.",
      "HOST[:PORT]");
  const QCommandLineOption multicast(
      "multicast", "Robot: camera frames by multicast to GROUP (default with --camera: unicast).",
      "GROUP");
  const QCommandLineOption drives(
      "drives", "Robot: UDP drive-bus peer (dartcatch-sim), IPv4 and port.", "HOST[:PORT]");
  const QCommandLineOption enable("enable",
                                  "Robot: enable the drives at start (else press Enable).");
  const QCommandLineOption arm_at("arm", "Choose AREA (T20, D16, BULL …) and arm once ready.",
                                  "AREA");
  const QCommandLineOption simulator("simulator",
                                     "The embedded simulator, whatever File > Connection saved.");
  const QCommandLineOption replay("replay", "Open the replay window on the throw logs of DIR.",
                                  "DIR");
  const QCommandLineOption size("size", "Window size in pixels (default 1600x980).", "WxH");
  const QCommandLineOption fps_report(
      "fps-report",
      "Count the frames drawn by the 3D view and the plots for S seconds (after 2 s), "
      "print mean/min fps and quit.",
      "S");
  const QCommandLineOption hide_plots("hide-plots", "Start with the live-plots dock closed.");
  const QCommandLineOption hide_3d("hide-3d", "Start with the board view hidden (measurements).");
  const QCommandLineOption samples(
      "gl-samples",
      "Multisampling of the 3D view: N samples, 0 = off (default: off on a software "
      "renderer such as Mesa llvmpipe, 4 on a GPU).",
      "N");
  cli.addOptions({samples, config_opt, no_gl,  profile, seed,       world,      auto_throw,
                  log_dir, shot,       quit,   camera,  multicast,  drives,     simulator,
                  enable,  arm_at,     replay, size,    fps_report, hide_plots, hide_3d});
  cli.process(app);
  const auto usage_error = [](const QString& what) {
    std::fprintf(stderr, "dartcatch: %s\n", qPrintable(what));
    return 2;
  };

  if (cli.isSet(samples)) {
    bool ok = false;
    const int n = cli.value(samples).toInt(&ok);
    if (!ok || n < 0 || n > 16) return usage_error("--gl-samples " + cli.value(samples) + ": 0–16");
    ui::set_gl_samples(n);
  }

  config::LoadedConfig loaded;
  try {
    loaded = config::load_config_with_texts(cli.value(config_opt).toStdString());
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
    if (!arm_area)
      return usage_error("--arm " + cli.value(arm_at) +
                         ": not a board area (T20, D16, SO5, BULL, OB)");
  }

  runtime::SimulatedEngineOptions options;
  options.seed = cli.value(seed).toULongLong();
  options.profile = cli.value(profile).toStdString();
  options.world = cli.value(world).toStdString();
  options.auto_throw = cli.isSet(auto_throw);
  options.log_folder = cli.value(log_dir).toStdString();
  try {  // the window's session log: DIR/session.log beside its throw logs, stderr at info
    (void)start_session_log("dartcatch", options.log_folder, spdlog::level::info);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dartcatch: %s\n", e.what());
    return 2;
  }
  const ui::EngineFactory factory = ui::make_engine_factory(options);
  // The window always starts on the simulator; a robot is connected next, so that a robot that
  // does not answer is an error dialog over a usable window (MainWindow::connectTo).
  ui::ConnectionSettings start = connection;
  start.mode = ui::ConnectionSettings::Mode::kSimulator;
  std::unique_ptr<runtime::Engine> engine;
  try {
    engine = factory(start, loaded);  // its texts go into every throw log
  } catch (const std::exception& e) {
    spdlog::error("cannot start the engine: {}", e.what());
    QMessageBox::critical(nullptr, "Dartcatch", QString::fromUtf8(e.what()));
    return 2;
  }
  ui::MainWindowOptions window_options;
  window_options.force_2d = cli.isSet(no_gl);
  window_options.engine_factory = factory;
  window_options.connection = start;
  ui::MainWindow window(std::move(engine), std::move(loaded.texts), window_options);
  if (cli.isSet(size)) {
    const QStringList wh = cli.value(size).split('x');
    bool ok_w = false, ok_h = false;
    const int w = wh.value(0).toInt(&ok_w), h = wh.size() == 2 ? wh.value(1).toInt(&ok_h) : 0;
    if (!ok_w || !ok_h || w < 320 || h < 240) {
      return usage_error("--size " + cli.value(size) + ": not WxH with W ≥ 320, H ≥ 240");
    }
    window.resize(w, h);
  }
  if (cli.isSet(hide_plots)) {
    if (auto* dock = window.findChild<QDockWidget*>("plots")) dock->hide();
  }
  if (cli.isSet(hide_3d)) window.boardView()->parentWidget()->hide();
  window.show();
  if (connection.mode == ui::ConnectionSettings::Mode::kRobot) {
    if (!window.connectTo(connection)) {
      spdlog::warn("{}: not connected, running the embedded simulator",
                   connection.description().toStdString());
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
    // Not before the window runs: its first frames (shaders, textures on a software renderer)
    // can hold the GUI thread longer than the operator heartbeat's timeout, which would stop the
    // robot right after the arm ("the front end sent no heartbeat").
    QTimer::singleShot(1000, wait, [wait] { wait->start(100); });
  }
  if (cli.isSet(replay)) (void)window.openReplay(cli.value(replay));
  if (cli.isSet(fps_report)) {
    bool ok = false;
    const double s = cli.value(fps_report).toDouble(&ok);
    if (!ok || s < 1 || s > 3600)
      return usage_error("--fps-report " + cli.value(fps_report) + ": 1–3600 s");
    start_fps_report(window, s);
  }
  if (cli.isSet(quit)) {
    QTimer::singleShot(int(cli.value(quit).toDouble() * 1000), &window, [&] {
      // With --replay the replay window is the one in front: it is the screenshot.
      QWidget* shown = window.replayWindow() != nullptr
                           ? static_cast<QWidget*>(window.replayWindow())
                           : static_cast<QWidget*>(&window);
      if (cli.isSet(shot)) ui::grab_with_3d_views(shown).save(cli.value(shot));
      QApplication::quit();
    });
  }
  return QApplication::exec();
}
