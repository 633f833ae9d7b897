// Board views: the 3D view renders (core profile under xvfb), the 2D fallback renders, and
// screenshots of both are saved to the artefact folder and are not blank.
#include <QTest>
#include <cmath>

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

class ViewTest : public QObject {
  Q_OBJECT

 private slots:
  void view3dRendersAndIsNotBlank() {
    const auto& cfg = dartcatch::ui_test::shipped_config();
    QString why;
    if (!dartcatch::ui::opengl_available(&why)) {
      QSKIP(qPrintable("no OpenGL 3.3 core here: " + why));
    }
    dartcatch::ui::BoardView3D view(cfg.robot, cfg.board);
    view.resize(1100, 760);
    view.show();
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
