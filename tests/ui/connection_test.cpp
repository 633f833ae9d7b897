// Connection settings (docs/operator-app.md "Connection"): HOST[:PORT] parsing, the dialog's
// messages next to the fields, QSettings round trip, switching the window's engine, a robot that
// cannot connect (error dialog, the window goes on with the simulator), the simulated-player group
// on a robot engine, and the status bar's recorder and link fields — against scripted engines.
#include <QApplication>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QGroupBox>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QRadioButton>
#include <QSettings>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <limits>
#include <stdexcept>
#include <thread>

#include "fake_engine.hpp"
#include "ui/calibration_wizard.hpp"
#include "ui/connection_dialog.hpp"
#include "ui/connection_settings.hpp"
#include "ui/main_window.hpp"
#include "ui/style.hpp"
#include "ui_test.hpp"

using dartcatch::ui::ConnectionDialog;
using dartcatch::ui::ConnectionSettings;
using dartcatch::ui::MainWindow;
using dartcatch::ui::parse_endpoint;
using dartcatch::ui_test::FakeEngine;

namespace {

ConnectionSettings shipped_defaults() {
  return ConnectionSettings::defaults(dartcatch::ui_test::shipped_config());
}

ConnectionSettings robot(const QString& camera, const QString& drives) {
  ConnectionSettings c = shipped_defaults();
  c.mode = ConnectionSettings::Mode::kRobot;
  c.camera = *parse_endpoint(camera, 1510, nullptr);
  c.drives = *parse_endpoint(drives, 3402, nullptr);
  return c;
}

/// A window over a FakeEngine whose factory makes FakeEngines: a robot one (simulated = false)
/// for robot settings unless `robot_fails`, then it throws like make_robot_engine does.
struct WindowWithFactory {
  std::unique_ptr<MainWindow> window;
  int made = 0;
  bool robot_fails = false;
  dartcatch::io::ConfigTexts texts_given;  ///< what the factory was given last
  int factory_delay_ms = 0;                ///< a robot that takes its time to answer

  WindowWithFactory() {
    dartcatch::ui::MainWindowOptions o;
    o.engine_factory = [this](const ConnectionSettings& c,
                              const dartcatch::config::LoadedConfig& config) {
      ++made;
      texts_given = config.texts;
      if (factory_delay_ms > 0)
        std::this_thread::sleep_for(std::chrono::milliseconds(factory_delay_ms));
      if (c.mode == ConnectionSettings::Mode::kRobot && robot_fails) {
        throw std::runtime_error("no NatNet server answered at " + c.camera.text().toStdString() +
                                 " within 2 s");
      }
      auto e = std::make_unique<FakeEngine>(config.config);
      e->texts_ = config.texts;
      e->info_.simulated = c.mode == ConnectionSettings::Mode::kSimulator;
      e->info_.description = c.description().toStdString();
      return std::unique_ptr<dartcatch::runtime::Engine>(std::move(e));
    };
    auto texts =
        dartcatch::config::load_config_with_texts(DARTCATCH_SOURCE_DIR "/resources/config").texts;
    window = std::make_unique<MainWindow>(
        std::make_unique<FakeEngine>(dartcatch::ui_test::shipped_config()), std::move(texts), o);
    window->show();
    [[maybe_unused]] const bool exposed = QTest::qWaitForWindowExposed(window.get());
  }
  [[nodiscard]] FakeEngine& engine() const { return static_cast<FakeEngine&>(window->engine()); }
  [[nodiscard]] QString status(const char* name) const {
    auto* l = window->findChild<QLabel*>(name);
    return l ? l->text() : QString("<no label %1>").arg(name);
  }
  [[nodiscard]] QString status_style(const char* name) const {
    auto* l = window->findChild<QLabel*>(name);
    return l ? l->styleSheet() : QString();
  }
};

class ConnectionTest : public QObject {
  Q_OBJECT

