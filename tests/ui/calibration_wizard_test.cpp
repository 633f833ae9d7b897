// The calibration wizard (issue 18): its steps run by the real dartcatch-cli in the typical_lab
// world, the progress, the identified keys, the fit plot, Accept / Reject / a refusal, and the
// overlay and folder the summary writes — which the engine's loader then reads with the accepted
// steps' values; and the same steps on dartcatch-sim over its real sockets, as on a robot.

#include "ui/calibration_wizard.hpp"

#include <QDir>
#include <QFile>
#include <QLineEdit>
#include <QProcess>
#include <QPushButton>
#include <QRadioButton>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>

#include "config/config.hpp"
#include "sim/world.hpp"
#include "ui/signal_plot.hpp"
#include "ui_test.hpp"

namespace {

using dartcatch::ui::CalibrationStepPage;
using dartcatch::ui::CalibrationWizard;
using dartcatch::ui::CalibrationWizardOptions;

/// The value of `key` in the step page's table ("after" column), NaN if absent.
double after(const CalibrationStepPage* page, const QString& key) {
  for (int r = 0; r < page->table()->rowCount(); ++r) {
    if (page->table()->item(r, 0)->text() == key)
      return page->table()->item(r, 2)->text().toDouble();
  }
  return std::nan("");
}

/// Runs the wizard's current page's step and waits for its end (the child process).
bool run_step(CalibrationWizard& w, CalibrationStepPage* page) {
  if (w.currentPage() != page) return false;
  QSignalSpy done(page, &CalibrationStepPage::finished);
  QTest::mouseClick(page->runButton(), Qt::LeftButton);
  if (page->outcome() != CalibrationStepPage::Outcome::kRunning) return false;
  if (w.button(QWizard::NextButton)->isEnabled()) return false;  // no Next while it runs
  return done.wait(120000);
}

class CalibrationWizardTest : public QObject {
  Q_OBJECT

 private slots:
  void stepsRunAndTheAcceptedOnesAreWritten() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    CalibrationWizardOptions o;
    o.cli = DARTCATCH_CLI_EXE;
    o.texts =
        dartcatch::config::load_config_with_texts(DARTCATCH_SOURCE_DIR "/resources/config").texts;
    o.out = tmp.filePath("commissioning");
    o.world = "typical_lab";
    o.dart_throws = 2;  // too few flights: the dart step refuses
    CalibrationWizard w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(!w.onRobot());
    QVERIFY(w.findChild<QWidget*>("calibration_world")->isEnabled());
    // The dart's balance point as the lab measured it, in mm (the CLI takes metres).
    auto* centre_of_gravity = w.findChild<QLineEdit*>("calibration_centre_of_gravity");
    QVERIFY(centre_of_gravity);
    QTest::keyClicks(centre_of_gravity, "27.5");
    w.next();  // → cameras

    // cameras: identified, the table and the plot filled, accepted.
    CalibrationStepPage* cameras = w.stepPage(0);
    QVERIFY(!w.button(QWizard::NextButton)->isEnabled());  // not run, not skipped
    QVERIFY(run_step(w, cameras));
    QCOMPARE(cameras->outcome(), CalibrationStepPage::Outcome::kIdentified);
    QVERIFY2(cameras->statusText().startsWith("identified"), qPrintable(cameras->statusText()));
    QCOMPARE(cameras->table()->rowCount(), 5);                       // t_x, t_y, ω_x, ω_y, ω_z
    QCOMPARE(cameras->table()->item(0, 6)->text(), QString("yes"));  // within tolerance
    QCOMPARE(cameras->plot()->chartCount(), 1);
    QCOMPARE(cameras->plot()->pointCount(0, 0), 12);  // residual per pose, configured
    QVERIFY(cameras->logText().contains("calibrate cameras"));
    QVERIFY(!w.button(QWizard::NextButton)->isEnabled());  // accept or reject first
    QVERIFY(w.grab().save(dartcatch::ui_test::artifact_path("calibration_cameras")));
    cameras->acceptButton()->click();
    QVERIFY(w.button(QWizard::NextButton)->isEnabled());
    const double tx = after(cameras, "camera.extrinsic.translation[0]");
    QVERIFY(std::isfinite(tx));
    w.next();

