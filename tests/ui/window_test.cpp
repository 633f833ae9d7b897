// MainWindow against a scripted engine: clicking an area and arming sets the engine's target,
// Esc stops from anywhere, a throw's result is shown, buttons follow the state machine, invalid
// tuning values are refused with the parser's message, a change outside a safe state is queued
// ("pending"), the 2D fallback without OpenGL, live plots, screenshots.
#include <QApplication>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>
#include <QTimer>
#include <algorithm>
#include <cmath>

#include "fake_engine.hpp"
#include "model/checkout.hpp"
#include "ui/board_view_3d.hpp"
#include "ui/dialogs.hpp"
#include "ui/main_window.hpp"
#include "ui/plot_panel.hpp"
#include "ui/seen_impact_panel.hpp"
#include "ui/target_picker.hpp"
#include "ui/tuning_panel.hpp"
#include "ui/turn_panel.hpp"
#include "ui_test.hpp"

using dartcatch::model::Ring;
using dartcatch::model::TargetArea;
using dartcatch::ui::MainWindow;
using dartcatch::ui_test::FakeEngine;

namespace {

struct Fixture {
  FakeEngine* engine = nullptr;
  std::unique_ptr<MainWindow> window;

  explicit Fixture(dartcatch::ui::MainWindowOptions options = {}) {
    auto e = std::make_unique<FakeEngine>(dartcatch::ui_test::shipped_config());
    engine = e.get();
    auto texts =
        dartcatch::config::load_config_with_texts(DARTCATCH_SOURCE_DIR "/resources/config").texts;
    window = std::make_unique<MainWindow>(std::move(e), std::move(texts), options);
    window->resize(1600, 980);
    window->show();
    [[maybe_unused]] const bool exposed = QTest::qWaitForWindowExposed(window.get());
    // Shortcuts need an active window (no window manager under xvfb: activate it ourselves).
    QApplication::setActiveWindow(window.get());
    window->activateWindow();
    [[maybe_unused]] const bool active = QTest::qWaitForWindowActive(window.get());
    window->tick();
  }
  bool sent(const std::string& command) const {
    return std::find(engine->commands.begin(), engine->commands.end(), command) !=
           engine->commands.end();
  }
  QPushButton* button(const QString& text) const {
    for (QPushButton* b : window->findChildren<QPushButton*>()) {
      if (b->text().startsWith(text)) return b;
    }
    return nullptr;
  }
  void click_area(const TargetArea& a) const {
    auto* p = window->picker();
    QTest::mouseClick(p, Qt::LeftButton, {}, p->to_widget(p->board().target_position(a)).toPoint());
  }
};

// Telemetry as the engine would send it (test data): a 1 kHz step response with decaying ring.
std::vector<dartcatch::runtime::TelemetrySample> step_telemetry(double t0, int n) {
  std::vector<dartcatch::runtime::TelemetrySample> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto& s = v[std::size_t(i)];
    s.time = t0 + 1e-3 * i;
    const double u = 1.0 - std::exp(-s.time * 6.0) * std::cos(2 * 3.14159 * 6.0 * s.time);
    s.setpoint = dartcatch::Pose(0.1, -0.05, 0.5) * std::min(1.0, s.time / 0.4);
    s.pose = dartcatch::Pose(0.1, -0.05, 0.5) * u;
    s.error = s.pose - s.setpoint;
    for (int k = 0; k < 6; ++k) {
      s.cable_force[k] = 50 + 40 * std::sin(3 * s.time + k);
      s.motor_torque[k] = s.cable_force[k] * 0.02;
    }
    s.frame_displacement = 0.0005 * std::exp(-s.time) * std::sin(2 * 3.14159 * 6 * s.time);
    s.impact_valid = std::fmod(s.time, 2.0) > 1.0 && std::fmod(s.time, 2.0) < 1.35;
    s.predicted_impact = dartcatch::Vec2(0.02 + 0.01 * (s.time - 1.0), 0.1);
  }
  return v;
}

class WindowTest : public QObject {
  Q_OBJECT

