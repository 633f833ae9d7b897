// Board views: the 3D view renders (core profile under xvfb), the 2D fallback renders, and
// screenshots of both are saved to the artefact folder and are not blank.
#include <QTest>
#include <cmath>
#include <memory>

#include "ui/board_view_2d.hpp"
#include "ui/board_view_3d.hpp"
#include "ui_test.hpp"

namespace {

using dartcatch::Pose;
using dartcatch::Vec2;
using dartcatch::Vec3;

// A scene as a snapshot in flight would give it: board moved and turned, dart halfway, path.
dartcatch::ui::SceneFrame flight_scene() {
  const auto& cfg = dartcatch::ui_test::shipped_config();
  dartcatch::ui::SceneFrame s;
  s.board_pose = Pose(0.06, -0.04, 0.35);
  s.board_setpoint = Pose(0.08, -0.05, 0.4);
  s.show_setpoint = true;
  dartcatch::ui::set_cable_geometry(s, cfg.robot, cfg.board.surface_z, s.board_pose);
  s.tau_min = cfg.controller.forces.tau_min;
  s.tau_max = cfg.controller.forces.tau_max;
  for (int i = 0; i < 6; ++i) s.force[i] = s.tau_min + (s.tau_max - s.tau_min) * i / 5.0;
  // Ballistic path from release (z = 2.0 m) to the board plane (test data, not a prediction).
  const Vec3 r0(0.02, 0.05, 2.0), v0(0.0, 1.2, -5.6);
  s.path_count = 40;
  for (int i = 0; i < s.path_count; ++i) {
    const double t = 0.36 * i / (s.path_count - 1);
    s.path[size_t(i)] = r0 + v0 * t + Vec3(0, -0.5 * 9.81 * t * t, 0);
  }
  const double t = 0.15;
  const Vec3 tip = r0 + v0 * t + Vec3(0, -0.5 * 9.81 * t * t, 0);
  s.dart_tracked = true;
  s.dart = {tip, tip + Vec3(0, 0.004, 0.07), tip + Vec3(0, 0.008, 0.14)};
  s.raw_count = 3;
  for (int i = 0; i < 3; ++i) s.raw[size_t(i)] = s.dart[size_t(i)] + Vec3(0.001, -0.001, 0.0);
  s.impact_valid = true;
  s.impact = Vec3(s.path[39].x(), s.path[39].y(), 0.0);
  s.target_set = true;
  dartcatch::model::Dartboard board(cfg.board);
  s.target_area = dartcatch::model::TargetArea{dartcatch::model::Ring::kTriple, 20};
  s.target = dartcatch::ui::board_to_world(s.board_pose, board.target_position(*s.target_area),
                                           cfg.board.surface_z);
  return s;
}

// The 3D view shown at 1100 × 760; null, with the reason in `why`, without OpenGL 3.3 core.
std::unique_ptr<dartcatch::ui::BoardView3D> shown_3d_view(QString* why) {
  if (!dartcatch::ui::opengl_available(why)) {
    *why = "no OpenGL 3.3 core here: " + *why;
    return nullptr;
  }
  const auto& cfg = dartcatch::ui_test::shipped_config();
  auto view = std::make_unique<dartcatch::ui::BoardView3D>(cfg.robot, cfg.board);
  view->resize(1100, 760);
  view->show();
  return view;
}

class ViewTest : public QObject {
  Q_OBJECT

 private slots:
  void view3dRendersAndIsNotBlank() {
    QString why;
    const auto shown = shown_3d_view(&why);
    if (!shown) QSKIP(qPrintable(why));
    dartcatch::ui::BoardView3D& view = *shown;
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.setScene(flight_scene());
    const std::pair<dartcatch::ui::ViewPreset, const char*> presets[] = {
        {dartcatch::ui::ViewPreset::kOverview, "view3d_overview"},
        {dartcatch::ui::ViewPreset::kThrower, "view3d_thrower"},
        {dartcatch::ui::ViewPreset::kSide, "view3d_side"},
        {dartcatch::ui::ViewPreset::kTop, "view3d_top"}};
    for (const auto& [preset, name] : presets) {
      view.setView(preset);
      const QImage img = view.grabFramebuffer();
      QVERIFY(view.ready());
      QVERIFY(img.save(dartcatch::ui_test::artifact_path(name)));
      const double sd = dartcatch::ui_test::pixel_stddev(img);
      QVERIFY2(sd > 8, qPrintable(QString("%1: grey stddev %2").arg(name).arg(sd)));
      QVERIFY2(dartcatch::ui_test::distinct_colors(img) > 50, name);
    }
  }