 private slots:
  void endpointsAreParsedAndCheckedWithTheirReason() {
    QString why;
    auto e = parse_endpoint("127.0.0.1", 1510, &why);
    QVERIFY(e && e->host == "127.0.0.1" && e->port == 1510);
    e = parse_endpoint(" 10.0.0.5:1600 ", 1510, &why);
    QVERIFY(e && e->host == "10.0.0.5" && e->port == 1600);
    QCOMPARE(e->text(), QString("10.0.0.5:1600"));
    const std::pair<const char*, const char*> bad[] = {
        {"", "empty"},
        {"localhost", "not an IPv4 address"},
        {"10.0.0", "not an IPv4 address"},
        {"10.0.0.5:0", "not in 1–65535"},
        {"10.0.0.5:65536", "not in 1–65535"},
        {"10.0.0.5:abc", "port 'abc'"},
        {"10.0.0.5:", "port ''"},
        {"localhost:1510", "host names are not resolved"},
    };
    for (const auto& [text, reason] : bad) {
      why.clear();
      QVERIFY2(!parse_endpoint(text, 1510, &why), text);
      QVERIFY2(why.contains(QString::fromUtf8(reason)),
               qPrintable(QString("%1 → %2").arg(text, why)));
    }
    QVERIFY(dartcatch::ui::is_multicast_group("239.255.42.99"));
    QVERIFY(dartcatch::ui::is_multicast_group("224.0.0.1"));
    QVERIFY(!dartcatch::ui::is_multicast_group("240.0.0.1"));
    QVERIFY(!dartcatch::ui::is_multicast_group("127.0.0.1"));
    QVERIFY(!dartcatch::ui::is_multicast_group("239.255.42"));
  }

  void defaultsComeFromNatnetAndDrivesYaml() {
    const auto& cfg = dartcatch::ui_test::shipped_config();
    const ConnectionSettings d = shipped_defaults();
    QCOMPARE(d.mode, ConnectionSettings::Mode::kSimulator);
    QCOMPARE(d.camera.text(), QString("%1:%2")
                                  .arg(QString::fromStdString(cfg.natnet.server_address))
                                  .arg(cfg.natnet.command_port));
    QCOMPARE(d.drives.port, int(cfg.drive_bus.peer_port));
    QCOMPARE(d.camera_multicast,
             cfg.natnet.transport == dartcatch::io::natnet::Transport::kMulticast);
    // The robot engine's options and the transport written into the configuration.
    ConnectionSettings r = robot("10.0.0.5:1600", "10.0.0.7");
    r.camera_multicast = true;
    r.multicast_group = "239.1.2.3";
    auto o = dartcatch::ui::to_robot_engine(r);
    QCOMPARE(QString::fromStdString(o.camera_server), QString("10.0.0.5:1600"));
    QCOMPARE(QString::fromStdString(o.drive_peer),
             QString("10.0.0.7:%1").arg(cfg.drive_bus.peer_port));
    QVERIFY(!o.auto_enable);
    QCOMPARE(QString::fromStdString(o.camera_multicast), QString("239.1.2.3"));
    r.camera_multicast = false;
    o = dartcatch::ui::to_robot_engine(r);
    QVERIFY(o.camera_multicast.empty());  // unicast
    QVERIFY2(r.description().contains("10.0.0.5:1600") && r.description().contains("unicast"),
             qPrintable(r.description()));
  }

  void settingsRoundTripAndBadStoredValuesFallBack() {
    QTemporaryDir dir;
    QSettings s(dir.filePath("dartcatch.ini"), QSettings::IniFormat);
    ConnectionSettings r = robot("10.0.0.5:1600", "10.0.0.7:4000");
    r.camera_multicast = true;
    r.multicast_group = "239.1.2.3";
    dartcatch::ui::save_connection_settings(s, r);
    const ConnectionSettings back = dartcatch::ui::load_connection_settings(s, shipped_defaults());
    QCOMPARE(back.mode, ConnectionSettings::Mode::kRobot);
    QCOMPARE(back.camera.text(), QString("10.0.0.5:1600"));
    QCOMPARE(back.drives.text(), QString("10.0.0.7:4000"));
    QVERIFY(back.camera_multicast);
    QCOMPARE(back.multicast_group, QString("239.1.2.3"));
    s.setValue("connection/camera", "camera.local");  // edited by hand: not IPv4
    s.setValue("connection/multicast_group", "10.0.0.1");
    const ConnectionSettings fixed = dartcatch::ui::load_connection_settings(s, shipped_defaults());
    QCOMPARE(fixed.camera.text(), shipped_defaults().camera.text());
    QCOMPARE(fixed.multicast_group, shipped_defaults().multicast_group);
    QCOMPARE(fixed.drives.text(), QString("10.0.0.7:4000"));
  }