 private slots:
  void clickingAnAreaAndArmingSetsTheEngineTarget() {
    Fixture f;
    QCOMPARE(f.window->stateText(), QString("DISABLED"));
    QVERIFY(!f.button("Arm")->isEnabled());
    QTest::mouseClick(f.button("Enable"), Qt::LeftButton);
    f.window->tick();
    QCOMPARE(f.window->stateText(), QString("READY"));
    QVERIFY(!f.button("Arm")->isEnabled());  // no target yet
    f.click_area(TargetArea{Ring::kTriple, 20});
    f.window->tick();
    QVERIFY(f.button("Arm")->isEnabled());
    QTest::mouseClick(f.button("Arm"), Qt::LeftButton);
    f.window->tick();
    QVERIFY(f.sent("arm T20"));
    QVERIFY(f.engine->snap.target == (TargetArea{Ring::kTriple, 20}));
    QCOMPARE(f.window->stateText(), QString("ARMED"));
    // A new click while armed re-arms on the new area.
    f.click_area(TargetArea{Ring::kDouble, 3});
    f.window->tick();
    QVERIFY(f.engine->snap.target == (TargetArea{Ring::kDouble, 3}));
    QCOMPARE(f.window->stateText(), QString("ARMED"));
  }

  void spaceArmsAndDisarms() {
    Fixture f;
    f.window->enableDrives();
    f.window->tick();
    f.click_area(TargetArea{Ring::kBull, 0});
    f.window->setFocus();
    QTest::keyClick(f.window.get(), Qt::Key_Space);
    f.window->tick();
    QVERIFY(f.sent("arm BULL"));
    QTest::keyClick(f.window.get(), Qt::Key_Space);
    f.window->tick();
    QVERIFY(f.sent("disarm"));
    QCOMPARE(f.window->stateText(), QString("READY"));
  }

  void escapeStopsFromAnyWidget() {
    Fixture f;
    f.window->enableDrives();
    f.window->tick();
    auto* edit = f.window->tuning()->findChild<QLineEdit*>("motion.limits.v_max");
    QVERIFY(edit);
    edit->setFocus();
    QTest::keyClick(edit, Qt::Key_Escape);
    QVERIFY(f.sent("emergency_stop"));
    f.window->tick();
    QCOMPARE(f.window->stateText(), QString("FAULT"));
    QVERIFY2(f.window->reasonText().contains("operator emergency stop"),
             qPrintable(f.window->reasonText()));
    QVERIFY(f.button("Reset fault")->isEnabled());
    QVERIFY(f.button("EMERGENCY")->isEnabled());
    // Also with the focus in the picker (its keyboard entry must not swallow Esc).
    f.window->picker()->setFocus();
    f.engine->commands.clear();
    QTest::keyClick(f.window->picker(), Qt::Key_Escape);
    QVERIFY(f.sent("emergency_stop"));
  }

  // A dialog of the application open: Esc typed into it and the main window's E-stop button
  // both stop (a modal dialog would shadow the shortcut and block the button).
  void theEmergencyStopWorksWhileADialogIsOpen() {
    Fixture f;
    f.window->enableDrives();
    f.window->tick();
    auto* stop = f.window->findChild<QPushButton*>("estop");
    QVERIFY(stop);
    bool clicked_while_open = false, esc_while_open = false, still_open_after_esc = false;
    QDialog dialog(f.window.get());
    dialog.setWindowTitle("any dialog");
    QTimer::singleShot(50, [&] {
      QVERIFY(dialog.isVisible());
      QTest::keyClick(&dialog, Qt::Key_Escape);
      esc_while_open = f.sent("emergency_stop");
      still_open_after_esc = dialog.isVisible();
      f.engine->commands.clear();
      QTest::mouseClick(stop, Qt::LeftButton);
      clicked_while_open = f.sent("emergency_stop");
      dialog.reject();
    });
    (void)dartcatch::ui::exec_without_blocking(dialog);
    QVERIFY(esc_while_open);
    QVERIFY(still_open_after_esc);  // Esc stops the robot; it does not also cancel the dialog
    QVERIFY(clicked_while_open);
  }

  // Closing the window while armed asks first; Cancel keeps it open and the robot armed.
  void closingWhileArmedAsksFirst() {
    Fixture f;
    f.window->enableDrives();
    f.window->tick();
    f.engine->snap.state = dartcatch::runtime::CatchState::kArmed;
    f.window->tick();
    bool asked = false;
    QTimer::singleShot(50, [&] {
      auto* box = f.window->findChild<QMessageBox*>("close_armed");
      asked = box != nullptr && box->isVisible();
      if (box) box->button(QMessageBox::Cancel)->click();
    });
    QVERIFY(!f.window->close());
    QVERIFY(asked);
    QVERIFY(f.window->isVisible());
    f.engine->snap.state = dartcatch::runtime::CatchState::kReady;  // at rest: no question
    f.window->tick();
    QVERIFY(f.window->close());
  }

