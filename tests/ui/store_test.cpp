// The thin UI's parts (issue 15 item 4): the signal store (live telemetry and the log loader give
// the same series for the same data; retention is explicit), the presenter (which commands are
// enabled per state comes from the catch supervisor's rules, drive states from cia402), the
// shared plot widget (used by the live and the replay plots; decimation keeps the peaks), and the
// cable tangent points of the scene from the kinematics' cable geometry.
#include <QPushButton>
#include <QTest>
#include <cmath>
#include <numbers>

#include "fake_engine.hpp"
#include "model/cable_robot.hpp"
#include "runtime/catch_supervisor.hpp"
#include "ui/main_window.hpp"
#include "ui/operator_presenter.hpp"
#include "ui/plot_panel.hpp"
#include "ui/replay_plots.hpp"
#include "ui/replay_window.hpp"
#include "ui/scene.hpp"
#include "ui/signal_plot.hpp"
#include "ui/signal_store.hpp"
#include "ui_test.hpp"

namespace {

namespace ui = dartcatch::ui;
namespace rt = dartcatch::runtime;
using rt::CatchState;
using rt::OperatorCommand;
using rt::StopPhase;

// Test data: n telemetry samples of a moving board at 1 kHz.
std::vector<rt::TelemetrySample> telemetry(int n) {
  std::vector<rt::TelemetrySample> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto& s = v[std::size_t(i)];
    s.time = 0.5 + 1e-3 * i;
    s.setpoint = dartcatch::Pose(0.1 * std::sin(s.time), -0.05 * s.time, 0.3 * std::cos(s.time));
    s.pose = s.setpoint + dartcatch::Pose(1e-4 * std::sin(40 * s.time), 2e-5, -1e-3);
    s.error = s.pose - s.setpoint;
    for (int k = 0; k < 6; ++k) {
      s.cable_force[k] = 60 + 30 * std::sin(3 * s.time + k);
      s.motor_torque[k] = 0.02 * s.cable_force[k];
    }
    s.frame_displacement = 1e-5 * std::sin(2 * std::numbers::pi * 6 * s.time);
  }
  return v;
}

// The same cycles as a throw log holds them.
std::vector<dartcatch::io::CycleSample> as_log_cycles(const std::vector<rt::TelemetrySample>& t) {
  std::vector<dartcatch::io::CycleSample> cycles(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    auto& c = cycles[i];
    c.time = t[i].time;
    for (int k = 0; k < 3; ++k) {
      c.shaped_pose[std::size_t(k)] = t[i].setpoint[k];
      c.measured_pose[std::size_t(k)] = t[i].pose[k];
    }
    for (int k = 0; k < 6; ++k) {
      c.force_setpoint[std::size_t(k)] = t[i].cable_force[k];
      c.motor_torque[std::size_t(k)] = t[i].motor_torque[k];
    }
    c.frame_displacement = t[i].frame_displacement;
  }
  return cycles;
}

class StoreTest : public QObject {
  Q_OBJECT

 private slots:
  void liveTelemetryAndTheLogLoaderGiveTheSameSeries() {
    const auto samples = telemetry(2500);
    ui::SignalStore live(0), replay(0);
    ui::append_telemetry(live, samples);
    ui::append_cycles(replay, as_log_cycles(samples));
    int compared = 0;
    for (const ui::SignalSeries& r : replay.all()) {
      const ui::SignalSeries* l = live.find(r.name);
      QVERIFY2(l != nullptr, r.name.c_str());
      QCOMPARE(l->size(), std::size_t(2500));
      QVERIFY2(l->t == r.t, r.name.c_str());
      QVERIFY2(l->v == r.v, r.name.c_str());  // bit for bit
      ++compared;
    }
    QCOMPARE(compared, 22);  // x_d … φ_est, e_x … e_φ, τ1…τ6, T1…T6, frame
    QCOMPARE(live.find("x_d")->t.front(), std::int64_t(500'000'000));  // int64 ns
    QCOMPARE(live.find("e_y")->v[10], samples[10].pose[1] - samples[10].setpoint[1]);
    QVERIFY(live.find("x_p") != nullptr);  // telemetry also carries the prediction
  }