  void theDialogShowsTheReasonNextToTheFieldAndBlocksOk() {
    ConnectionDialog d(shipped_defaults(), shipped_defaults());
    d.show();
    auto* ok = d.findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok);
    QVERIFY(ok->isEnabled());  // simulator: nothing to check
    d.findChild<QRadioButton*>("mode_robot")->setChecked(true);
    auto* camera = d.findChild<QLineEdit*>("camera");
    auto* drives = d.findChild<QLineEdit*>("drives");
    camera->clear();
    QTest::keyClicks(camera, "motive-pc:1510");
    QVERIFY2(d.errorText("camera").contains("not an IPv4 address"),
             qPrintable(d.errorText("camera")));
    QVERIFY(d.findChild<QLabel*>("camera_error")->isVisible());
    QVERIFY(!ok->isEnabled());
    QVERIFY(!d.settings().has_value());
    QTest::qWait(50);  // the layout takes the message row in
    const QImage shot = d.grab().toImage();
    QVERIFY(shot.save(dartcatch::ui_test::artifact_path("connection_dialog")));
    QVERIFY(dartcatch::ui_test::pixel_stddev(shot) > 5);
    camera->setText("192.168.1.20");
    QVERIFY(d.errorText("camera").isEmpty());
    QVERIFY(!d.findChild<QLabel*>("camera_error")->isVisible());
    QVERIFY(ok->isEnabled());
    drives->setText("192.168.1.30:99999");
    QVERIFY2(d.errorText("drives").contains("1–65535"), qPrintable(d.errorText("drives")));
    QVERIFY(!ok->isEnabled());
    drives->setText("192.168.1.30:3402");
    // Multicast: the group is checked too.
    auto* transport = d.findChild<QComboBox*>("transport");
    transport->setCurrentIndex(1);
    d.findChild<QLineEdit*>("multicast_group")->setText("192.168.1.255");
    QVERIFY2(d.errorText("multicast_group").contains("multicast group"),
             qPrintable(d.errorText("multicast_group")));
    QVERIFY(!ok->isEnabled());
    d.findChild<QLineEdit*>("multicast_group")->setText("239.255.42.99");
    QVERIFY(ok->isEnabled());
    const auto s = d.settings();
    QVERIFY(s.has_value());
    QCOMPARE(s->mode, ConnectionSettings::Mode::kRobot);
    QCOMPARE(s->camera.text(), QString("192.168.1.20:1510"));
    QCOMPARE(s->drives.text(), QString("192.168.1.30:3402"));
    QVERIFY(s->camera_multicast);
    // Back to the simulator: invalid robot fields no longer block OK.
    camera->setText("nonsense");
    QVERIFY(!ok->isEnabled());
    d.findChild<QRadioButton*>("mode_simulator")->setChecked(true);
    QVERIFY(ok->isEnabled());
    QVERIFY(d.errorText("camera").isEmpty());
    QCOMPARE(d.settings()->mode, ConnectionSettings::Mode::kSimulator);
    QCOMPARE(d.settings()->camera.text(), QString("127.0.0.1:1510"));  // invalid: as opened
  }

  void aRobotEngineDisablesTheSimulatedPlayerAndNamesItself() {
    WindowWithFactory w;
    QVERIFY(w.window->simulatedPlayerGroup()->isEnabled());
    QVERIFY(w.window->findChild<QAction*>("action_connection")->isEnabled());
    QVERIFY(w.window->connectTo(robot("10.0.0.5", "10.0.0.7")));
    QCOMPARE(w.made, 1);
    QVERIFY(!w.engine().info().simulated);
    QVERIFY(!w.window->simulatedPlayerGroup()->isEnabled());
    QCOMPARE(w.window->simulatedPlayerGroup()->toolTip(),
             QString("no simulated player on a real robot"));
    QVERIFY2(w.window->windowTitle().contains("robot: cameras 10.0.0.5:1510"),
             qPrintable(w.window->windowTitle()));
    QVERIFY2(w.status("status_engine").contains("drives 10.0.0.7:3402"),
             qPrintable(w.status("status_engine")));
    QCOMPARE(w.window->connectionSettings().mode, ConnectionSettings::Mode::kRobot);
    // The new engine is the one commanded.
    w.window->enableDrives();
    QVERIFY(!w.engine().commands.empty() && w.engine().commands.back() == "enable");
    // A robot's result is estimated: said so, unknown timings (NaN) left out.
    auto& t = w.engine().snap.last_throw;
    t.valid = true;
    t.truth = false;
    t.index = 1;
    t.target = t.area = dartcatch::model::TargetArea{dartcatch::model::Ring::kTriple, 20};
    t.miss_distance = 0.0012;
    t.release_to_detection = 0.05;
    t.release_to_first_prediction = t.release_to_settled = t.release_to_impact =
        std::numeric_limits<double>::quiet_NaN();
    w.window->tick();
    const QString text = w.window->lastThrowText();
    QVERIFY2(text.contains("(estimated)") && text.contains("miss 1.2 mm") &&
                 text.contains("detected 50 ms") && !text.contains("nan") &&
                 !text.contains("impact"),
             qPrintable(text));
    // And back to the simulator.
    QVERIFY(w.window->connectTo(shipped_defaults()));
    QVERIFY(w.window->simulatedPlayerGroup()->isEnabled());
    QVERIFY(w.window->simulatedPlayerGroup()->toolTip().isEmpty());
    QVERIFY(w.window->windowTitle().contains("embedded simulator"));
  }

