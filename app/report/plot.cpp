#include "report/plot.hpp"

#include <QFont>
#include <QGuiApplication>
#include <QImage>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace dartcatch::report {
namespace {

// Text rendering needs a QGuiApplication; a headless command has none, so make an offscreen one.
void ensure_gui_application() {
  if (QGuiApplication::instance() != nullptr) return;
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "dartcatch-report";
  static char* argv[] = {name, nullptr};
  static std::unique_ptr<QGuiApplication> app = std::make_unique<QGuiApplication>(argc, argv);
}

const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void finish() {
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
      const double pad = std::max(std::abs(hi) * 0.05, 1e-9);
      lo -= pad;
      hi += pad;
    }
  }
};

// "Nice" tick step: 1, 2 or 5 times a power of ten, about `n` ticks over the range.
double tick_step(double span, int n) {
  const double raw = span / n;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

QString tick_label(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0.0;
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return QString::number(v, 'f', std::min(decimals, 6));
}

// Plot frame with axes, ticks, labels and title; returns the data-to-pixel mapping.
struct Frame {
  QRectF area;
  Range xr, yr;
  QPointF map(double x, double y) const {
    return {area.left() + (x - xr.lo) / (xr.hi - xr.lo) * area.width(),
            area.bottom() - (y - yr.lo) / (yr.hi - yr.lo) * area.height()};
  }
};

Frame draw_frame(QPainter& p, const QRectF& panel, Range xr, Range yr, const std::string& title,
                 const std::string& x_label, const std::string& y_label, bool equal_aspect,
                 bool grid) {
  Frame f;
  f.area = panel.adjusted(70, 34, -16, -48);
  if (equal_aspect) {
    const double sx = f.area.width() / (xr.hi - xr.lo);
    const double sy = f.area.height() / (yr.hi - yr.lo);
    const double s = std::min(sx, sy);
    const double cx = 0.5 * (xr.lo + xr.hi), cy = 0.5 * (yr.lo + yr.hi);
    xr.lo = cx - 0.5 * f.area.width() / s;
    xr.hi = cx + 0.5 * f.area.width() / s;
    yr.lo = cy - 0.5 * f.area.height() / s;
    yr.hi = cy + 0.5 * f.area.height() / s;
  }
  f.xr = xr;
  f.yr = yr;

  QFont font("DejaVu Sans", 9);
  p.setFont(font);
  const QPen axis_pen(QColor("#333333"), 1.0);
  const QPen grid_pen(QColor("#e3e3e3"), 1.0);
  const double xs = tick_step(xr.hi - xr.lo, 6), ys = tick_step(yr.hi - yr.lo, 6);
  for (double x = std::ceil(xr.lo / xs) * xs; x <= xr.hi + 1e-9 * xs; x += xs) {
    const QPointF a = f.map(x, yr.lo);
    if (grid) {
      p.setPen(grid_pen);
      p.drawLine(a, f.map(x, yr.hi));
    }
    p.setPen(axis_pen);
    p.drawLine(a, a + QPointF(0, 4));
    p.drawText(QRectF(a.x() - 40, a.y() + 5, 80, 16), Qt::AlignHCenter | Qt::AlignTop,
               tick_label(x, xs));
  }
  for (double y = std::ceil(yr.lo / ys) * ys; y <= yr.hi + 1e-9 * ys; y += ys) {
    const QPointF a = f.map(xr.lo, y);
    if (grid) {
      p.setPen(grid_pen);
      p.drawLine(a, f.map(xr.hi, y));
    }
    p.setPen(axis_pen);
    p.drawLine(a, a - QPointF(4, 0));
    p.drawText(QRectF(a.x() - 66, a.y() - 8, 60, 16), Qt::AlignRight | Qt::AlignVCenter,
               tick_label(y, ys));
  }
  p.setPen(axis_pen);
  p.setBrush(Qt::NoBrush);
  p.drawRect(f.area);
  p.drawText(QRectF(f.area.left(), f.area.bottom() + 22, f.area.width(), 18), Qt::AlignHCenter,
             QString::fromStdString(x_label));
  p.save();
  p.translate(panel.left() + 14, f.area.center().y());
  p.rotate(-90);
  p.drawText(QRectF(-f.area.height() / 2, -10, f.area.height(), 18), Qt::AlignHCenter,
             QString::fromStdString(y_label));
  p.restore();
  QFont bold = font;
  bold.setBold(true);
  bold.setPointSize(10);
  p.setFont(bold);
  p.drawText(QRectF(panel.left(), panel.top() + 8, panel.width(), 20), Qt::AlignHCenter,
             QString::fromStdString(title));
  p.setFont(font);
  return f;
}

void draw_legend(QPainter& p, const QRectF& area,
                 const std::vector<std::pair<QString, QColor>>& entries, bool boxes) {
  if (entries.empty()) return;
  const QFontMetricsF fm(p.font());
  double w = 0;
  for (const auto& e : entries) w = std::max(w, fm.horizontalAdvance(e.first));
  const QRectF box(area.right() - w - 40, area.top() + 6, w + 34,
                   8 + 16.0 * static_cast<double>(entries.size()));
  p.setPen(QPen(QColor("#999999"), 1.0));
  p.setBrush(QColor(255, 255, 255, 225));
  p.drawRect(box);
  double y = box.top() + 12;
  for (const auto& [label, color] : entries) {
    if (boxes) {
      p.setPen(Qt::NoPen);
      p.setBrush(color);
      p.drawRect(QRectF(box.left() + 6, y - 5, 14, 10));
    } else {
      p.setPen(QPen(color, 2.0));
      p.drawLine(QPointF(box.left() + 6, y), QPointF(box.left() + 22, y));
    }
    p.setPen(QColor("#222222"));
    p.drawText(QPointF(box.left() + 27, y + 4), label);
    y += 16;
  }
}

void save_image(const QImage& img, const std::string& path) {
  if (!img.save(QString::fromStdString(path), "PNG")) {
    throw std::runtime_error("cannot write the image " + path);
  }
}

}  // namespace