  void heartbeatsWhileTheWindowRuns() {
    Fixture f;
    const int before = f.engine->heartbeats;
    QTest::qWait(200);  // the 60 Hz frame timer
    QVERIFY2(f.engine->heartbeats > before + 3, qPrintable(QString::number(f.engine->heartbeats)));
  }

  void armAndThrowShowsTheHit() {
    Fixture f;
    f.window->enableDrives();
    f.window->tick();
    f.click_area(TargetArea{Ring::kTriple, 19});
    f.window->arm();
    f.window->tick();
    f.window->setFocus();
    QTest::keyClick(f.window.get(), Qt::Key_T);
    QVERIFY(f.sent("throw_now"));
    f.window->tick();
    const QString text = f.window->lastThrowText();
    QVERIFY2(text.contains("T19") && text.contains("✔") && text.contains("4.2 mm"),
             qPrintable(text));
    QVERIFY(f.window->logText().contains("throw #1: target T19, hit T19"));
    // A miss is shown as such.
    f.engine->throw_hits = TargetArea{Ring::kOuterSingle, 3};
    f.window->throwNow();
    f.window->tick();
    QVERIFY2(f.window->lastThrowText().contains("SO3") && f.window->lastThrowText().contains("✘"),
             qPrintable(f.window->lastThrowText()));
  }

  void clickSpaceTThrowsWithThePickerFocused() {
    // Issue 19: the operator's flow — a click on T20, Space arms, T throws — with the keyboard
    // focus left on the picker by the click.
    Fixture f;
    f.window->enableDrives();
    f.window->tick();
    f.click_area(TargetArea{Ring::kTriple, 20});
    auto* picker = f.window->picker();
    QVERIFY(picker->hasFocus());
    QVERIFY(!picker->typing());
    QTest::keyClick(picker, Qt::Key_Space);
    f.window->tick();
    QVERIFY(f.sent("arm T20"));
    QTest::keyClick(picker, Qt::Key_T);
    QVERIFY(f.sent("throw_now"));
    QVERIFY2(picker->typed().isEmpty(), qPrintable(picker->typed()));
    // A letter that is no shortcut starts the entry; from then on T and digits are typed too.
    const auto throws =
        std::count(f.engine->commands.begin(), f.engine->commands.end(), std::string("throw_now"));
    QTest::keyClicks(picker, "dt");
    QVERIFY(picker->typing());
    QCOMPARE(picker->typed(), QString("DT"));
    QCOMPARE(
        std::count(f.engine->commands.begin(), f.engine->commands.end(), std::string("throw_now")),
        throws);
    QTest::keyClick(picker, Qt::Key_Backspace);
    QTest::keyClicks(picker, "1");
    QTest::keyClick(picker, Qt::Key_Return);
    QVERIFY(picker->target() == (TargetArea{Ring::kDouble, 1}));
    QVERIFY(!picker->typing());  // chosen: T throws again
    QTest::keyClick(picker, Qt::Key_T);
    QCOMPARE(
        std::count(f.engine->commands.begin(), f.engine->commands.end(), std::string("throw_now")),
        throws + 1);
    // A click on the caption starts the entry with T.
    QTest::mouseClick(picker, Qt::LeftButton, {},
                      QPoint(picker->width() / 2, picker->height() - 5));
    QVERIFY(picker->typing());
    QTest::keyClicks(picker, "T19");
    QTest::keyClick(picker, Qt::Key_Return);
    QVERIFY(picker->target() == (TargetArea{Ring::kTriple, 19}));
    QCOMPARE(
        std::count(f.engine->commands.begin(), f.engine->commands.end(), std::string("throw_now")),
        throws + 1);
  }

  void typingInThePickerDoesNotTriggerShortcuts() {
    Fixture f;
    f.window->enableDrives();
    f.window->tick();
    f.window->picker()->setFocus();
    QTest::keyClicks(f.window->picker(), "T20");
    QVERIFY(!f.sent("throw_now"));
    QTest::keyClick(f.window->picker(), Qt::Key_Return);
    QVERIFY(f.window->picker()->target() == (TargetArea{Ring::kTriple, 20}));
  }

