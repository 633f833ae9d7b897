// The window against the real embedded simulator (issue 8 "Tests": "arming and throwing in the
// simulator ends in a hit shown in the window"; issue 19 "click T20, Space, T catches and logs
// the dart"): runtime::make_simulated_engine with its clock-paced control and tracking threads,
// not the scripted FakeEngine. The test clicks T20 in the picker, presses Space (arm) and T
// (throw) with the keyboard focus left on the picker, as an operator does, waits for the window
// to show the result and for its throw file, then saves a screenshot of the window after the hit.
// Waits are generous (the machine is shared); only the outcome is checked, never a timing.
#include <QApplication>
#include <QElapsedTimer>
#include <QGroupBox>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QTemporaryDir>
#include <QTest>
#include <cstdio>

#include "io/log/throw_log.hpp"
#include "runtime/engine_api.hpp"
#include "support/engine_wait.hpp"
#include "ui/board_view_3d.hpp"
#include "ui/board_views.hpp"
#include "ui/main_window.hpp"
#include "ui/plot_panel.hpp"
#include "ui/seen_impact_panel.hpp"
#include "ui/target_picker.hpp"
#include "ui/turn_panel.hpp"
#include "ui_test.hpp"

using dartcatch::model::Ring;
using dartcatch::model::TargetArea;
using dartcatch::runtime::CatchState;

namespace {

/// The shipped configuration for real threads on a loaded machine (tests/support/engine_wait.hpp).
dartcatch::config::Config loaded_machine_config() {
  return dartcatch::test::for_shared_machine(dartcatch::ui_test::shipped_config());
}

/// Simulator seed of this test: with it the amateur's first throw at T20 is caught on T20 (the
/// closed loop hits 99.7 % of such throws, docs/benchmarks.md; the seed makes it repeatable).
constexpr std::uint64_t kSeed = 5;

QPushButton* button(const QWidget* w, const QString& text) {
  for (QPushButton* b : w->findChildren<QPushButton*>()) {
    if (b->text().startsWith(text)) return b;
  }
  return nullptr;
}

/// The window on a started simulated engine of seed kSeed (throw logs into `log_folder` unless
/// empty), 1600 × 980, shown and activated.
std::unique_ptr<dartcatch::ui::MainWindow> sim_window(const std::string& log_folder) {
  dartcatch::runtime::SimulatedEngineOptions options;
  options.seed = kSeed;
  options.log_folder = log_folder;
  options.config_texts =
      dartcatch::config::load_config_with_texts(DARTCATCH_SOURCE_DIR "/resources/config").texts;
  auto engine = dartcatch::runtime::make_simulated_engine(loaded_machine_config(), options);
  engine->start();
  auto window =
      std::make_unique<dartcatch::ui::MainWindow>(std::move(engine), options.config_texts);
  window->resize(1600, 980);
  window->show();
  window->activateWindow();
  return window;
}

class SimEngineTest : public QObject {
  Q_OBJECT

