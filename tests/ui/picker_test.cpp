// TargetPicker: clicks on the target point of an area choose exactly that area, keyboard entry,
// hover, and every one of the 82 areas reachable by a click.
#include <QSignalSpy>
#include <QTest>

#include "ui/target_picker.hpp"
#include "ui_test.hpp"

using dartcatch::model::Ring;
using dartcatch::model::TargetArea;

Q_DECLARE_METATYPE(dartcatch::model::TargetArea)

namespace {

class PickerTest : public QObject {
  Q_OBJECT

 private:
  std::unique_ptr<dartcatch::ui::TargetPicker> make() {
    auto p =
        std::make_unique<dartcatch::ui::TargetPicker>(dartcatch::ui_test::shipped_config().board);
    p->resize(420, 420 + 44);
    p->show();
    [[maybe_unused]] const bool exposed = QTest::qWaitForWindowExposed(p.get());
    return p;
  }

  // Clicks the pixel of the area's target point and returns what was emitted.
  static std::optional<TargetArea> click(dartcatch::ui::TargetPicker& picker, const TargetArea& a) {
    QSignalSpy spy(&picker, &dartcatch::ui::TargetPicker::targetChosen);
    const QPointF px = picker.to_widget(picker.board().target_position(a));
    QTest::mouseClick(&picker, Qt::LeftButton, {}, px.toPoint());
    if (spy.count() != 1) return std::nullopt;
    return spy.at(0).at(0).value<TargetArea>();
  }

 private slots:
  void initTestCase() { qRegisterMetaType<TargetArea>(); }

  void clickChoosesNamedAreas() {
    auto picker = make();
    for (const TargetArea a : {TargetArea{Ring::kTriple, 20}, TargetArea{Ring::kDouble, 3},
                               TargetArea{Ring::kBull, 0}, TargetArea{Ring::kOuterBull, 0}}) {
      const auto got = click(*picker, a);
      QVERIFY2(got.has_value(), dartcatch::model::to_string(a).c_str());
      QCOMPARE(dartcatch::model::to_string(*got), dartcatch::model::to_string(a));
      QVERIFY(picker->target() == a);
    }
  }

  void everyAreaIsClickable() {
    auto picker = make();
    for (const TargetArea& a : dartcatch::model::all_target_areas()) {
      const auto got = click(*picker, a);
      QVERIFY2(got && *got == a, dartcatch::model::to_string(a).c_str());
    }
  }

  void clickOutsideTheScoringAreaEmitsNothing() {
    auto picker = make();
    QSignalSpy spy(picker.get(), &dartcatch::ui::TargetPicker::targetChosen);
    // On the number ring (between double ring and face edge), and off the board.
    const double r = 0.5 * (0.170 + 0.2255);
    QTest::mouseClick(picker.get(), Qt::LeftButton, {},
                      picker->to_widget(dartcatch::Vec2(0, r)).toPoint());
    QTest::mouseClick(picker.get(), Qt::LeftButton, {}, QPoint(2, 2));
    QCOMPARE(spy.count(), 0);
  }

  void hoverHighlightsTheAreaUnderTheMouse() {
    auto picker = make();
    const TargetArea t5{Ring::kTriple, 5};
    QTest::mouseMove(picker.get(),
                     picker->to_widget(picker->board().target_position(t5)).toPoint());
    QTRY_VERIFY(picker->hovered() == t5);
  }

  void keyboardEntry() {
    auto picker = make();
    QSignalSpy spy(picker.get(), &dartcatch::ui::TargetPicker::targetChosen);
    picker->setFocus();
    QTest::keyClicks(picker.get(), "d16");
    QCOMPARE(picker->typed(), QString("D16"));
    QTest::keyClick(picker.get(), Qt::Key_Return);
    QCOMPARE(spy.count(), 1);
    QVERIFY(spy.at(0).at(0).value<TargetArea>() == (TargetArea{Ring::kDouble, 16}));
    // An unknown name is not taken.
    QTest::keyClicks(picker.get(), "X9");
    QTest::keyClick(picker.get(), Qt::Key_Return);
    QCOMPARE(spy.count(), 1);
    // Arrows: → is the clockwise neighbour (16 → 8), ↓ one ring inwards (D → SO).
    QTest::keyClick(picker.get(), Qt::Key_Backspace);
    QTest::keyClick(picker.get(), Qt::Key_Backspace);
    QTest::keyClick(picker.get(), Qt::Key_Right);
    QVERIFY(picker->target() == (TargetArea{Ring::kDouble, 8}));
    QTest::keyClick(picker.get(), Qt::Key_Down);
    QVERIFY(picker->target() == (TargetArea{Ring::kOuterSingle, 8}));
  }

  void setTargetMarksWithoutEmitting() {
    auto picker = make();
    QSignalSpy spy(picker.get(), &dartcatch::ui::TargetPicker::targetChosen);
    picker->setTarget(TargetArea{Ring::kTriple, 19});
    QCOMPARE(spy.count(), 0);
    QVERIFY(picker->target() == (TargetArea{Ring::kTriple, 19}));
    picker->setTarget(TargetArea{Ring::kMiss, 0});
    QVERIFY(!picker->target().has_value());
  }

  void screenshot() {
    auto picker = make();
    picker->setTarget(TargetArea{Ring::kTriple, 20});
    QTest::mouseMove(
        picker.get(),
        picker->to_widget(picker->board().target_position(TargetArea{Ring::kDouble, 6})).toPoint());
    const QImage img = picker->grab().toImage();
    QVERIFY(img.save(dartcatch::ui_test::artifact_path("target_picker")));
    QVERIFY2(dartcatch::ui_test::pixel_stddev(img) > 20, "picker screenshot looks blank");
  }
};

dartcatch::ui_test::Register<PickerTest> reg;

}  // namespace

#include "picker_test.moc"