  void invalidTuningValueIsRefusedWithItsMessage() {
    Fixture f;
    auto* tuning = f.window->tuning();
    QVERIFY(tuning->setValue("motion.limits.v_max", "-1"));
    QVERIFY(!tuning->validate().has_value());
    const QString msg = tuning->errorText("motion.limits.v_max");
    QVERIFY2(msg.contains("limits.v_max") && msg.contains("range"), qPrintable(msg));
    auto* apply = tuning->findChild<QPushButton*>("apply");
    QTest::mouseClick(apply, Qt::LeftButton);
    QVERIFY(!f.sent("apply_tuning"));
    // Not a number: the parser's message too.
    QVERIFY(tuning->setValue("motion.limits.v_max", "fast"));
    QVERIFY(!tuning->validate().has_value());
    QVERIFY(!tuning->errorText("motion.limits.v_max").isEmpty());
    // Shaper frequency out of range names the shaper's key.
    QVERIFY(tuning->setValue("motion.limits.v_max", "2.0"));
    QVERIFY(tuning->setValue("shaper.frequency", "0"));
    QVERIFY(!tuning->validate().has_value());
    QVERIFY2(tuning->errorText("shaper.frequency").contains("frequency"),
             qPrintable(tuning->errorText("shaper.frequency")));
    QVERIFY(tuning->errorText("motion.limits.v_max").isEmpty());
  }

  void validTuningIsAppliedInASafeStateAndQueuedOtherwise() {
    Fixture f;
    auto* tuning = f.window->tuning();
    QVERIFY(tuning->setValue("motion.limits.v_max", "2.0"));
    QVERIFY(tuning->setValue("prediction.rotation.k_phi", "0.25"));
    QTest::mouseClick(tuning->findChild<QPushButton*>("apply"), Qt::LeftButton);
    QVERIFY(f.sent("apply_tuning"));
    QCOMPARE(f.engine->config().motion.limits.v_max, 2.0);
    QCOMPARE(f.engine->config().rotation.k_phi, 0.25);
    // Armed: queued, "pending" shown.
    f.window->enableDrives();
    f.window->tick();
    f.click_area(TargetArea{Ring::kTriple, 20});
    f.window->arm();
    f.window->tick();
    QVERIFY(tuning->setValue("shaper.type", "zvd"));
    QTest::mouseClick(tuning->findChild<QPushButton*>("apply"), Qt::LeftButton);
    QVERIFY(f.engine->snap.params_pending);
    f.window->tick();
    auto* pending = f.window->findChild<QLabel*>("status_pending");
    QVERIFY(pending && pending->text().contains("PENDING"));
    QVERIFY(f.engine->pending_.shaper.type == dartcatch::motion::ShaperType::kZvd);
  }