void save_plots(const std::string& png_path, const std::vector<LinePlot>& panels, int columns,
                int panel_width, int panel_height) {
  ensure_gui_application();
  columns = std::max(1, columns);
  const int n = static_cast<int>(panels.size());
  const int rows = std::max(1, (n + columns - 1) / columns);
  QImage img(columns * panel_width, rows * panel_height, QImage::Format_ARGB32);
  img.fill(Qt::white);
  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing);
  for (int k = 0; k < n; ++k) {
    const LinePlot& plot = panels[static_cast<std::size_t>(k)];
    const QRectF panel((k % columns) * panel_width, (k / columns) * panel_height, panel_width,
                       panel_height);
    Range xr, yr;
    for (const Series& s : plot.series) {
      for (double v : s.x) xr.add(v);
      for (double v : s.y) yr.add(v);
    }
    xr.finish();
    yr.finish();
    const double pad = 0.04 * (yr.hi - yr.lo);
    yr.lo -= pad;
    yr.hi += pad;
    const Frame f = draw_frame(p, panel, xr, yr, plot.title, plot.x_label, plot.y_label,
                               plot.equal_aspect, true);
    p.save();
    p.setClipRect(f.area);
    std::vector<std::pair<QString, QColor>> legend;
    int color_index = 0;
    for (const Series& s : plot.series) {
      const QColor color(s.color.empty() ? kPalette[color_index++ % 10] : s.color.c_str());
      QPen pen(color, s.points ? 1.0 : 1.8);
      if (s.dashed) pen.setStyle(Qt::DashLine);
      p.setPen(pen);
      const std::size_t m = std::min(s.x.size(), s.y.size());
      if (s.points) {
        p.setBrush(color);
        for (std::size_t i = 0; i < m; ++i) {
          if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
            p.drawEllipse(f.map(s.x[i], s.y[i]), 2.5, 2.5);
          }
        }
      } else {
        QPainterPath path;
        bool open = false;
        for (std::size_t i = 0; i < m; ++i) {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
            open = false;
            continue;
          }
          const QPointF q = f.map(s.x[i], s.y[i]);
          if (open) {
            path.lineTo(q);
          } else {
            path.moveTo(q);
            open = true;
          }
        }
        p.setBrush(Qt::NoBrush);
        p.drawPath(path);
      }
      if (!s.name.empty()) legend.emplace_back(QString::fromStdString(s.name), color);
    }
    p.restore();
    draw_legend(p, f.area, legend, false);
  }
  p.end();
  save_image(img, png_path);
}

