// ui/style helpers: read-outs never show "-0.0".
#include "ui/style.hpp"

#include <QTest>

#include "ui_test.hpp"

namespace {

class StyleTest : public QObject {
  Q_OBJECT

 private slots:
  void fixedNeverPrintsMinusZero() {
    using dartcatch::ui::style::fixed;
    QCOMPARE(fixed(-0.00004, 1), QString("0.0"));
    QCOMPARE(fixed(-0.0, 1), QString("0.0"));
    QCOMPARE(fixed(-0.04, 1, 6), QString("   0.0"));
    QCOMPARE(fixed(-0.05001, 1), QString("-0.1"));
    QCOMPARE(fixed(12.345, 2, 7), QString("  12.35"));
    QCOMPARE(fixed(-3.0, 0), QString("-3"));
    QCOMPARE(fixed(-0.4, 0), QString("0"));
  }
};

dartcatch::ui_test::Register<StyleTest> reg;

}  // namespace

#include "style_test.moc"
