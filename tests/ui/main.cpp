// Runs every registered Qt Test object (tests/ui/*.cpp) in one QApplication. Under ctest this
// runs inside xvfb-run (tests/CMakeLists.txt) so that QOpenGLWidget gets a real GLX context.
#include <QApplication>
#include <QDir>
#include <QStandardPaths>
#include <QTest>
#include <cmath>
#include <set>

#include "ui/board_view_3d.hpp"
#include "ui/style.hpp"
#include "ui_test.hpp"

namespace dartcatch::ui_test {

std::vector<Factory>& registry() {
  static std::vector<Factory> r;
  return r;
}

const config::Config& shipped_config() {
  static const config::Config c = config::load_config(DARTCATCH_SOURCE_DIR "/resources/config");
  return c;
}

QString artifact_path(const QString& name) {
  QDir().mkpath(DARTCATCH_ARTIFACT_DIR);
  return QStringLiteral(DARTCATCH_ARTIFACT_DIR "/") + name + ".png";
}

double pixel_stddev(const QImage& image) {
  const QImage g = image.convertToFormat(QImage::Format_Grayscale8);
  double sum = 0, sum2 = 0;
  const double n = double(g.width()) * g.height();
  for (int y = 0; y < g.height(); ++y) {
    const uchar* row = g.constScanLine(y);
    for (int x = 0; x < g.width(); ++x) {
      sum += row[x];
      sum2 += double(row[x]) * row[x];
    }
  }
  if (n <= 0) return 0;
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
}

int distinct_colors(const QImage& image, int cap) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  std::set<unsigned> seen;
  for (int y = 0; y < rgb.height(); y += 2) {
    const auto* row = reinterpret_cast<const QRgb*>(rgb.constScanLine(y));
    for (int x = 0; x < rgb.width(); x += 2) {
      const QRgb c = row[x];
      seen.insert(((qRed(c) >> 4) << 8) | ((qGreen(c) >> 4) << 4) | (qBlue(c) >> 4));
      if (int(seen.size()) >= cap) return cap;
    }
  }
  return int(seen.size());
}

}  // namespace dartcatch::ui_test

int main(int argc, char** argv) {
  QStandardPaths::setTestModeEnabled(true);  // user config of the tuning panel in a test folder
  dartcatch::ui::set_default_gl_format();
  QApplication app(argc, argv);
  app.setApplicationName("dartcatch-test");
  dartcatch::ui::style::apply(app);
  // DARTCATCH_UI_TEST=CLASS runs that test object alone (its functions may then be named as
  // Qt Test's arguments, which every object is given).
  const QString only = qEnvironmentVariable("DARTCATCH_UI_TEST");
  int failures = 0;
  for (const auto& make : dartcatch::ui_test::registry()) {
    const std::unique_ptr<QObject> test = make();
    if (!only.isEmpty() && only != test->metaObject()->className()) continue;
    failures += QTest::qExec(test.get(), argc, argv);
  }
  return failures == 0 ? 0 : 1;
}