  void commissioningARobotTakesItFromTheWindowsEngine() {
    // File ▸ Commissioning… on a robot: the wizard names that robot's endpoints; a step that
    // moves it first takes it from the window's engine (the robot serves one master), and the
    // window goes on with the embedded simulator.
    WindowWithFactory w;
    QVERIFY(w.window->connectTo(robot("10.0.0.5", "10.0.0.7")));
    dartcatch::ui::CalibrationWizard* wizard = w.window->openCommissioning();
    QVERIFY(wizard != nullptr);
    QVERIFY(wizard->onRobot());
    QCOMPARE(wizard->robotCamera(), QString("10.0.0.5:1510"));
    QCOMPARE(wizard->robotDrives(), QString("10.0.0.7:3402"));
    QString why;
    const QStringList args = wizard->stepArguments("cameras", "IN", "OUT", &why);
    const QString line = args.join(' ');
    QVERIFY2(line.startsWith("--config IN calibrate cameras --camera 10.0.0.5:1510 ") &&
                 line.endsWith("--drives 10.0.0.7:3402 --out OUT") && !line.contains("--world"),
             qPrintable(line));
    const ConnectionSettings& c = robot("10.0.0.5", "10.0.0.7");
    QCOMPARE(line.contains("--multicast " + c.multicast_group), c.camera_multicast);
    QVERIFY(wizard->stepArguments("dart", "IN", "OUT", &why).isEmpty());  // no throw logs
    QVERIFY2(why.contains("throw logs"), qPrintable(why));
    QVERIFY(wizard->options().release_robot);
    wizard->options().release_robot();
    QCOMPARE(w.window->connectionSettings().mode, ConnectionSettings::Mode::kSimulator);
    QVERIFY(w.engine().info().simulated);
    wizard->close();
  }

  void aRobotThatDoesNotAnswerIsAnErrorAndTheSimulatorGoesOn() {
    WindowWithFactory w;
    w.robot_fails = true;
    QVERIFY(!w.window->connectTo(robot("10.0.0.5", "10.0.0.7")));
    QCOMPARE(w.made, 2);  // the robot, then the simulator
    auto* box = w.window->findChild<QMessageBox*>("connection_error");
    QVERIFY(box != nullptr);
    QVERIFY(box->isVisible());
    QVERIFY2(box->informativeText().contains("no NatNet server answered at 10.0.0.5:1510"),
             qPrintable(box->informativeText()));
    QVERIFY(box->informativeText().contains("embedded simulator"));
    const QImage shot = box->grab().toImage();
    QVERIFY(shot.save(dartcatch::ui_test::artifact_path("connection_error")));
    QVERIFY(dartcatch::ui_test::pixel_stddev(shot) > 5);
    QVERIFY(w.engine().info().simulated);
    QCOMPARE(w.window->connectionSettings().mode, ConnectionSettings::Mode::kSimulator);
    QVERIFY(w.window->logText().contains("connection to robot: cameras 10.0.0.5:1510"));
    // The window is usable: commands reach the new simulator engine.
    w.window->enableDrives();
    w.window->tick();
    QCOMPARE(w.window->stateText(), QString("READY"));
    QVERIFY(w.window->simulatedPlayerGroup()->isEnabled());
    box->close();
  }