    // board: runs on the cameras step's folder; skipped without a run.
    CalibrationStepPage* board = w.stepPage(1);
    QCOMPARE(w.inputFolder(1), cameras->folder());
    board->rejectButton()->click();
    QVERIFY(w.button(QWizard::NextButton)->isEnabled());
    w.next();

    // frame: identified (the oscillation and Eq. 5.5 in the plot), accepted.
    CalibrationStepPage* frame = w.stepPage(2);
    QCOMPARE(w.inputFolder(2), cameras->folder());  // the rejected board step is passed over
    QVERIFY(run_step(w, frame));
    QCOMPARE(frame->outcome(), CalibrationStepPage::Outcome::kIdentified);
    QCOMPARE(frame->plot()->chartCount(), 1);
    QCOMPARE(frame->plot()->chart(0).traces.size(), std::size_t(2));
    QVERIFY(frame->plot()->pointCount(0, 1) > 10);
    QVERIFY(w.grab().save(dartcatch::ui_test::artifact_path("calibration_frame")));
    frame->acceptButton()->click();
    const double f0 = after(frame, "shaper.frequency");
    QVERIFY(std::isfinite(f0));
    w.next();

    // latency: identified but rejected.
    CalibrationStepPage* latency = w.stepPage(3);
    QCOMPARE(w.inputFolder(3), frame->folder());
    QVERIFY(run_step(w, latency));
    QCOMPARE(latency->outcome(), CalibrationStepPage::Outcome::kIdentified);
    latency->rejectButton()->click();
    w.next();

    // dart: two flights cannot support the fit: refused, with the reason; Accept stays off.
    CalibrationStepPage* dart = w.stepPage(4);
    QVERIFY(run_step(w, dart));
    QCOMPARE(dart->outcome(), CalibrationStepPage::Outcome::kRefused);
    QVERIFY2(dart->statusText().startsWith("refused"), qPrintable(dart->statusText()));
    QVERIFY(!dart->acceptButton()->isEnabled());
    QVERIFY(dart->rejectButton()->isChecked());
    QCOMPARE(dart->table()->rowCount(), 0);  // a refusal identifies nothing
    QVERIFY2(dart->logText().contains("--centre-of-gravity 0.0275"), qPrintable(dart->logText()));
    QVERIFY(w.button(QWizard::NextButton)->isEnabled());
    QVERIFY(w.grab().save(dartcatch::ui_test::artifact_path("calibration_dart_refused")));

    // The summary: the accepted steps' keys in one overlay, the folder the engine loads.
    QSignalSpy written(&w, &CalibrationWizard::configurationWritten);
    w.next();
    QCOMPARE(written.count(), 1);
    QCOMPARE(w.finalFolder(), tmp.filePath("commissioning/final"));
    QVERIFY2(w.summaryText().contains("cameras, frame"), qPrintable(w.summaryText()));
    QFile overlay(w.overlayPath());
    QVERIFY(overlay.open(QIODevice::ReadOnly));
    const QString text = QString::fromUtf8(overlay.readAll());
    QVERIFY2(text.contains("extrinsic") && text.contains("frequency"), qPrintable(text));
    QVERIFY2(!text.contains("clock_offset") && !text.contains("mount"), qPrintable(text));
    const dartcatch::config::Config c =
        dartcatch::config::load_config(w.finalFolder().toStdString());
    QVERIFY(std::abs(c.camera.registration.translation.x() - tx) <= 1e-5 * std::abs(tx) + 1e-9);
    QVERIFY(std::abs(c.shaper.frequency - f0) <= 1e-5 * f0);
    QVERIFY(w.grab().save(dartcatch::ui_test::artifact_path("calibration_summary")));