  void retentionIsExplicitAndKeepsTheNewest() {
    ui::SignalStore s(100);
    const int id = s.signal("a");
    for (int i = 0; i < 250; ++i) s.push(id, i * 1000, double(i));
    QCOMPARE(s.series(id).size(), std::size_t(100));
    QCOMPARE(s.series(id).v.front(), 150.0);
    QCOMPARE(s.begin_ns(), std::int64_t(150'000));
    QCOMPARE(s.end_ns(), std::int64_t(249'000));
    s.push(id, 0, -1.0);  // older than the newest: ignored
    QCOMPARE(s.series(id).v.back(), 249.0);
    QCOMPARE(s.series(id).value_at(200'500), 200.0);
    QVERIFY(std::isnan(s.series(id).value_at(1000)));  // before the first kept
    s.clear();
    QCOMPARE(s.series(id).size(), std::size_t(0));
    QCOMPARE(s.signal("a"), id);  // the signals stay
  }

  void commandStatesComeFromTheSupervisorsRules() {
    const rt::CatchParams& p = dartcatch::ui_test::shipped_config().runtime;
    // Rules of catch_supervisor.cpp the window did not know before: disarm while catching or
    // holding (→ returning), disable while enabling, no disable during the controlled stop.
    QVERIFY(ui::supervisor_accepts(p, OperatorCommand::kDisarm, CatchState::kCatching));
    QVERIFY(ui::supervisor_accepts(p, OperatorCommand::kDisarm, CatchState::kHold));
    QVERIFY(ui::supervisor_accepts(p, OperatorCommand::kDisable, CatchState::kEnabling));
    QVERIFY(!ui::supervisor_accepts(p, OperatorCommand::kDisable, CatchState::kFault,
                                    StopPhase::kDecelerating));
    QVERIFY(ui::supervisor_accepts(p, OperatorCommand::kDisable, CatchState::kFault,
                                   StopPhase::kDrivesOff));
    for (int k = 0; k < rt::kNumCatchStates; ++k) {
      const auto s = static_cast<CatchState>(k);
      rt::Snapshot snap;
      snap.state = s;
      snap.stop_phase = s == CatchState::kFault ? StopPhase::kDrivesOff : StopPhase::kNone;
      const ui::CommandStates c = ui::command_states(p, snap, true, true);
      // Against a supervisor of its own in that state (the engine's rules, not the UI's).
      rt::CatchSupervisor sup(p);
      sup.force_state(s == CatchState::kFault ? CatchState::kDisabled : s);
      const char* why = "";
      const dartcatch::model::TargetArea t20{dartcatch::model::Ring::kTriple, 20};
      if (s == CatchState::kFault) (void)sup.command(OperatorCommand::kEmergencyStop, t20, &why);
      QCOMPARE(sup.state(), s);
      auto accepts = [&](OperatorCommand cmd) {
        rt::CatchSupervisor copy = sup;
        return copy.command(cmd, t20, &why) != rt::CommandResult::Kind::kRefused;
      };
      QCOMPARE(c.enable, accepts(OperatorCommand::kEnable));
      QCOMPARE(c.disable, accepts(OperatorCommand::kDisable));
      QCOMPARE(c.disarm, accepts(OperatorCommand::kDisarm));
      QCOMPARE(c.reset_fault, accepts(OperatorCommand::kResetFault));
      QCOMPARE(c.arm, s == CatchState::kReady && accepts(OperatorCommand::kArm));
      QVERIFY(c.emergency_stop);
      QCOMPARE(c.throw_now, s == CatchState::kReady || s == CatchState::kArmed);
      QVERIFY(!ui::command_states(p, snap, false, true).throw_now);  // a robot: no player
    }
  }

  void theWindowsButtonsFollowThePresenter() {
    auto e = std::make_unique<dartcatch::ui_test::FakeEngine>(dartcatch::ui_test::shipped_config());
    auto* engine = e.get();
    ui::MainWindow w(
        std::move(e),
        dartcatch::config::load_config_with_texts(DARTCATCH_SOURCE_DIR "/resources/config").texts);
    auto button = [&](const QString& text) {
      for (QPushButton* b : w.findChildren<QPushButton*>()) {
        if (b->text().startsWith(text)) return b;
      }
      return static_cast<QPushButton*>(nullptr);
    };
    engine->snap.state = CatchState::kCatching;
    w.tick();
    QVERIFY(button("Disarm")->isEnabled());  // the supervisor's rule: catching → returning
    QVERIFY(!button("Enable")->isEnabled());
    engine->snap.state = CatchState::kFault;
    engine->snap.stop_phase = StopPhase::kDecelerating;
    w.tick();
    QVERIFY(!button("Disable")->isEnabled());  // not during the controlled stop
    QVERIFY(button("Reset fault")->isEnabled());
    engine->snap.stop_phase = StopPhase::kDrivesOff;
    w.tick();
    QVERIFY(button("Disable")->isEnabled());
    QCOMPARE(w.presenter().commands(false),
             ui::command_states(w.presenter().config().runtime, engine->snap, true, false));
  }

  void driveStatesAreDecodedByCia402() {
    rt::Snapshot snap;
    snap.statusword = {0x0237, 0x0250, 0x0231, 0x0233, 0x0217, 0x0208};
    const auto names = ui::drive_state_names(snap);
    QCOMPARE(QString(names[0]), QString("OE"));
    QCOMPARE(QString(names[1]), QString("SOD"));
    QCOMPARE(QString(names[2]), QString("RTSO"));
    QCOMPARE(QString(names[3]), QString("SO"));
    QCOMPARE(QString(names[4]), QString("QS"));
  }

  void livePlotsAndReplayPlotsAreTheOneWidget() {
    ui::PlotPanel live(5000);
    QVERIFY(live.findChild<ui::SignalPlot*>() == live.plot());
    ui::ReplayPlots replay;
    QCOMPARE(int(replay.findChildren<ui::SignalPlot*>().size()), 1);
  }

  void theSharedPlotKeepsPeaksAndConvertsUnits() {
    ui::SignalStore store;
    const int id = store.signal("x");
    for (int i = 0; i < 100000; ++i) {  // 10 s at 10 kHz, one spike
      store.push(id, std::int64_t(i) * 100'000, i == 61234 ? 0.05 : 0.001 * std::sin(i * 1e-3));
    }
    ui::SignalPlot plot;
    plot.resize(900, 300);
    plot.setStore(&store);
    plot.setRange(0.0, 10.0);
    plot.setCharts({{"test", "x [mm]", {}, {{"x", "x", 1e3, Qt::white}}}});
    plot.show();
    QVERIFY(QTest::qWaitForWindowExposed(&plot));
    plot.refresh();
    const int n = plot.pointCount(0, 0);
    QVERIFY2(n > 100 && n <= 1400, qPrintable(QString::number(n)));
    QCOMPARE(plot.valueAt(0, 0, 6.1234), 50.0);  // [mm]
    // The spike survives the reduction.
    auto* view = plot.chartView(0);
    QVERIFY(view != nullptr);
    plot.setRange(6.0, 6.3);
    plot.refresh();
    QVERIFY(plot.pointCount(0, 0) > 0);
  }

  void cableTangentPointsComeFromTheCableGeometry() {
    const auto& cfg = dartcatch::ui_test::shipped_config();
    const dartcatch::model::CableRobot robot(cfg.robot);
    for (const dartcatch::Pose& x : {dartcatch::Pose(0, 0, 0), dartcatch::Pose(0.08, -0.05, 0.4),
                                     dartcatch::Pose(-0.1, 0.12, -0.6)}) {
      ui::SceneFrame s;
      ui::set_cable_geometry(s, cfg.robot, cfg.board.surface_z, x);
      for (int i = 0; i < 6; ++i) {
        const dartcatch::Vec2 b = s.attach[std::size_t(i)].head<2>() - x.head<2>();
        const dartcatch::Vec2 a = cfg.robot.cables[std::size_t(i)].anchor - x.head<2>();
        const dartcatch::model::CableGeometry g = robot.cable_geometry(i, x);
        QVERIFY(std::abs(b.norm() - cfg.robot.disk_radius) < 1e-12);  // on the drum
        QVERIFY(std::abs((a - b).dot(b)) < 1e-12);                    // the cable is tangent
        QVERIFY(std::abs((a - b).norm() - g.planar) < 1e-12);         // its free length
        // On the side of the winding sense s (Eq. 2.4): sign(B − C × A − C) = s.
        const double side = b.x() * a.y() - b.y() * a.x();
        QVERIFY(side * cfg.robot.cables[std::size_t(i)].wrap > 0);
      }
    }
  }
};

dartcatch::ui_test::Register<StoreTest> reg;

}  // namespace

#include "store_test.moc"
