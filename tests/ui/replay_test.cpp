// Replay and inspection (issue 8) on real throw logs (replay_logs.hpp): a throw plays at 2× by
// wall time (advance() called directly, and by the window's own timer); scrubbing to an event
// marker shows that event's sample; two cursors read Δt and values; Re-run is identical with
// the log's configuration and differs with another observer noise; CSV and PNG exports; a
// screenshot of the window goes to the artefact folder. The browser: replay_browser_test.cpp.
#include <QAbstractButton>
#include <QAbstractScrollArea>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollBar>
#include <QSignalSpy>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>
#include <QTextStream>
#include <QToolButton>
#include <algorithm>
#include <cmath>
#include <fstream>

#include "engine/io/log_craft.hpp"
#include "fake_engine.hpp"
#include "io/log/throw_log.hpp"
#include "replay_logs.hpp"
#include "runtime/catch_loop.hpp"
#include "ui/board_view_3d.hpp"
#include "ui/board_views.hpp"
#include "ui/main_window.hpp"
#include "ui/replay_browser.hpp"
#include "ui/replay_data.hpp"
#include "ui/replay_plots.hpp"
#include "ui/replay_timeline.hpp"
#include "ui/replay_window.hpp"
#include "ui/tuning_panel.hpp"
#include "ui_test.hpp"