    // A centre of gravity that is not a number stops the dart step with the reason.
    centre_of_gravity->setText("27,5 mm");
    QString why;
    QVERIFY(w.stepArguments("dart", "IN", "OUT", &why).isEmpty());
    QVERIFY2(why.contains("distance in mm"), qPrintable(why));
  }

  void aStepWhoseInputChangedIsNoLongerAccepted() {
    // Accept cameras and board, go back and reject cameras: the board's result was identified on
    // the cameras' folder, so it is dropped — the steps after it run on 0_start, not on it.
    QTemporaryDir tmp;
    CalibrationWizardOptions o;
    o.cli = DARTCATCH_CLI_EXE;
    o.texts =
        dartcatch::config::load_config_with_texts(DARTCATCH_SOURCE_DIR "/resources/config").texts;
    o.out = tmp.filePath("c");
    CalibrationWizard w(o);
    w.show();
    w.next();
    CalibrationStepPage* cameras = w.stepPage(0);
    QVERIFY(run_step(w, cameras));
    cameras->acceptButton()->click();
    w.next();
    CalibrationStepPage* board = w.stepPage(1);
    QVERIFY(run_step(w, board));
    board->acceptButton()->click();
    QCOMPARE(w.inputFolder(2), board->folder());
    w.back();
    cameras->rejectButton()->click();
    w.next();
    QVERIFY(!board->accepted());
    QVERIFY(!board->acceptButton()->isChecked());
    QVERIFY(!w.button(QWizard::NextButton)->isEnabled());  // run it again, or reject it
    QVERIFY2(board->statusText().contains("run it again"), qPrintable(board->statusText()));
    QCOMPARE(w.inputFolder(2), QDir(o.out).filePath("0_start"));
  }

  void robotStepsRunOnDartcatchSimOverItsSockets() {
    // dartcatch-sim in typical_lab, paced in real time, on ephemeral ports (its banner names
    // them): the wizard's steps move it over the UDP drive bus and see it over NatNet.
    QProcess sim;
    sim.setProcessChannelMode(QProcess::MergedChannels);
    sim.start(DARTCATCH_SIM_EXE, {"--pace", "realtime", "--drive-port", "0", "--engine-port", "0",
                                  "--natnet-port", "0", "--throw-every", "0", "--world",
                                  "typical_lab", "--seed", "4", "--duration", "300"});
    QVERIFY(sim.waitForStarted(10000));
    QString banner;
    while (!banner.contains("(command)") && sim.waitForReadyRead(10000))
      banner += QString::fromUtf8(sim.readAll());
    const QRegularExpression drives_re("drives on udp (127\\.0\\.0\\.1:\\d+)");
    const QRegularExpression natnet_re("natnet on udp (127\\.0\\.0\\.1:\\d+)");
    const QString drives = drives_re.match(banner).captured(1);
    const QString camera = natnet_re.match(banner).captured(1);
    QVERIFY2(!drives.isEmpty() && !camera.isEmpty(), qPrintable(banner));

    QTemporaryDir tmp;
    CalibrationWizardOptions o;
    o.cli = DARTCATCH_CLI_EXE;
    o.texts =
        dartcatch::config::load_config_with_texts(DARTCATCH_SOURCE_DIR "/resources/config").texts;
    // An ephemeral local drive-bus port: the tests beside this one may hold the shipped 3403.
    dartcatch::config::apply_override(o.texts, "drives.bus.local_port=0");
    o.out = tmp.filePath("robot");
    o.robot_camera = camera;
    o.robot_drives = drives;
    int released = 0;
    o.release_robot = [&released] { ++released; };
    CalibrationWizard w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.onRobot());
    QCOMPARE(w.findChild<QLineEdit*>("calibration_drives")->text(), drives);
    QVERIFY(!w.findChild<QWidget*>("calibration_world")->isEnabled());  // no world on a robot
    w.next();