 private slots:
  void armingAndThrowingInTheSimulatorEndsInAHitShownInTheWindow() {
    QTemporaryDir logs;
    const auto w = sim_window(logs.path().toStdString());
    dartcatch::ui::MainWindow& window = *w;
    // The keyboard focus: the operator's window is the active one.
    QVERIFY(QTest::qWaitForWindowExposed(&window) && QTest::qWaitForWindowActive(&window));
    QVERIFY(window.engine().info().simulated);

    // The simulated engine enables its drives at start: READY within a few seconds.
    QTRY_VERIFY2_WITH_TIMEOUT(window.stateText() == "READY",
                              qPrintable(window.stateText() + ": " + window.reasonText()), 20000);
    QPushButton* arm = button(&window, "Arm");
    QPushButton* throw_button = button(&window, "Throw");
    QVERIFY(arm && throw_button);
    QVERIFY(!arm->isEnabled());  // no target yet

    // Click T20 on the picker, as the operator does.
    const TargetArea t20{Ring::kTriple, 20};
    auto* picker = window.picker();
    QTest::mouseClick(picker, Qt::LeftButton, {},
                      picker->to_widget(picker->board().target_position(t20)).toPoint());
    QVERIFY(picker->target() == t20);
    QTRY_VERIFY_WITH_TIMEOUT(arm->isEnabled(), 2000);
    QVERIFY(picker->hasFocus());  // the click left the keyboard focus on the picker
    QTest::keyClick(picker, Qt::Key_Space);
    QTRY_VERIFY2_WITH_TIMEOUT(window.stateText() == "ARMED",
                              qPrintable(window.stateText() + ": " + window.reasonText()), 5000);
    QVERIFY(window.lastSnapshot().target_set && window.lastSnapshot().target == t20);

    QVERIFY(throw_button->isEnabled());
    // Throw: T. Should the engine refuse (seen once in about a dozen runs of the whole suite on
    // a loaded machine, probably the camera watchdog's fault above; the reason is printed now),
    // the operator presses T again — for at most 10 s.
    QElapsedTimer since_first_click;
    since_first_click.start();
    while (true) {
      const int refused_before = window.logText().count("throw refused");
      QTest::keyClick(picker, Qt::Key_T);
      QVERIFY2(picker->typed().isEmpty(), qPrintable(picker->typed()));  // not typed: thrown
      if (window.logText().count("throw refused") == refused_before) break;
      const QStringList lines = window.logText().split('\n');
      std::printf("throw refused, clicking again: %s\n",
                  qPrintable(lines.filter("throw refused").last()));
      QVERIFY2(since_first_click.elapsed() < 10000, qPrintable(window.logText()));
      QTest::qWait(500);
    }

    // Release, flight, catch, hold: the result appears in the window.
    QTRY_VERIFY_WITH_TIMEOUT(window.lastSnapshot().throws >= 1, 20000);
    QTRY_VERIFY_WITH_TIMEOUT(window.lastThrowText().contains("#1"), 2000);
    const QString text = window.lastThrowText();
    const auto& result = window.lastSnapshot().last_throw;
    std::printf("throw #1: target %s, hit %s, miss %.1f mm; window: %s\n",
                dartcatch::model::to_string(result.target).c_str(),
                dartcatch::model::to_string(result.area).c_str(), result.miss_distance * 1e3,
                qPrintable(text));
    QVERIFY2(text.contains("target <b>T20</b>"), qPrintable(text));
    QVERIFY2(text.contains("T20 ✔"), qPrintable(text));  // hit: the area and the tick
    QVERIFY2(text.contains(" mm"), qPrintable(text));
    auto* session = window.findChild<QLabel*>("session");
    QVERIFY(session != nullptr);
    QTRY_COMPARE_WITH_TIMEOUT(session->text(), QString("session: 1 / 1 hits"), 2000);
    QVERIFY2(window.logText().contains("throw #1: target T20, hit T20"),
             qPrintable(window.logText()));
    QCOMPARE(window.stateText() == "FAULT", false);
    // What the cameras saw of the stuck dart (issue 17 item 3): the real engine's seen impact,
    // on the board, next to its prediction, and the session offset from this one throw.
    QVERIFY2(result.seen_frames > 0 && result.seen_minus_predicted.allFinite(),
             qPrintable(QString("seen frames %1").arg(result.seen_frames)));
    QVERIFY2(result.seen_minus_predicted.norm() < 0.002,  // the engine sees its own catch
             qPrintable(
                 QString("seen − predicted %1 mm").arg(result.seen_minus_predicted.norm() * 1e3)));
    auto* seen = window.seenImpact();
    QTRY_VERIFY_WITH_TIMEOUT(seen->lastText().contains("#1") && seen->lastText().contains("seen"),
                             2000);
    QVERIFY2(seen->sessionText().contains("over 1 throw"), qPrintable(seen->sessionText()));
    QCOMPARE(seen->scatter()->pointCount(), std::size_t(1));
    QVERIFY(!seen->applyButton()->isEnabled());  // one throw is not a session offset
    std::printf("seen impact: %s | %s\n", qPrintable(seen->lastText()),
                qPrintable(seen->sessionText()));
    // … and logged: the episode's throw file, with the simulation's outcome.
    const std::filesystem::path file = logs.filePath("throw_0001.h5").toStdString();
    QTRY_VERIFY_WITH_TIMEOUT(
        std::filesystem::exists(file) && window.engine().recorder_health().throws_written >= 1,
        20000);
    const dartcatch::io::ThrowLog log = dartcatch::io::read_throw_log(file);
    QVERIFY(log.has_outcome && log.outcome.truth == 1 && log.outcome.has_impact == 1);
    QVERIFY(log.header.target == t20 && log.outcome.area == t20);

    // A screenshot of the window after the hit, checked not to be blank.
    QTest::qWait(300);  // a few frames of the 3D view with the dart in the board
    const QImage shot =
        dartcatch::ui::grab_with_3d_views(&window);  // a plain grab lacks the GL window
    QVERIFY(shot.save(dartcatch::ui_test::artifact_path("main_window_sim_hit")));
    QVERIFY(dartcatch::ui_test::pixel_stddev(shot) > 10);
    QVERIFY(dartcatch::ui_test::distinct_colors(shot) > 100);
    const QImage view = window.grabBoardView();
    QVERIFY(view.save(dartcatch::ui_test::artifact_path("board_view_sim_hit")));
    QVERIFY(dartcatch::ui_test::pixel_stddev(view) > 5);
    // Every live plot has data from the real engine's telemetry (none is left empty).
    auto* plots = window.plots();
    for (int chart = 0; chart < plots->chartCount(); ++chart) {
      plots->showChart(chart);
      plots->refresh();
      QVERIFY2(plots->pointCount(chart, 0) > 0,
               qPrintable(QString("chart %1 is empty").arg(chart)));
      QTest::qWait(30);  // Qt Charts lays a changed axis out on the next event loop pass
      const QImage img = plots->grab().toImage();
      QVERIFY(img.save(dartcatch::ui_test::artifact_path(QString("plots_sim_%1").arg(chart))));
    }
  }