void save_maps(const std::string& png_path, const std::vector<CategoryMap>& panels, int columns,
               int panel_size) {
  ensure_gui_application();
  columns = std::max(1, columns);
  const int n = static_cast<int>(panels.size());
  const int rows = std::max(1, (n + columns - 1) / columns);
  const int legend_height = 40;
  QImage img(columns * panel_size, rows * panel_size + legend_height, QImage::Format_ARGB32);
  img.fill(Qt::white);
  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing, false);
  for (int k = 0; k < n; ++k) {
    const CategoryMap& m = panels[static_cast<std::size_t>(k)];
    const QRectF panel((k % columns) * panel_size, (k / columns) * panel_size, panel_size,
                       panel_size);
    Range xr, yr;
    xr.add(m.x_min);
    xr.add(m.x_max);
    yr.add(m.y_min);
    yr.add(m.y_max);
    xr.finish();
    yr.finish();
    const Frame f = draw_frame(p, panel, xr, yr, m.title, m.x_label, m.y_label, true, false);
    const double dx = (m.x_max - m.x_min) / std::max(1, m.nx);
    const double dy = (m.y_max - m.y_min) / std::max(1, m.ny);
    p.setPen(Qt::NoPen);
    for (int j = 0; j < m.ny; ++j) {
      for (int i = 0; i < m.nx; ++i) {
        const std::size_t idx = static_cast<std::size_t>(j) * static_cast<std::size_t>(m.nx) +
                                static_cast<std::size_t>(i);
        if (idx >= m.cells.size()) continue;
        const int c = m.cells[idx];
        if (c < 0 || c >= static_cast<int>(m.legend.size())) continue;
        p.setBrush(QColor(m.legend[static_cast<std::size_t>(c)].second.c_str()));
        const QPointF a = f.map(m.x_min + i * dx, m.y_min + (j + 1) * dy);
        const QPointF b = f.map(m.x_min + (i + 1) * dx, m.y_min + j * dy);
        p.drawRect(QRectF(a, b).adjusted(0, 0, 0.6, 0.6));
      }
    }
    p.setPen(QPen(QColor("#333333"), 1.0));
    p.setBrush(Qt::NoBrush);
    p.drawRect(f.area);
  }
  // One shared legend row along the bottom (all panels use the same categories).
  if (!panels.empty()) {
    QFont font("DejaVu Sans", 9);
    p.setFont(font);
    double x = 16;
    const double y = rows * panel_size + legend_height / 2.0;
    for (const auto& [label, color] : panels.front().legend) {
      p.setPen(Qt::NoPen);
      p.setBrush(QColor(color.c_str()));
      p.drawRect(QRectF(x, y - 6, 14, 12));
      p.setPen(QColor("#222222"));
      const QString text = QString::fromStdString(label);
      p.drawText(QPointF(x + 19, y + 4), text);
      x += 40 + QFontMetricsF(font).horizontalAdvance(text);
    }
  }
  p.end();
  save_image(img, png_path);
}

}  // namespace dartcatch::report