  void seenImpactIsShownPerThrowAndItsSessionOffsetApplied() {
    // Issue 17 item 3: each throw's predicted and seen impact, the session offset with its
    // standard error, and Apply: the aim offset −mean through the live tuning.
    Fixture f;
    auto* seen = f.window->seenImpact();
    QVERIFY(seen);
    QVERIFY(seen->sessionText().contains("no throw with a seen impact"));
    QVERIFY(!seen->lastText().contains("#"));
    QPushButton* apply = seen->applyButton();
    QVERIFY(!apply->isEnabled());
    dartcatch::runtime::Snapshot& snap = f.engine->snap;
    const dartcatch::Vec2 d[3] = {{0.0003, -0.0001}, {0.0001, -0.0001}, {0.0002, -0.0004}};
    for (int i = 0; i < 3; ++i) {
      snap.throws = snap.hits = i + 1;
      auto& t = snap.last_throw;
      t.valid = true;
      t.index = i + 1;
      t.target = t.area = TargetArea{Ring::kTriple, 20};
      t.predicted_impact_board = dartcatch::Vec2(0.0, 0.103);
      t.seen_impact_board = t.predicted_impact_board + d[i];
      t.seen_minus_predicted = d[i];
      t.seen_minus_target = d[i];
      t.seen_frames = 120;
      snap.session_offset.throws = i + 1;
      snap.session_offset.landing = dartcatch::Vec2(0.0002, -0.0002);  // what the engine says
      snap.session_offset.landing_se = dartcatch::Vec2(0.0000577, 0.0001);
      snap.session_offset.prediction = dartcatch::Vec2(0.0001, 0.0);
      snap.session_offset.prediction_se = dartcatch::Vec2(0.00005, 0.00005);
      f.window->tick();
      QVERIFY2(seen->lastText().contains(QString("#%1").arg(i + 1)), qPrintable(seen->lastText()));
      QCOMPARE(apply->isEnabled(), i + 1 >= dartcatch::ui::SeenImpactPanel::kMinThrows);
    }
    QCOMPARE(seen->scatter()->pointCount(), std::size_t(3));
    QVERIFY2(seen->lastText().contains("seen (0.20, 102.60)"), qPrintable(seen->lastText()));
    QVERIFY2(seen->lastText().contains("(0.20, -0.40)"), qPrintable(seen->lastText()));
    QVERIFY2(seen->sessionText().contains("landing offset <b>(0.20, -0.20)</b>") &&
                 seen->sessionText().contains("over 3 throws") &&
                 seen->sessionText().contains("(seen − predicted) <b>(0.10, 0.00)</b>"),
             qPrintable(seen->sessionText()));
    QVERIFY(f.window->lastThrowText().contains("seen − predicted (0.20, -0.40) mm"));
    QVERIFY(f.window->logText().contains("seen − predicted (0.20, -0.40) mm"));
    // Apply: the tuning the engine receives aims at −mean, the rest of it unchanged.
    const double k_phi = f.engine->config().rotation.k_phi;
    QTest::mouseClick(apply, Qt::LeftButton);
    QVERIFY(f.sent("apply_tuning"));
    QVERIFY(f.engine->config().rotation.aim_offset.isApprox(dartcatch::Vec2(-0.0002, 0.0002)));
    QCOMPARE(f.engine->config().rotation.k_phi, k_phi);
    QCOMPARE(f.window->tuning()->value("prediction.rotation.aim_offset"),
             QString("[-0.0002, 0.0002]"));
    QVERIFY2(f.window->logText().contains("aim offset [-0.0002, 0.0002] m"),
             qPrintable(f.window->logText()));
    // The engine reports the aim in force; the panel says where the darts now land.
    snap.session_offset.aim_offset = dartcatch::Vec2(-0.0002, 0.0002);
    f.window->tick();
    QVERIFY2(seen->sessionText().contains("aim offset in force (-0.20, 0.20)") &&
                 seen->sessionText().contains("land ≈ (0.00, 0.00) mm"),
             qPrintable(seen->sessionText()));
    // An offset beyond the key's range is refused with the parser's message; nothing is sent.
    f.engine->commands.clear();
    snap.session_offset.landing = dartcatch::Vec2(0.05, 0.0);
    f.window->tick();
    QTest::mouseClick(apply, Qt::LeftButton);
    QVERIFY(!f.sent("apply_tuning"));
    QVERIFY2(f.window->logText().contains("refused"), qPrintable(f.window->logText()));
  }