  /// Issue 19: "a checkout turn runs in the window end to end". 170 on the turn panel, Play,
  /// then T for each dart, as the operator does: the window arms each dart's target with the
  /// engine's stay-armed on, the simulated player throws at it, the panel keeps the score. Each
  /// throw is checked against the target the panel had planned for it when it was thrown (a
  /// dart the catch misses re-plans the rest of the turn: then a 170 is not checked out, and
  /// the test says so instead of failing).
  void aCheckoutTurnRunsInTheWindowEndToEnd() {
    const auto w = sim_window({});
    dartcatch::ui::MainWindow& window = *w;
    QVERIFY(QTest::qWaitForWindowExposed(&window) && QTest::qWaitForWindowActive(&window));
    QTRY_VERIFY2_WITH_TIMEOUT(window.stateText() == "READY",
                              qPrintable(window.stateText() + ": " + window.reasonText()), 20000);
    auto* turn = window.findChild<dartcatch::ui::TurnPanel*>();
    QVERIFY(turn);
    turn->setRemaining(170);
    QVERIFY2(turn->proposalText().contains("T20 T20 BULL"), qPrintable(turn->proposalText()));
    QTRY_VERIFY_WITH_TIMEOUT(turn->playButton()->isEnabled(), 2000);
    QTest::mouseClick(turn->playButton(), Qt::LeftButton);
    QVERIFY(turn->active());
    int hits = 0;
    for (int dart = 1; turn->active(); ++dart) {
      QVERIFY(dart <= 3);
      const TargetArea planned = *turn->nextTarget();
      // Armed on this dart's target (the engine re-arms at home, the window retargets).
      QTRY_VERIFY2_WITH_TIMEOUT(
          window.lastSnapshot().state == CatchState::kArmed &&
              window.lastSnapshot().target == planned && window.lastSnapshot().stay_armed,
          qPrintable(window.stateText() + " " + window.logText().right(400)), 20000);
      const int before = window.lastSnapshot().throws;
      // T, again while the player still pulls the last dart out of the board (refused: "still
      // in the board"), for at most 10 s.
      QElapsedTimer since;
      since.start();
      while (true) {
        const int refused_before = window.logText().count("throw refused");
        QTest::keyClick(&window, Qt::Key_T);
        if (window.logText().count("throw refused") == refused_before) break;
        QVERIFY2(since.elapsed() < 10000, qPrintable(window.logText().right(600)));
        QTest::qWait(300);
      }
      QTRY_VERIFY_WITH_TIMEOUT(window.lastSnapshot().throws > before, 20000);
      const auto& r = window.lastSnapshot().last_throw;
      QVERIFY(r.armed);
      QVERIFY2(r.target == planned, dartcatch::model::to_string(r.target).c_str());
      hits += r.area == planned ? 1 : 0;
      std::printf("turn dart %d: planned %s, hit %s\n", dart,
                  dartcatch::model::to_string(planned).c_str(),
                  dartcatch::model::to_string(r.area).c_str());
      QTRY_VERIFY_WITH_TIMEOUT(turn->resultText().contains(QString("dart %1:").arg(dart)), 2000);
    }
    std::printf("turn: %s\n", qPrintable(turn->resultText()));
    if (hits == 3) {
      QVERIFY2(turn->resultText().contains("CHECKED OUT 170"), qPrintable(turn->resultText()));
    } else {
      std::printf("a dart missed its area (%d of 3 hit): the turn was re-planned\n", hits);
    }
    // The turn is over: stay armed off, the board not armed for a fourth dart.
    QTRY_VERIFY_WITH_TIMEOUT(!window.lastSnapshot().stay_armed, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(window.lastSnapshot().state == CatchState::kReady, 20000);
    QVERIFY(dartcatch::ui::grab_with_3d_views(&window).save(
        dartcatch::ui_test::artifact_path("main_window_sim_turn")));
  }

  /// The application's own factory (make_robot_engine) against a camera server that does not
  /// exist: after natnet.yaml's connect timeout an error dialog names the server, and the window
  /// goes on with a real simulated engine that commands reach.
  void aRobotThatDoesNotAnswerIsAnErrorDialogOverAUsableSimulator() {
    dartcatch::config::Config cfg = loaded_machine_config();
    cfg.natnet.connect_timeout = 0.5;  // the test need not wait the shipped 2 s
    cfg.drive_bus.local_port = 0;      // ephemeral: another test may hold drives.yaml's 3403
    dartcatch::runtime::SimulatedEngineOptions sim;
    sim.seed = kSeed;
    dartcatch::ui::MainWindowOptions o;
    o.engine_factory = dartcatch::ui::make_engine_factory(sim);
    auto texts =
        dartcatch::config::load_config_with_texts(DARTCATCH_SOURCE_DIR "/resources/config").texts;
    dartcatch::ui::ConnectionSettings start = dartcatch::ui::ConnectionSettings::defaults(cfg);
    dartcatch::ui::MainWindow window(o.engine_factory(start, {cfg, texts}), std::move(texts), o);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    // Nobody answers NatNet on 127.0.0.1:9 (discard) — unicast, so no multicast join either.
    dartcatch::ui::ConnectionSettings robot = start;
    robot.mode = dartcatch::ui::ConnectionSettings::Mode::kRobot;
    robot.camera = {"127.0.0.1", 9};
    robot.camera_multicast = false;
    robot.drives = {"127.0.0.1", 9};
    QVERIFY(!window.connectTo(robot));
    auto* box = window.findChild<QMessageBox*>("connection_error");
    QVERIFY(box != nullptr && box->isVisible());
    std::printf("connection error shown: %s\n", qPrintable(box->informativeText()));
    QVERIFY2(box->informativeText().contains("127.0.0.1:9"), qPrintable(box->informativeText()));
    QVERIFY(window.engine().info().simulated);
    QVERIFY(window.simulatedPlayerGroup()->isEnabled());
    QTRY_VERIFY2_WITH_TIMEOUT(window.stateText() == "READY",
                              qPrintable(window.stateText() + ": " + window.reasonText()), 20000);
    box->close();
  }
};

dartcatch::ui_test::Register<SimEngineTest> reg;

}  // namespace

#include "sim_engine_test.moc"