namespace {

namespace config = dartcatch::config;
namespace io = dartcatch::io;
namespace replay = dartcatch::replay;
namespace ui = dartcatch::ui;
using dartcatch::model::Ring;
using dartcatch::model::TargetArea;
using dartcatch::ui_test::logs;
using dartcatch::ui_test::make_window;
using dartcatch::ui_test::wait_listed;

class ReplayTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QElapsedTimer t;
    t.start();
    QCOMPARE(int(logs().files.size()), 3);
    qInfo("three throws logged in %.1f s", double(t.elapsed()) * 1e-3);
    // What a browser row costs (docs/operator-app.md): reading one whole file.
    t.restart();
    const ui::ThrowEntry e = ui::read_throw_entry(logs().files[0].toStdString());
    qInfo("%s: %.1f MB, %d cycles, %d frames, read in %lld ms", qPrintable(e.file),
          double(e.size) / 1e6, e.cycles, e.frames, t.elapsed());
    QVERIFY(e.readable);
  }

  void playbackFollowsWallTimeTimesSpeed() {
    auto w = make_window();
    QVERIFY2(w->openThrow(logs().files[0]), qPrintable(w->errorText()));
    const ui::ReplayLog& r = *w->replayLog();
    w->setSpeed(2.0);
    w->seek(r.begin);
    w->play();
    QVERIFY(w->playing());
    w->advance(0.5);  // 0.5 s of wall time at 2× → 1 s of log time
    QCOMPARE(w->playbackTime(), r.begin + 1.0);
    // The shown sample is the one at the playback time (binary search), not one per tick.
    const std::size_t ci = std::size_t(w->shownCycle());
    QVERIFY(r.cycle_times[ci] <= w->playbackTime());
    QVERIFY(ci + 1 == r.cycle_times.size() || r.cycle_times[ci + 1] > w->playbackTime());
    QVERIFY2(ci > 7000, qPrintable(QString("cycle %1").arg(ci)));  // 8 kHz: ≈ 8000 cycles per s
    // Fifty ticks of 10 ms: the same advance as one of 0.5 s.
    w->seek(r.begin);
    for (int i = 0; i < 50; ++i) w->advance(0.01);
    QVERIFY(std::abs(w->playbackTime() - (r.begin + 1.0)) < 1e-9);
    // Pause stops the clock; the speed is clamped to 0.05…4.
    w->pause();
    w->advance(1.0);
    QVERIFY(std::abs(w->playbackTime() - (r.begin + 1.0)) < 1e-9);
    w->setSpeed(10.0);
    QCOMPARE(w->speed(), 4.0);
    w->setSpeed(0.001);
    QCOMPARE(w->speed(), 0.05);
    // Played past the end: stops at the end.
    w->setSpeed(4.0);
    w->play();
    w->advance(100.0);
    QCOMPARE(w->playbackTime(), r.end);
    QVERIFY(!w->playing());
    // The window's own timer measures the wall time: ≈ speed × elapsed, never more.
    w->setSpeed(2.0);
    w->seek(r.begin);
    QElapsedTimer wall;
    w->play();
    wall.start();
    QTest::qWait(400);
    const double advanced = w->playbackTime() - r.begin;
    const double elapsed = double(wall.nsecsElapsed()) * 1e-9;
    QVERIFY2(advanced <= 2.0 * elapsed + 1e-3 && advanced > 0.2,
             qPrintable(QString("advanced %1 s in %2 s wall").arg(advanced).arg(elapsed)));
  }

  void scrubbingToAnEventMarkerShowsItsSample() {
    auto w = make_window();
    QVERIFY(w->openThrow(logs().files[0]));
    const ui::ReplayLog& r = *w->replayLog();
    ui::ReplayTimeline* tl = w->timeline();
    QCOMPARE(int(tl->markers().size()) >= 4, true);
    int kinds = 0;
    for (const io::EventSample& ev : r.events) {
      if (ev.kind > std::uint8_t(io::EventKind::kImpact)) continue;
      kinds |= 1 << ev.kind;
      w->seek(r.begin);
      const int x = int(std::lround(tl->xForTime(ev.time)));
      QTest::mouseClick(tl, Qt::LeftButton, {}, QPoint(x, tl->height() / 2));
      QCOMPARE(w->playbackTime(), ev.time);  // snapped to the marker
      const std::size_t ci = std::size_t(w->shownCycle());
      const io::CycleSample& c = r.log.cycles[ci];
      QVERIFY(c.time <= ev.time);
      QVERIFY(ci + 1 == r.log.cycles.size() || r.log.cycles[ci + 1].time > ev.time);
      const dartcatch::runtime::Snapshot& s = w->shownSnapshot();
      QCOMPARE(int(s.state), int(c.catch_state));
      QCOMPARE(s.board_pose[0], c.measured_pose[0]);
      QCOMPARE(s.board_shaped_setpoint[1], c.shaped_pose[1]);
      QCOMPARE(s.cable_force[3], c.force_setpoint[3]);
      if (ev.kind == std::uint8_t(io::EventKind::kThrowDetected)) {
        QCOMPARE(int(s.state), int(dartcatch::runtime::CatchState::kCatching));
      }
      if (ev.kind == std::uint8_t(io::EventKind::kImpact)) QVERIFY(s.last_throw.valid);
    }
    QCOMPARE(kinds, 0xF);  // detected, first valid prediction, settled, impact
    // Keys: next/previous event.
    w->seek(r.begin);
    w->jumpEvent(1);
    QCOMPARE(w->playbackTime(), tl->markers().front().time);
  }

  /// At the first valid prediction the replayed view draws the flight path ahead from the
  /// logged estimate, as the live engine does: it starts at the estimate and ends at the board.
  void theReplayedFlightShowsThePredictedPath() {
    const ui::ReplayLog r = ui::open_replay_log(logs().files[0].toStdString());
    const auto ev = std::find_if(r.events.begin(), r.events.end(), [](const io::EventSample& e) {
      return e.kind == std::uint8_t(io::EventKind::kFirstValidPrediction);
    });
    QVERIFY(ev != r.events.end());
    const dartcatch::model::Dartboard board(r.config.board);
    const dartcatch::runtime::Snapshot s = ui::snapshot_at(r, ev->time, board);
    QVERIFY(s.dart_airborne);
    QVERIFY2(s.path_count > 3, qPrintable(QString::number(s.path_count)));
    const double z0 = s.predicted_path[0].z(), z1 = s.predicted_path[s.path_count - 1].z();
    const double surface = r.config.board.surface_z;
    QVERIFY2(z1 < surface && z1 > surface - 0.5,
             qPrintable(QString("path ends at z = %1").arg(z1)));
    QVERIFY(z0 > surface);
    // Before the throw the dart is in the hand: no path.
    const dartcatch::runtime::Snapshot before = ui::snapshot_at(r, r.begin, board);
    QCOMPARE(before.path_count, 0);
  }

  void cursorsReadDeltaTAndValues() {
    auto w = make_window();
    QVERIFY(w->openThrow(logs().files[0]));
    const ui::ReplayLog& r = *w->replayLog();
    ui::ReplayPlots* p = w->plots();
    p->showChart(3);  // board pose: cycle signals x_d, y_d, x_est, y_est
    QCOMPARE(p->chart(3).series[0].name, QString("x_d"));
    const double ta = r.begin + 0.4, tb = r.begin + 0.65;
    p->setCursor(0, ta);
    p->setCursor(1, tb);
    QCOMPARE(*p->deltaT(), tb - ta);
    QVERIFY2(p->readoutText().contains("Δt = 250.00 ms"), qPrintable(p->readoutText()));
    for (const double t : {ta, tb}) {
      const int which = t == ta ? 0 : 1;
      const io::CycleSample& c = r.log.cycles[std::size_t(ui::index_at(r.cycle_times, t))];
      QCOMPARE(p->cursorValue(which, 0), c.shaped_pose[0] * 1e3);
      QCOMPARE(p->cursorValue(which, 3), c.measured_pose[1] * 1e3);
    }
    // A mouse press in the chart moves cursor A to the time under the mouse.
    auto* view = p->shownChartWidget();
    QWidget* viewport = qobject_cast<QAbstractScrollArea*>(view)->viewport();
    QTest::mouseClick(viewport, Qt::LeftButton, {},
                      QPoint(viewport->width() / 2, viewport->height() / 2));
    QVERIFY(p->cursor(0).has_value());
    QVERIFY(std::abs(*p->cursor(0) - ta) > 1e-6);
    QVERIFY(*p->cursor(0) > r.begin && *p->cursor(0) < r.end);
  }

  void rerunIsIdenticalWithTheLogsConfigurationAndDiffersWithAnotherNoise() {
    auto w = make_window();
    QVERIFY(w->openThrow(logs().files[0]));
    ui::TuningPanel panel(logs().texts);  // the fields at the shipped (= the log's) values
    w->setTuningSource([&panel] { return panel.assignments(); });
    QVERIFY2(w->rerun(), qPrintable(w->errorText()));
    QVERIFY(w->waitForRerun());
    const replay::ReplayResult& same = *w->rerunResult();
    QVERIFY2(same.identical, same.first_difference.c_str());
    QVERIFY2(w->rerunSummaryText().contains("identical"), qPrintable(w->rerunSummaryText()));
    QCOMPARE(same.max_set_point_difference, 0.0);
    QCOMPARE(same.validity_differences, 0);
    QCOMPARE(int(w->plots()->chart(0).series.size()), 4);  // x_set, y_set + re-run overlays
    // Another marker noise R_mk: the tracker's outputs change.
    const double r_mk = panel.value("observer.ekf.r_mk").toDouble();
    QVERIFY(panel.setValue("observer.ekf.r_mk", QString::number(r_mk * 20.0)));
    QVERIFY(w->rerun());
    QVERIFY(w->waitForRerun());
    QVERIFY(!w->rerunResult()->identical);
    QVERIFY2(w->rerunSummaryText().contains("differs"), qPrintable(w->rerunSummaryText()));
    QVERIFY(w->rerunResult()->max_set_point_difference > 1e-4);
    // A refused value: the parser's message, no result.
    QVERIFY(panel.setValue("observer.ekf.r_mk", "-1"));
    QVERIFY(!w->rerun());
    QVERIFY(w->rerunResult() == nullptr);
    QVERIFY2(w->errorText().contains("r_mk"), qPrintable(w->errorText()));
  }

  void rerunOverlaysTheReSimulatedBoardMotion() {
    auto w = make_window();
    QVERIFY(w->openThrow(logs().files[0]));  // T20, seed 7
    const ui::ReplayLog& r = *w->replayLog();
    ui::TuningPanel panel(logs().texts);
    w->setTuningSource([&panel] { return panel.assignments(); });
    // The log's own parameters: the re-simulation is the recorded motion.
    QVERIFY(w->rerun());
    QVERIFY(w->rerunRunning());  // off the GUI thread: rerun() returned at once
    QCOMPARE(w->findChild<QPushButton*>("replay_rerun")->text(), QString("running…"));
    QVERIFY(w->waitForRerun());
    const dartcatch::replay::MotionReplayResult* same = w->motionResult();
    QVERIFY2(same != nullptr, qPrintable(w->errorText()));
    qInfo("re-run: tracking %.0f ms, motion %.0f ms; recorded pose reproduced within %.3g m",
          w->rerunTrackingSeconds() * 1e3, w->rerunMotionSeconds() * 1e3,
          same->original_max_position_error);
    QVERIFY(same->original_max_position_error < 1e-5);
    QCOMPARE(same->rerun_max_position_change, 0.0);
    QVERIFY(same->rerun.impact.valid);
    QCOMPARE(same->rerun.impact.area, r.log.outcome.area);
    const QString area = QString::fromStdString(dartcatch::model::to_string(r.log.outcome.area));
    QVERIFY2(w->rerunSummaryText().contains("recorded <b>" + area + "</b>") &&
                 w->rerunSummaryText().contains("re-run <b>" + area + "</b>") &&
                 w->rerunSummaryText().contains("settled at the same time"),
             qPrintable(w->rerunSummaryText()));
    // Board pose chart: x_d, y_d, x_est, y_est + the re-run's x̂, ŷ dashed; φ chart likewise.
    const ui::ReplayChart& pose = w->plots()->chart(3);
    QCOMPARE(int(pose.series.size()), 6);
    QCOMPARE(pose.series[4].name, QString("x_est re-run"));
    QVERIFY(pose.series[4].dashed);
    QCOMPARE(w->plots()->chart(4).series.back().name, QString("φ_est re-run"));
    // The ghost board at the playback time is the re-run's pose.
    const double t_mid = r.begin + 0.5 * (r.end - r.begin);
    w->seek(t_mid);
    QVERIFY(ui::rerun_pose_at(*same, t_mid).has_value());

    // A slower board (v_max 0.35 m/s, the move reached 1.1 m/s): the overlay departs from the
    // recorded pose, the board settles later, and the summary says both.
    QVERIFY(panel.setValue("motion.limits.v_max", "0.35"));
    QVERIFY(w->rerun());
    QVERIFY(w->waitForRerun());
    const dartcatch::replay::MotionReplayResult* slow = w->motionResult();
    QVERIFY(slow != nullptr);
    QVERIFY(w->rerunResult()->identical);  // tracking does not depend on the motion limits
    QVERIFY2(slow->rerun_max_position_change > 0.005, qPrintable(w->rerunSummaryText()));
    QVERIFY(slow->settle_delay > 0.005);
    QVERIFY2(w->rerunSummaryText().contains("ms later"), qPrintable(w->rerunSummaryText()));
    double max_diff = 0.0;
    const ui::ReplayChart& p2 = w->plots()->chart(3);
    for (std::size_t i = 0; i < p2.series[4].t.size(); ++i) {
      const double rec = ui::value_at(p2.series[2], p2.series[4].t[i]);  // x_est recorded
      if (std::isfinite(rec)) max_diff = std::max(max_diff, std::abs(p2.series[4].v[i] - rec));
    }
    QVERIFY2(max_diff > 3.0, qPrintable(QString::number(max_diff)));  // [mm]
    // CSV of the shown chart carries the re-run columns.
    QTemporaryDir out;
    w->plots()->showChart(3);
    QVERIFY(w->exportCsv(out.filePath("pose.csv")) > 100);
    QFile f(out.filePath("pose.csv"));
    QVERIFY(f.open(QIODevice::ReadOnly));
    QCOMPARE(QTextStream(&f).readLine(),
             QString("time,x_d,y_d,x_est,y_est,x_est re-run,y_est re-run"));
  }

  void csvExportWritesTheShownSeries() {
    auto w = make_window();
    QVERIFY(w->openThrow(logs().files[0]));
    const ui::ReplayLog& r = *w->replayLog();
    QTemporaryDir out;
    w->plots()->showChart(0);  // set-point x/y: one sample per camera frame
    const QString path = out.filePath("shown.csv");
    const long rows = w->exportCsv(path);
    QCOMPARE(rows, long(r.frame_times.size()));
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QTextStream in(&f);
    QCOMPARE(in.readLine(), QString("time,x_set,y_set"));
    long n = 0;
    QString last;
    while (!in.atEnd()) {
      last = in.readLine();
      ++n;
    }
    QCOMPARE(n, rows);
    QCOMPARE(last.split(',').size(), 3);
    QCOMPARE(last.split(',')[0].toDouble(), r.frame_times.back());
    const io::FrameSample& lf = r.log.frames.back();
    if (lf.set_point_valid) {
      QCOMPARE(last.split(',')[1].toDouble(), lf.set_point[0] * 1e3);
    } else {
      QCOMPARE(last.split(',')[1], QString());  // no valid set-point: an empty cell
    }
    // A zoomed range: only its rows.
    const double t0 = r.begin + 0.2, t1 = r.begin + 0.3;
    w->plots()->setShownRange(t0, t1);
    const long zoomed = w->exportCsv(out.filePath("zoom.csv"));
    const long expect = std::count_if(r.frame_times.begin(), r.frame_times.end(),
                                      [&](double t) { return t >= t0 && t <= t1; });
    QCOMPARE(zoomed, expect);
    QVERIFY(zoomed > 10 && zoomed < rows);
  }

  void pngExportsAreNotBlank() {
    auto w = make_window();
    QVERIFY(w->openThrow(logs().files[0]));
    w->seek(w->replayLog()->begin + 0.5);
    QTemporaryDir out;
    QVERIFY(w->savePlotPng(out.filePath("plot.png")));
    QVERIFY(w->saveViewPng(out.filePath("view.png")));
    for (const char* name : {"plot.png", "view.png"}) {
      const QImage img(out.filePath(name));
      QVERIFY2(!img.isNull(), name);
      QVERIFY2(dartcatch::ui_test::pixel_stddev(img) > 8, name);
      QVERIFY2(dartcatch::ui_test::distinct_colors(img) > 30, name);
    }
  }

  void theMainWindowOpensReplayOnTheEngineLogFolder() {
    auto engine =
        std::make_unique<dartcatch::ui_test::FakeEngine>(dartcatch::ui_test::shipped_config());
    engine->info_.log_folder = logs().dir.path().toStdString();
    ui::MainWindow main(std::move(engine), logs().texts);
    main.show();
    QVERIFY(QTest::qWaitForWindowExposed(&main));
    ui::ReplayWindow* w = main.openReplay();
    QVERIFY(w != nullptr && w->isVisible());
    QVERIFY(QTest::qWaitForWindowExposed(w));
    QCOMPARE(w->folder(), logs().dir.path());
    wait_listed(w->browser());
    QCOMPARE(w->browser()->model()->rowCount(), 4);
    QCOMPARE(main.openReplay(), w);  // one replay window
    // Double click on a row opens that throw.
    ui::ThrowBrowser* b = w->browser();
    b->view()->sortByColumn(ui::ThrowTableModel::kIndex, Qt::AscendingOrder);
    const QRect cell = b->view()->visualRect(b->proxy()->index(1, ui::ThrowTableModel::kTarget));
    QVERIFY2(cell.isValid(), "row 1 not laid out");
    QTest::mouseClick(b->view()->viewport(), Qt::LeftButton, {}, cell.center());  // selects
    QTest::mouseDClick(b->view()->viewport(), Qt::LeftButton, {}, cell.center());
    QVERIFY2(w->hasThrow(), qPrintable(w->errorText()));
    QCOMPARE(w->replayLog()->log.header.index, 2u);
    // Re-run takes the live window's tuning panel as it stands.
    QVERIFY(w->rerun());
    QVERIFY(w->waitForRerun());
    QVERIFY(w->rerunResult()->identical);
    const double r_mk = main.tuning()->value("observer.ekf.r_mk").toDouble();
    QVERIFY(main.tuning()->setValue("observer.ekf.r_mk", QString::number(r_mk * 20.0)));
    QVERIFY(w->rerun());
    QVERIFY(w->waitForRerun());
    QVERIFY(!w->rerunResult()->identical);
  }

  void theWindowFitsA1600x1000Screen() {
    // Issue 19: the Inspect panel was cut off at the right edge of a 1600×1000 screen.
    ui::ReplayWindow w(dartcatch::ui_test::shipped_config());
    w.resize(1600, 1000);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openThrow(logs().files[0]));
    QTest::qWait(50);
    auto* browser = w.findChild<QDockWidget*>("replay_throws");
    auto* inspect = w.findChild<QDockWidget*>("replay_inspect");
    QVERIFY(browser != nullptr && inspect != nullptr);
    QVERIFY2(w.width() <= 1600 && w.height() <= 1000,
             qPrintable(QString("%1 × %2; minimum widths: throws %3, centre %4, inspect %5")
                            .arg(w.width())
                            .arg(w.height())
                            .arg(browser->minimumSizeHint().width())
                            .arg(w.centralWidget()->minimumSizeHint().width())
                            .arg(inspect->minimumSizeHint().width())));
    QVERIFY(inspect->isVisible());
    QVERIFY(inspect->geometry().right() < w.width());
    // Everything in it within the window and not behind a horizontal scroll bar.
    for (QWidget* c : inspect->findChildren<QAbstractButton*>()) {
      if (!c->isVisible()) continue;
      const QPoint right = c->mapTo(&w, QPoint(c->width(), 0));
      QVERIFY2(right.x() <= inspect->geometry().right() + 1,
               qPrintable(c->objectName() + " " + QString::number(right.x())));
    }
    for (QScrollBar* bar : inspect->findChildren<QScrollBar*>()) {
      if (bar->orientation() == Qt::Horizontal) QVERIFY(!bar->isVisible());
    }
  }

  void theTwoDFallbackPlaysToo() {
    ui::ReplayWindowOptions o;
    o.force_2d = true;
    ui::ReplayWindow w(dartcatch::ui_test::shipped_config(), o);
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(!w.using_gl());
    QVERIFY(w.openThrow(logs().files[1]));
    // A re-run with a slower board: its ghost outline at the time it lags the most.
    ui::TuningPanel panel(logs().texts);
    QVERIFY(panel.setValue("motion.limits.v_max", "0.35"));
    w.setTuningSource([&panel] { return panel.assignments(); });
    QVERIFY(w.rerun());
    QVERIFY(w.waitForRerun());
    QVERIFY(w.motionResult() != nullptr);
    const ui::ReplayChart& pose = w.plots()->chart(3);
    double t_lag = w.replayLog()->begin, lag = 0.0;
    for (std::size_t i = 0; i < pose.series[4].t.size(); ++i) {
      const double t = pose.series[4].t[i];
      const double d = std::hypot(pose.series[4].v[i] - ui::value_at(pose.series[2], t),
                                  pose.series[5].v[i] - ui::value_at(pose.series[3], t));
      if (d > lag) {
        lag = d;
        t_lag = t;
      }
    }
    QVERIFY2(lag > 5.0, qPrintable(QString::number(lag)));  // [mm]
    w.seek(t_lag);
    const QImage img = w.grabView();
    QVERIFY(img.save(dartcatch::ui_test::artifact_path("replay_view_2d")));
    QVERIFY(dartcatch::ui_test::pixel_stddev(img) > 8);
    QVERIFY(dartcatch::ui_test::distinct_colors(img) > 50);
  }

  void screenshotOfTheReplayWindow() {
    auto w = make_window();
    QVERIFY(w->openThrow(logs().files[0]));
    const ui::ReplayLog& r = *w->replayLog();
    ui::TuningPanel panel(logs().texts);
    const double r_mk = panel.value("observer.ekf.r_mk").toDouble();
    QVERIFY(panel.setValue("observer.ekf.r_mk", QString::number(r_mk * 20.0)));
    // A slower board as well: the ghost board lags behind the recorded one in the view.
    QVERIFY(panel.setValue("motion.limits.v_max", "0.35"));
    w->setTuningSource([&panel] { return panel.assignments(); });
    QVERIFY(w->rerun());
    QVERIFY(w->waitForRerun());
    QVERIFY(w->motionResult() != nullptr);
    double detected = r.begin, first = r.begin, impact = r.end;
    for (const io::EventSample& ev : r.events) {
      if (ev.kind == std::uint8_t(io::EventKind::kThrowDetected)) detected = ev.time;
      if (ev.kind == std::uint8_t(io::EventKind::kFirstValidPrediction)) first = ev.time;
      if (ev.kind == std::uint8_t(io::EventKind::kImpact)) impact = ev.time;
    }
    w->plots()->showChart(3);  // board pose: the re-run's x̂, ŷ dashed over the recorded
    w->plots()->setShownRange(detected - 0.1, impact + 0.3);
    w->plots()->setCursor(0, first);
    w->plots()->setCursor(1, impact);
    w->seek(first + 0.5 * (impact - first));
    for (QToolButton* b : w->findChildren<QToolButton*>()) {
      if (b->text().startsWith("Thrower")) b->click();
    }
    QTest::qWait(100);
    const QImage img = ui::grab_with_3d_views(w.get());  // a plain grab lacks the GL window
    QVERIFY(img.save(dartcatch::ui_test::artifact_path("replay_window")));
    const QImage view = w->grabView();
    QVERIFY(view.save(dartcatch::ui_test::artifact_path("replay_view")));
    QVERIFY(dartcatch::ui_test::pixel_stddev(view) > 8);
    QVERIFY(dartcatch::ui_test::pixel_stddev(img) > 8);
    QVERIFY(dartcatch::ui_test::distinct_colors(img) > 100);
  }
};

dartcatch::ui_test::Register<ReplayTest> reg;

}  // namespace

#include "replay_test.moc"