  void checkoutTurnsArmEachDartAndKeepTheScore() {
    // Issue 19 item 4: 170 → T20 T20 BULL, 121 and 40, each dart armed by the window with the
    // engine's stay-armed on; the fake engine's throws hit the armed target.
    Fixture f;
    auto* turn = f.window->findChild<dartcatch::ui::TurnPanel*>();
    QVERIFY(turn);
    f.window->enableDrives();
    f.window->tick();
    QVERIFY(turn->playButton()->isEnabled());
    auto play = [&](int remaining, const QString& proposal, int darts) {
      turn->setRemaining(remaining);
      QVERIFY2(turn->proposalText().contains(proposal), qPrintable(turn->proposalText()));
      QTest::mouseClick(turn->playButton(), Qt::LeftButton);
      QVERIFY(turn->active());
      const QStringList planned = proposal.split(' ');
      for (int d = 0; d < darts; ++d) {
        f.engine->snap.time += 1.0;  // the window arms at most twice a second
        f.window->tick();
        QVERIFY(f.sent("stay_armed on"));
        QCOMPARE(f.engine->snap.state, dartcatch::runtime::CatchState::kArmed);
        QCOMPARE(QString::fromStdString(dartcatch::model::to_string(f.engine->snap.target)),
                 planned[d]);
        QVERIFY(f.engine->throw_now().ok());
        f.window->tick();
      }
      QVERIFY2(!turn->active(), qPrintable(turn->resultText()));
      QVERIFY(f.sent("stay_armed off"));
    };
    play(170, "T20 T20 BULL", 3);
    QVERIFY2(turn->resultText().contains("CHECKED OUT 170"), qPrintable(turn->resultText()));
    // The turn's darts stayed in the board while it lasted; after it each dart is pulled again.
    QVERIFY(f.sent("darts_per_turn 3"));
    QVERIFY(f.sent("darts_per_turn 1"));
    QCOMPARE(turn->remaining(), 501);  // game shot: a new game
    f.engine->commands.clear();
    f.engine->snap.state = dartcatch::runtime::CatchState::kReady;
    f.engine->snap.stay_armed = false;
    const QString t121 = QString::fromStdString([] {
      std::string s;
      for (const TargetArea& a : dartcatch::model::plan_turn(121))
        s += (s.empty() ? "" : " ") + dartcatch::model::to_string(a);
      return s;
    }());
    play(121, t121, 3);
    QVERIFY2(turn->resultText().contains("CHECKED OUT 121"), qPrintable(turn->resultText()));
    f.engine->commands.clear();
    f.engine->snap.state = dartcatch::runtime::CatchState::kReady;
    f.engine->snap.stay_armed = false;
    play(40, "D20", 1);
    QVERIFY2(turn->resultText().contains("CHECKED OUT 40"), qPrintable(turn->resultText()));
    QVERIFY2(f.window->logText().contains("CHECKED OUT 40"), qPrintable(f.window->logText()));

    // A miss re-plans the rest: 40, the first dart in S20 → D10 next; then a bust.
    f.engine->snap.state = dartcatch::runtime::CatchState::kReady;
    f.engine->snap.stay_armed = false;
    turn->setRemaining(40);
    QTest::mouseClick(turn->playButton(), Qt::LeftButton);
    f.engine->snap.time += 1.0;
    f.window->tick();
    f.engine->throw_hits = TargetArea{Ring::kInnerSingle, 20};
    QVERIFY(f.engine->throw_now().ok());
    f.window->tick();
    QVERIFY(turn->nextTarget() == (TargetArea{Ring::kDouble, 10}));
    f.engine->snap.time += 1.0;
    f.window->tick();
    QVERIFY(f.engine->snap.target == (TargetArea{Ring::kDouble, 10}));
    f.engine->throw_hits = TargetArea{Ring::kTriple, 20};  // 60 > 20: bust
    QVERIFY(f.engine->throw_now().ok());
    f.window->tick();
    QVERIFY(!turn->active());
    QVERIFY2(turn->resultText().contains("BUST"), qPrintable(turn->resultText()));
    QCOMPARE(turn->remaining(), 40);  // back to the turn's start
    QVERIFY(QTest::qWaitForWindowExposed(f.window.get()));
    QVERIFY(f.window->grab().save(dartcatch::ui_test::artifact_path("turn_bust")));
  }

  void dartsInTheBoardAreDrawnAndPulled() {
    // Issue 19 item 4: the darts the tracker holds in the board on the picker and in the view,
    // the chosen area marked when no point of it is left clear of them, and Pull darts.
    Fixture f;
    f.window->enableDrives();
    f.window->tick();
    f.click_area(TargetArea{Ring::kTriple, 20});
    f.window->tick();
    QTest::mouseClick(f.button("Arm"), Qt::LeftButton);
    f.window->tick();
    QVERIFY(f.engine->snap.target_set);
    auto& snap = f.engine->snap;
    snap.stuck_darts = 2;
    snap.stuck[0] = {dartcatch::Vec3(-0.008, 0.103, 0.0), dartcatch::Vec3(0.0, 0.23, 0.97)};
    snap.stuck[1] = {dartcatch::Vec3(0.009, 0.101, 0.0), dartcatch::Vec3(0.05, 0.22, 0.97)};
    snap.target_blocked = true;
    f.window->tick();
    QCOMPARE(f.window->picker()->dartsInBoard(), 2);
    auto* target = f.window->findChild<QLabel*>("target");
    QVERIFY(target);
    QVERIFY2(target->text().contains("no point clear of the darts"), qPrintable(target->text()));
    QVERIFY(f.window->grab().save(dartcatch::ui_test::artifact_path("darts_in_board")));
    QVERIFY(
        f.window->grabBoardView().save(dartcatch::ui_test::artifact_path("darts_in_board_view")));
    auto* turn = f.window->findChild<dartcatch::ui::TurnPanel*>();
    QVERIFY(turn);
    QTest::mouseClick(turn->pullButton(), Qt::LeftButton);
    QVERIFY(f.sent("pull_darts"));
    snap.target_blocked = false;
    f.window->tick();
    QCOMPARE(f.window->picker()->dartsInBoard(), 0);
    QVERIFY2(!target->text().contains("no point clear"), qPrintable(target->text()));
  }

