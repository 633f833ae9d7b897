// The report figures are drawn headless and are not blank.

#include "report/plot.hpp"

#include <gtest/gtest.h>

#include <QColor>
#include <QImage>
#include <cmath>
#include <filesystem>

namespace dartcatch::report {
namespace {

// Fraction of pixels with the given colour (to within a small tolerance).
double fraction_of(const QImage& img, QColor c) {
  long n = 0;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const QColor p = img.pixelColor(x, y);
      if (std::abs(p.red() - c.red()) + std::abs(p.green() - c.green()) +
              std::abs(p.blue() - c.blue()) <
          30) {
        ++n;
      }
    }
  }
  return static_cast<double>(n) / (img.width() * img.height());
}

TEST(Plot, LinePlotDrawsItsSeries) {
  const auto path = std::filesystem::temp_directory_path() / "dartcatch_plot_test.png";
  LinePlot plot{"sine", "t [s]", "y [1]", {}, false};
  Series s{"sin", {}, {}, "#d62728", false, false};
  for (int i = 0; i <= 200; ++i) {
    s.x.push_back(i * 0.01);
    s.y.push_back(std::sin(i * 0.05));
  }
  plot.series.push_back(s);
  save_plots(path.string(), {plot, plot}, 2, 400, 300);
  QImage img(QString::fromStdString(path.string()));
  ASSERT_FALSE(img.isNull());
  EXPECT_EQ(img.width(), 800);
  EXPECT_EQ(img.height(), 300);
  EXPECT_GT(fraction_of(img, QColor("#d62728")), 0.002);  // the curve is there
  EXPECT_GT(fraction_of(img, Qt::white), 0.5);            // and it is not a solid fill
}

TEST(Plot, CategoryMapFillsCells) {
  const auto path = std::filesystem::temp_directory_path() / "dartcatch_map_test.png";
  CategoryMap m;
  m.title = "map";
  m.x_min = -1, m.x_max = 1, m.y_min = -1, m.y_max = 1, m.nx = 20, m.ny = 20;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) m.cells.push_back(i < 10 ? 0 : 1);
  m.legend = {{"left", "#2ca02c"}, {"right", "#d62728"}};
  save_maps(path.string(), {m}, 1, 300);
  QImage img(QString::fromStdString(path.string()));
  ASSERT_FALSE(img.isNull());
  EXPECT_GT(fraction_of(img, QColor("#2ca02c")), 0.15);
  EXPECT_GT(fraction_of(img, QColor("#d62728")), 0.15);
}

TEST(Plot, UnwritablePathIsAnError) {
  EXPECT_THROW(save_plots("/nonexistent-dir/x.png", {LinePlot{}}), std::runtime_error);
}

}  // namespace
}  // namespace dartcatch::report