    // cameras on the robot: the keys identified, no truth beside them (nobody knows a robot's).
    const dartcatch::sim::World world = dartcatch::sim::load_world("typical_lab");
    CalibrationStepPage* cameras = w.stepPage(0);
    QVERIFY(run_step(w, cameras));
    QVERIFY2(cameras->outcome() == CalibrationStepPage::Outcome::kIdentified,
             qPrintable(cameras->statusText() + "\n" + cameras->logText()));
    QVERIFY(released >= 1);
    QVERIFY2(cameras->logText().contains("--drives " + drives) &&
                 cameras->logText().contains("on the robot"),
             qPrintable(cameras->logText()));
    QCOMPARE(cameras->table()->rowCount(), 5);
    QCOMPARE(cameras->table()->item(0, 4)->text(), QString("—"));  // truth: none
    QVERIFY(std::abs(after(cameras, "camera.extrinsic.rotation[2]") - world.cameras.rotation.z()) <
            5e-4);
    QCOMPARE(cameras->plot()->pointCount(0, 0), 12);
    QVERIFY(w.grab().save(dartcatch::ui_test::artifact_path("calibration_robot_cameras")));
    cameras->acceptButton()->click();
    w.next();

    // board on the robot, on the cameras' folder (which holds the encoders' reading at home).
    CalibrationStepPage* board = w.stepPage(1);
    QVERIFY(run_step(w, board));
    QVERIFY2(board->outcome() == CalibrationStepPage::Outcome::kIdentified,
             qPrintable(board->statusText() + "\n" + board->logText()));
    QVERIFY(std::abs(after(board, "board.mount.angle") - world.board.mount_angle) < 1e-3);
    board->acceptButton()->click();
    w.next();
    w.stepPage(2)->rejectButton()->click();
    w.next();
    w.stepPage(3)->rejectButton()->click();
    w.next();

    // dart on a robot without throw logs: not run, the reason shown.
    CalibrationStepPage* dart = w.stepPage(4);
    QSignalSpy done(dart, &CalibrationStepPage::finished);
    QTest::mouseClick(dart->runButton(), Qt::LeftButton);
    QCOMPARE(done.count(), 1);
    QCOMPARE(dart->outcome(), CalibrationStepPage::Outcome::kFailed);
    QVERIFY2(dart->statusText().contains("throw logs"), qPrintable(dart->statusText()));

    w.next();
    QFile overlay(w.overlayPath());
    QVERIFY(overlay.open(QIODevice::ReadOnly));
    const QString text = QString::fromUtf8(overlay.readAll());
    QVERIFY2(text.contains("extrinsic") && text.contains("mount") && text.contains("motor_angles"),
             qPrintable(text));
    QVERIFY2(text.contains("robot: cameras " + camera), qPrintable(text));
    const dartcatch::config::Config c =
        dartcatch::config::load_config(w.finalFolder().toStdString());
    QVERIFY(c.runtime.homing_motor_angles.has_value());
    sim.terminate();
    QVERIFY(sim.waitForFinished(10000));
  }

  void aCliThatDoesNotRunFailsTheStepWithTheReason() {
    QTemporaryDir tmp;
    CalibrationWizardOptions o;
    o.cli = tmp.filePath("no-such-cli");
    o.texts =
        dartcatch::config::load_config_with_texts(DARTCATCH_SOURCE_DIR "/resources/config").texts;
    o.out = tmp.filePath("c");
    CalibrationWizard w(o);
    w.show();
    w.next();
    CalibrationStepPage* cameras = w.stepPage(0);
    QSignalSpy done(cameras, &CalibrationStepPage::finished);
    QTest::mouseClick(cameras->runButton(), Qt::LeftButton);
    QVERIFY(done.count() == 1 || done.wait(10000));
    QCOMPARE(cameras->outcome(), CalibrationStepPage::Outcome::kFailed);
    QVERIFY2(cameras->statusText().contains("did not run"), qPrintable(cameras->statusText()));
    QVERIFY(!cameras->acceptButton()->isEnabled());
  }
};

dartcatch::ui_test::Register<CalibrationWizardTest> reg;

}  // namespace

#include "calibration_wizard_test.moc"