  void tuningSavesAndLoadsTheUserOverlay() {
    Fixture f;
    auto* tuning = f.window->tuning();
    QVERIFY(tuning->setValue("motion.limits.a_max", "25"));
    QVERIFY(tuning->setValue("observer.ekf.r_mk", "2e-4"));
    const QString path = dartcatch::ui::TuningPanel::overlay_path();
    QVERIFY(path.contains("dartcatch-test") || path.contains("qttest"));  // test-mode folder
    QVERIFY(tuning->save());
    tuning->revert();
    QCOMPARE(tuning->value("motion.limits.a_max"), QString("30"));
    QVERIFY(tuning->load());
    QCOMPARE(tuning->value("motion.limits.a_max"), QString("25"));
    QCOMPARE(tuning->value("observer.ekf.r_mk"), QString("2e-4"));
    QFile::remove(path);
  }

  void withoutOpenGlTheWindowShowsThe2dView() {
    dartcatch::ui::MainWindowOptions opt;
    opt.force_2d = true;
    Fixture f(opt);
    QVERIFY(!f.window->using_gl());
    const QImage img = f.window->grabBoardView();
    QVERIFY(dartcatch::ui_test::pixel_stddev(img) > 8);
    QVERIFY(f.window->logText().contains("OpenGL unavailable"));
    qputenv("DARTCATCH_NO_GL", "1");
    QString why;
    QVERIFY(!dartcatch::ui::opengl_available(&why));
    QVERIFY(why.contains("DARTCATCH_NO_GL"));
    qunsetenv("DARTCATCH_NO_GL");
  }

  void livePlotsAreBoundedAndDecimated() {
    dartcatch::ui::PlotPanel panel(5000);
    panel.resize(1000, 320);
    const auto samples = step_telemetry(0.0, 8000);  // more than the capacity
    panel.append(samples);
    QCOMPARE(panel.size(), std::size_t(5000));
    panel.refresh();
    for (int chart = 0; chart < panel.chartCount(); ++chart) {
      const int n = panel.pointCount(chart, 0);
      QVERIFY2(n > 0 && n <= 1400, qPrintable(QString("chart %1: %2 points").arg(chart).arg(n)));
    }
    panel.setPaused(true);
    const int before = panel.pointCount(0, 0);
    panel.append(step_telemetry(8.0, 10));
    QTest::qWait(100);  // the panel's own timer must not redraw while paused
    QCOMPARE(panel.pointCount(0, 0), before);
  }

  void screenshots() {
    Fixture f;
    f.window->enableDrives();
    f.window->tick();
    f.click_area(TargetArea{Ring::kTriple, 20});
    f.window->arm();
    f.engine->telemetry = step_telemetry(0.0, 3000);
    f.engine->snap.time = 3.0;
    f.engine->snap.statusword.fill(0x0237);
    f.window->throwNow();
    f.engine->snap.state = dartcatch::runtime::CatchState::kArmed;
    f.window->tick();
    f.window->plots()->refresh();
    QTest::qWait(50);
    const QImage win = f.window->grab().toImage();
    QVERIFY(win.save(dartcatch::ui_test::artifact_path("main_window")));
    QVERIFY(dartcatch::ui_test::pixel_stddev(win) > 10);
    QVERIFY(dartcatch::ui_test::distinct_colors(win) > 100);
    for (int chart : {0, 2}) {
      f.window->plots()->showChart(chart);
      f.window->plots()->refresh();
      const QImage img = f.window->plots()->grab().toImage();
      QVERIFY(img.save(dartcatch::ui_test::artifact_path(QString("plots_%1").arg(chart))));
      QVERIFY(dartcatch::ui_test::pixel_stddev(img) > 5);
    }
    const QImage tune = f.window->tuning()->grab().toImage();
    QVERIFY(tune.save(dartcatch::ui_test::artifact_path("tuning_panel")));
    QVERIFY(dartcatch::ui_test::pixel_stddev(tune) > 5);
  }
};

dartcatch::ui_test::Register<WindowTest> reg;

}  // namespace

#include "window_test.moc"
