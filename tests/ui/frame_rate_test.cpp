// The frame rate the window shows is frames drawn (issue 8 "3D view: 60 fps"): the meter counts
// frame() calls over real time, the label text says when the target is missed, the 3D view of a
// running window presents frames and its label shows their rate, and the screenshot path puts
// the 3D view's pixels into the window image (QWidget::grab() leaves the GL child blank).
#include "ui/frame_rate.hpp"

#include <QElapsedTimer>
#include <QLabel>
#include <QTest>

#include "fake_engine.hpp"
#include "ui/board_view_3d.hpp"
#include "ui/board_views.hpp"
#include "ui/main_window.hpp"
#include "ui_test.hpp"

namespace {

class FrameRateTest : public QObject {
  Q_OBJECT

 private slots:
  void theLabelSaysWhenTheTargetIsMissed() {
    using dartcatch::ui::frame_rate_text;
    QCOMPARE(frame_rate_text("3D", 60.2, 60.0), QString("3D 60 fps"));
    QCOMPARE(frame_rate_text("3D", 54.0, 60.0), QString("3D 54 fps"));  // 90 % of the target
    QCOMPARE(frame_rate_text("3D", 38.4, 60.0), QString("3D 38 fps (target 60)"));
    QCOMPARE(frame_rate_text("3D", 0.0, 60.0), QString("3D 0 fps (target 60)"));
  }

  void theMeterCountsFramesOverRealTime() {
    dartcatch::ui::FrameRateMeter meter(0.2);
    QCOMPARE(meter.rate(), 0.0);
    QElapsedTimer clock;
    clock.start();
    int n = 0;
    while (clock.elapsed() < 450) {  // ≈ 100 Hz for two windows
      meter.frame();
      ++n;
      QTest::qSleep(10);
    }
    QCOMPARE(meter.frames(), qint64(n));
    // Sleeps only overshoot: at most 100 fps, and at least a third of it on a loaded machine.
    const double expected = double(n) / (double(clock.elapsed()) * 1e-3);
    QVERIFY2(
        meter.rate() > 0.5 * expected && meter.rate() < 1.5 * expected && meter.rate() <= 101,
        qPrintable(
            QString("rate %1, %2 frames in %3 ms").arg(meter.rate()).arg(n).arg(clock.elapsed())));
    QTest::qSleep(1000);  // > 4 windows without a frame: the view stopped drawing
    QCOMPARE(meter.rate(), 0.0);
  }

  void theRunningWindowShowsTheFramesItsViewPresents() {
    QString why;
    if (!dartcatch::ui::opengl_available(&why)) QSKIP(qPrintable("no OpenGL 3.3 core: " + why));
    auto texts =
        dartcatch::config::load_config_with_texts(DARTCATCH_SOURCE_DIR "/resources/config").texts;
    dartcatch::ui::MainWindow w(
        std::make_unique<dartcatch::ui_test::FakeEngine>(dartcatch::ui_test::shipped_config()),
        std::move(texts));
    w.resize(1600, 980);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* view = qobject_cast<dartcatch::ui::BoardView3D*>(w.boardView());
    QVERIFY(view != nullptr);
    const qint64 before = view->frames_drawn();
    QTest::qWait(1500);
    const qint64 drawn = view->frames_drawn() - before;
    QVERIFY2(drawn >= 5, qPrintable(QString("%1 frames in 1.5 s").arg(drawn)));
    auto* label = w.findChild<QLabel*>("status_view");
    QVERIFY(label != nullptr);
    QVERIFY2(label->text().startsWith("OpenGL 3D ") && label->text().contains(" fps"),
             qPrintable(label->text()));
    QVERIFY2(view->frames_per_second() > 0, qPrintable(label->text()));

    // The screenshot has the 3D view's pixels where the view is; a plain grab leaves them blank.
    const QImage shot = dartcatch::ui::grab_with_3d_views(&w);
    QVERIFY(shot.save(dartcatch::ui_test::artifact_path("main_window_with_3d")));
    const QRect area(view->mapTo(&w, QPoint(0, 0)), view->size());
    const double with_3d = dartcatch::ui_test::pixel_stddev(shot.copy(area));
    const double plain = dartcatch::ui_test::pixel_stddev(w.grab().toImage().copy(area));
    QVERIFY2(with_3d > 8 && with_3d > plain + 4,
             qPrintable(QString("grey stddev of the view area: %1 composed, %2 plain")
                            .arg(with_3d)
                            .arg(plain)));
  }
};

dartcatch::ui_test::Register<FrameRateTest> reg;

}  // namespace

#include "frame_rate_test.moc"