  /// The factory runs on a worker thread: the window goes on drawing while a robot takes its
  /// time, says so, and accepts no command (there is no engine meanwhile).
  void theWindowStaysLiveWhileConnectingAndCommandsWait() {
    WindowWithFactory w;
    w.factory_delay_ms = 600;
    bool seen_connecting = false, controls_disabled = false;
    QString state_seen;
    QTimer::singleShot(200, w.window.get(), [&] {
      seen_connecting = w.window->connecting();
      controls_disabled = !w.window->centralWidget()->isEnabled() &&
                          !w.window->findChild<QDockWidget*>("operation")->isEnabled();
      state_seen = w.window->stateText();
      w.window->enableDrives();  // a shortcut that still fires: no engine, nothing happens
      w.window->emergencyStop();
      w.window->tick();
    });
    QElapsedTimer clock;
    clock.start();
    QVERIFY(w.window->connectTo(robot("10.0.0.5", "10.0.0.7")));
    QVERIFY2(clock.elapsed() >= 600, "connectTo returns when the engine is there");
    QVERIFY2(seen_connecting, "the event loop ran while the factory worked");
    QVERIFY(controls_disabled);
    QCOMPARE(state_seen, QString("CONNECTING"));
    QVERIFY(!w.window->connecting());
    QVERIFY(w.window->centralWidget()->isEnabled());
    QVERIFY(w.engine().commands.empty());  // the commands above reached no engine
    QVERIFY(!w.engine().info().simulated);
  }

  /// Tuning applied before a switch goes on in the next engine, with the files it came from
  /// (the next engine's throw logs carry them, not the start's).
  void aConnectionSwitchKeepsTheTuningAndItsTexts() {
    WindowWithFactory w;
    dartcatch::config::LoadedConfig tuned{w.engine().config(), {}};
    tuned.config.motion.limits.v_max *= 0.5;
    tuned.texts["motion.yaml"] = "# tuned in the window\n";
    QVERIFY(w.engine().apply_tuning(tuned).ok());
    QVERIFY(w.window->connectTo(robot("10.0.0.5", "10.0.0.7")));
    QCOMPARE(w.engine().config().motion.limits.v_max, tuned.config.motion.limits.v_max);
    QCOMPARE(w.texts_given, tuned.texts);
    QCOMPARE(w.engine().config_texts(), tuned.texts);
  }

  void theStatusBarShowsTheRecorderAndTheLinks() {
    WindowWithFactory w;
    w.window->tick();
    QCOMPARE(w.status("status_recorder"), QString("recorder off"));  // no log folder
    QVERIFY2(w.status("status_camera").startsWith("camera 360 fps"),
             qPrintable(w.status("status_camera")));
    QVERIFY2(!w.status("status_drives").contains("LOST"), qPrintable(w.status("status_drives")));

    auto e = std::make_unique<FakeEngine>(dartcatch::ui_test::shipped_config());
    FakeEngine* engine = e.get();
    engine->info_.log_folder = "/tmp/throws";
    engine->health.throws_written = 3;
    w.window->setEngine(std::move(e), shipped_defaults());
    QCOMPARE(w.status("status_recorder"), QString("recorder 3 throws · drops 0"));
    QVERIFY(!w.status_style("status_recorder").contains("bold"));
    // Counters are polled (≤ 4 Hz), not read every frame.
    engine->health.throws_written = 4;
    engine->health.frames_dropped = 2;
    engine->health.events_dropped = 1;
    QTRY_COMPARE_WITH_TIMEOUT(w.status("status_recorder"), QString("recorder 4 throws · drops 3"),
                              2000);
    QVERIFY(w.status_style("status_recorder")
                .contains(dartcatch::ui::style::css(dartcatch::ui::style::kWarn)));
    engine->health.state = dartcatch::io::RecorderState::kWriteFailed;
    engine->health.message = "throw_0005.h5: No space left on device";
    QTRY_VERIFY_WITH_TIMEOUT(w.status("status_recorder").contains("No space left on device"), 2000);
    QVERIFY2(w.status("status_recorder").startsWith("recorder write failed: throw_0005.h5"),
             qPrintable(w.status("status_recorder")));
    QVERIFY(w.status_style("status_recorder")
                .contains(dartcatch::ui::style::css(dartcatch::ui::style::kFault)));

    engine->snap.camera_link_ok = false;
    engine->snap.drive_link_ok = false;
    w.window->tick();
    QVERIFY2(w.status("status_camera").contains("LINK LOST"),
             qPrintable(w.status("status_camera")));
    QVERIFY2(w.status("status_drives").contains("LINK LOST"),
             qPrintable(w.status("status_drives")));
    QVERIFY(w.status_style("status_drives")
                .contains(dartcatch::ui::style::css(dartcatch::ui::style::kFault)));
    engine->snap.camera_link_ok = true;
    w.window->tick();
    QVERIFY(!w.status("status_camera").contains("LOST"));
    QVERIFY(w.status_style("status_camera").isEmpty());
  }
};

dartcatch::ui_test::Register<ConnectionTest> reg;

}  // namespace

#include "connection_test.moc"