  void flyingDartIsSeenInEveryPreset() {
    // Issue 19: in the default overview the dart was a few pixels. Rendered with and without
    // the dart (no markers, path or impact), the pixels it changes must make a visible blob.
    QString why;
    const auto shown = shown_3d_view(&why);
    if (!shown) QSKIP(qPrintable(why));
    dartcatch::ui::BoardView3D& view = *shown;
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    dartcatch::ui::SceneFrame with = flight_scene();
    with.raw_count = 0;
    with.path_count = 0;
    with.impact_valid = false;
    dartcatch::ui::SceneFrame without = with;
    without.dart_tracked = false;
    for (auto preset : {dartcatch::ui::ViewPreset::kOverview, dartcatch::ui::ViewPreset::kThrower,
                        dartcatch::ui::ViewPreset::kSide, dartcatch::ui::ViewPreset::kTop}) {
      view.setView(preset);
      view.setScene(without);
      const QImage a = view.grabFramebuffer();
      view.setScene(with);
      const QImage b = view.grabFramebuffer();
      QCOMPARE(a.size(), b.size());
      int changed = 0;
      for (int y = 0; y < a.height(); ++y) {
        for (int x = 0; x < a.width(); ++x) changed += a.pixel(x, y) != b.pixel(x, y) ? 1 : 0;
      }
      qInfo("preset %d: the dart changes %d pixels", static_cast<int>(preset), changed);
      // ≥ 60: the thrower's view sees the dart end-on (its three markers overlap).
      QVERIFY2(
          changed >= 60,
          qPrintable(QString("preset %1: %2 pixels").arg(static_cast<int>(preset)).arg(changed)));
    }
  }

  void theDartLeavesATrailUntilTheNextDart() {
    const auto& cfg = dartcatch::ui_test::shipped_config();
    dartcatch::ui::BoardView3D view(cfg.robot, cfg.board);
    dartcatch::ui::SceneFrame s = flight_scene();
    for (int i = 0; i < 50; ++i) {  // 50 frames, 1 cm apart
      for (Vec3& p : s.dart) p += Vec3(0.0, 0.0, -0.01);
      view.setScene(s);
    }
    QCOMPARE(view.dart_trail().size(), std::size_t{50});
    s.dart_tracked = false;  // the dart is in the board: the trail stays
    view.setScene(s);
    QCOMPARE(view.dart_trail().size(), std::size_t{50});
    s.dart_tracked = true;  // the next dart: a new trail
    view.setScene(s);
    QCOMPARE(view.dart_trail().size(), std::size_t{1});
    for (int i = 0; i < 200; ++i) {
      for (Vec3& p : s.dart) p += Vec3(0.0, 0.0, -0.01);
      view.setScene(s);
    }
    QCOMPARE(view.dart_trail().size(), dartcatch::ui::BoardGlWindow::kTrailPoints);
  }

  void view2dRendersAndIsNotBlank() {
    const auto& cfg = dartcatch::ui_test::shipped_config();
    dartcatch::ui::BoardView2D view(cfg.robot, cfg.board);
    view.resize(1100, 760);
    view.setMessage(tr("OpenGL unavailable (test) — 2D front view"));
    view.setScene(flight_scene());
    const QImage img = view.grab().toImage();
    QVERIFY(img.save(dartcatch::ui_test::artifact_path("view2d_fallback")));
    QVERIFY(dartcatch::ui_test::pixel_stddev(img) > 8);
    QVERIFY(dartcatch::ui_test::distinct_colors(img) > 50);
  }
};

dartcatch::ui_test::Register<ViewTest> reg;

}  // namespace

#include "view_test.moc"
