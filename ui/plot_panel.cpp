#include "ui/plot_panel.hpp"

#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLegend>
#include <QLineSeries>
#include <QMouseEvent>
#include <QPushButton>
#include <QScatterSeries>
#include <QTabWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "ui/style.hpp"

namespace dartcatch::ui {
namespace {

/// The 1-2-5 step nearest above `raw` (> 0): 0.5, 1, 2, 5, 10 …
double nice_step(double raw) {
  if (!(raw > 0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

// A changed tick interval lays the axis out again: only when it changes.
void set_tick_interval(QValueAxis* axis, double step) {
  if (axis->tickInterval() != step) axis->setTickInterval(step);
}

constexpr int kMaxBuckets = 700;  // min/max pairs per series and refresh: ≤ 1400 points
constexpr double kMm = 1e3;
constexpr double kDeg = 180.0 / std::numbers::pi;

const QColor kCable[kNumCables] = {
    QColor(0x60, 0xa5, 0xfa), QColor(0x34, 0xd3, 0x99),
    QColor(0xfb, 0xbf, 0x24), QColor(0xf8, 0x71, 0x71),
    QColor(0xc0, 0x84, 0xfc), QColor(0xe5, 0xe7, 0xeb)};  // 6: light grey (teal was τ2's twin)

// Chart views whose rubber-band zoom marks the chart as zoomed (auto-scroll stops).
class ZoomView : public QChartView {
 public:
  ZoomView(QChart* chart, bool* zoomed) : QChartView(chart), zoomed_(zoomed) {
    setRubberBand(QChartView::RectangleRubberBand);
    setRenderHint(QPainter::Antialiasing);
  }

 protected:
  void mouseReleaseEvent(QMouseEvent* e) override {
    if (e->button() == Qt::LeftButton) *zoomed_ = true;
    if (e->button() == Qt::RightButton) {  // right click: back to the live window
      *zoomed_ = false;
      return;
    }
    QChartView::mouseReleaseEvent(e);
  }

 private:
  bool* zoomed_;
};

}  // namespace

PlotPanel::PlotPanel(std::size_t capacity, QWidget* parent)
    : QWidget(parent), ring_(std::max<std::size_t>(capacity, 16)) {
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(6, 4, 6, 4);
  outer->setSpacing(4);
  auto* bar = new QHBoxLayout;
  pause_ = new QCheckBox(tr("Pause"), this);
  pause_->setToolTip(tr("Freeze the plots (samples keep being recorded)"));
  window_ = new QDoubleSpinBox(this);
  window_->setRange(0.5, double(capacity) / 1000.0);
  window_->setValue(std::min(10.0, window_->maximum()));
  window_->setSuffix(" s");
  window_->setDecimals(1);
  window_->setToolTip(tr("Time window shown [s]"));
  opengl_ = new QCheckBox(tr("OpenGL series"), this);
  opengl_->setToolTip(tr("Draw the series with OpenGL acceleration (QXYSeries::setUseOpenGL)"));
  auto* reset = new QPushButton(tr("Reset zoom"), this);
  reset->setToolTip(tr("Back to the live window (also: right click in a chart)"));
  bar->addWidget(pause_);
  bar->addSpacing(12);
  bar->addWidget(new QLabel(tr("window"), this));
  bar->addWidget(window_);
  bar->addSpacing(12);
  bar->addWidget(opengl_);
  bar->addStretch(1);
  bar->addWidget(new QLabel(tr("drag: zoom · right click: live"), this));
  bar->addWidget(reset);
  outer->addLayout(bar);
  charts_.reserve(8);  // ZoomView keeps &Chart::zoomed
  tabs_ = new QTabWidget(this);
  tabs_->setDocumentMode(true);
  outer->addWidget(tabs_, 1);

  using S = runtime::TelemetrySample;
  {
    Chart& c = add_chart(tr("Board position"), tr("x, y [mm]"), tr("φ [°]"));
    add_signal(c, "x_d", style::kSetpoint, [](const S& s) { return s.setpoint[0] * kMm; });
    add_signal(c, "y_d", style::kSetpoint.darker(140),
               [](const S& s) { return s.setpoint[1] * kMm; });
    add_signal(c, "x_est", style::kEstimate, [](const S& s) { return s.pose[0] * kMm; });
    add_signal(c, "y_est", style::kEstimate.darker(140),
               [](const S& s) { return s.pose[1] * kMm; });
    add_signal(
        c, "φ_d", QColor(0xfb, 0xbf, 0x24), [](const S& s) { return s.setpoint[2] * kDeg; }, {},
        false, true);
    add_signal(
        c, "φ_est", QColor(0xf9, 0x73, 0x16), [](const S& s) { return s.pose[2] * kDeg; }, {},
        false, true);
  }
  {
    Chart& c = add_chart(tr("Tracking error x_est − x_d"), tr("e_x, e_y [mm]"), tr("e_φ [mrad]"));
    add_signal(c, "e_x", QColor(0x60, 0xa5, 0xfa), [](const S& s) { return s.error[0] * kMm; });
    add_signal(c, "e_y", QColor(0x34, 0xd3, 0x99), [](const S& s) { return s.error[1] * kMm; });
    add_signal(
        c, "e_φ", QColor(0xfb, 0xbf, 0x24), [](const S& s) { return s.error[2] * 1e3; }, {}, false,
        true);
  }
  {
    Chart& c = add_chart(tr("Cable forces τ*"), tr("τ [N]"));
    for (int i = 0; i < kNumCables; ++i) {
      add_signal(c, QString("τ%1").arg(i + 1), kCable[i],
                 [i](const S& s) { return s.cable_force[i]; });
    }
    for (QXYSeries** lim : {&c.limit_lo, &c.limit_hi}) {
      auto* l = new QLineSeries;
      l->setName(lim == &c.limit_lo ? "τ_min" : "τ_max");
      QPen pen(style::kFault, 1.2, Qt::DashLine);
      l->setPen(pen);
      c.chart->addSeries(l);
      l->attachAxis(c.x);
      l->attachAxis(c.y);
      *lim = l;
    }
  }
  {
    Chart& c = add_chart(tr("Motor torques T_d"), tr("T [N·m]"));
    for (int i = 0; i < kNumCables; ++i) {
      add_signal(c, QString("T%1").arg(i + 1), kCable[i],
                 [i](const S& s) { return s.motor_torque[i]; });
    }
  }
  {
    Chart& c = add_chart(tr("Predicted impact point"), tr("x_p, y_p [mm]"));
    auto valid = [](const S& s) { return s.impact_valid; };
    add_signal(
        c, "x_p", style::kImpact, [](const S& s) { return s.predicted_impact.x() * kMm; }, valid,
        true);
    add_signal(
        c, "y_p", style::kPath, [](const S& s) { return s.predicted_impact.y() * kMm; }, valid,
        true);
  }
  {
    // In µm: the frame moves a few µm to tenths of a mm (a mm scale shows a flat line).
    Chart& c = add_chart(tr("Frame vibration"), tr("sideways [µm]"));
    add_signal(c, "frame", QColor(0xa3, 0xe6, 0x35),
               [](const S& s) { return s.frame_displacement * 1e6; });
  }

  connect(opengl_, &QCheckBox::toggled, this, [this](bool on) {
    for (Chart& c : charts_) {
      for (Signal& s : c.signals_) s.series->setUseOpenGL(on);
    }
  });
  connect(reset, &QPushButton::clicked, this, [this] {
    for (Chart& c : charts_) {
      c.zoomed = false;
      c.chart->zoomReset();
    }
    dirty_ = true;
    refresh();
  });
  connect(pause_, &QCheckBox::toggled, this, [this](bool paused) {
    if (!paused) refresh();
  });
  connect(window_, &QDoubleSpinBox::valueChanged, this, [this] {
    dirty_ = true;
    refresh();
  });
  connect(tabs_, &QTabWidget::currentChanged, this, [this] {
    dirty_ = true;
    refresh();
  });
  timer_ = new QTimer(this);
  // 15 Hz: enough to read a chart, and a chart frame (axis layout, path stroking) costs the GUI
  // thread as much as a 3D frame (docs/benchmarks.md, frame rate of the window).
  timer_->setInterval(66);
  connect(timer_, &QTimer::timeout, this, [this] {
    if (dirty_ && !pause_->isChecked()) refresh();
  });
  timer_->start();
}

PlotPanel::Chart& PlotPanel::add_chart(const QString& title, const QString& y_label,
                                       const QString& y2_label) {
  Chart c;
  c.chart = new QChart;
  c.chart->setTheme(QChart::ChartThemeDark);
  c.chart->setBackgroundBrush(style::kBackground);
  c.chart->setPlotAreaBackgroundVisible(false);
  c.chart->setMargins(QMargins(4, 4, 4, 4));
  c.chart->setTitle(title);
  QFont tf = c.chart->titleFont();
  tf.setPointSizeF(9.5);
  tf.setBold(true);
  c.chart->setTitleFont(tf);
  c.chart->legend()->setAlignment(Qt::AlignRight);
  c.chart->legend()->setLabelColor(style::kText);
  c.chart->setAnimationOptions(QChart::NoAnimation);
  auto style_axis = [](QValueAxis* a, const QString& label) {
    style::value_axis(a, label);
    // Ticks on multiples of a 1-2-5 step (refresh() sets the step); from the first frame on.
    a->setTickType(QValueAxis::TicksDynamic);
    a->setTickAnchor(0.0);
    a->setTickInterval(1.0);
  };
  c.x = new QValueAxis;
  style_axis(c.x, tr("engine time [s]"));
  c.y = new QValueAxis;
  style_axis(c.y, y_label);
  c.chart->addAxis(c.x, Qt::AlignBottom);
  c.chart->addAxis(c.y, Qt::AlignLeft);
  if (!y2_label.isEmpty()) {
    c.y2 = new QValueAxis;
    style_axis(c.y2, y2_label);
    c.y2->setGridLineVisible(false);
    c.chart->addAxis(c.y2, Qt::AlignRight);
  }
  charts_.push_back(c);
  Chart& ref = charts_.back();
  // The view keeps a pointer to `zoomed`: charts_ must not reallocate (reserve below).
  ref.view = new ZoomView(ref.chart, &ref.zoomed);
  ref.view->viewport()->installEventFilter(this);  // counts the frames drawn
  auto* page = new QWidget;
  auto* layout = new QVBoxLayout(page);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  auto* boxes = new QHBoxLayout;
  boxes->setObjectName("signals");
  boxes->addWidget(new QLabel(tr("signals:"), page));
  boxes->addStretch(1);
  layout->addLayout(boxes);
  layout->addWidget(ref.view, 1);
  tabs_->addTab(page, title);
  return ref;
}

void PlotPanel::add_signal(Chart& c, const QString& name, const QColor& color,
                           std::function<double(const runtime::TelemetrySample&)> value,
                           std::function<bool(const runtime::TelemetrySample&)> valid, bool scatter,
                           bool right_axis) {
  QXYSeries* s = nullptr;
  if (scatter) {
    auto* sc = new QScatterSeries;
    sc->setMarkerSize(4.0);
    sc->setBorderColor(color);
    s = sc;
  } else {
    s = new QLineSeries;
    s->setPen(QPen(color, 1.4));
  }
  s->setName(name);
  s->setColor(color);
  c.chart->addSeries(s);
  s->attachAxis(c.x);
  s->attachAxis(right_axis && c.y2 ? c.y2 : c.y);
  Signal sig;
  sig.series = s;
  sig.value = std::move(value);
  sig.valid = std::move(valid);
  sig.right_axis = right_axis && c.y2;
  // Checkbox in the chart's page, before the stretch.
  QWidget* page = c.view->parentWidget();
  auto* boxes = page->findChild<QHBoxLayout*>("signals");
  sig.box = new QCheckBox(name, page);
  sig.box->setChecked(true);
  sig.box->setStyleSheet(QString("QCheckBox { color: %1 }").arg(color.name()));
  boxes->insertWidget(boxes->count() - 1, sig.box);
  connect(sig.box, &QCheckBox::toggled, s, [this, s](bool on) {
    s->setVisible(on);
    dirty_ = true;
    refresh();
  });
  c.signals_.push_back(std::move(sig));
}

const runtime::TelemetrySample& PlotPanel::at(std::size_t i) const {
  return ring_[(head_ + ring_.size() - count_ + i) % ring_.size()];
}

void PlotPanel::append(std::span<const runtime::TelemetrySample> samples) {
  for (const auto& s : samples) {
    ring_[head_] = s;
    head_ = (head_ + 1) % ring_.size();
    count_ = std::min(count_ + 1, ring_.size());
  }
  if (!samples.empty()) dirty_ = true;
}

void PlotPanel::setForceLimits(double tau_min, double tau_max) {
  if (tau_min == tau_min_ && tau_max == tau_max_) return;
  tau_min_ = tau_min;
  tau_max_ = tau_max;
  dirty_ = true;
}

bool PlotPanel::paused() const { return pause_->isChecked(); }
void PlotPanel::setPaused(bool paused) { pause_->setChecked(paused); }

void PlotPanel::clear() {
  count_ = 0;
  head_ = 0;
  dirty_ = true;
  refresh();
}

int PlotPanel::pointCount(int chart, int signal) const {
  return int(charts_.at(std::size_t(chart)).signals_.at(std::size_t(signal)).series->count());
}

bool PlotPanel::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::Paint) meter_.frame();
  return QWidget::eventFilter(watched, event);
}

void PlotPanel::showChart(int chart) { tabs_->setCurrentIndex(chart); }
QWidget* PlotPanel::chartWidget(int chart) const { return charts_.at(std::size_t(chart)).view; }

void PlotPanel::refresh() {
  dirty_ = false;
  if (count_ == 0) {
    for (Chart& c : charts_) {
      for (Signal& s : c.signals_) s.series->clear();
    }
    return;
  }
  const double t1 = at(count_ - 1).time;
  const double t0 = std::max(at(0).time, t1 - window_->value());
  // First sample in the window (times are ordered).
  std::size_t lo = 0, hi = count_;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (at(mid).time < t0)
      lo = mid + 1;
    else
      hi = mid;
  }
  const std::size_t first = lo, n = count_ - first;
  const int current = tabs_->currentIndex();
  for (int ci = 0; ci < int(charts_.size()); ++ci) {
    Chart& c = charts_[std::size_t(ci)];
    if (ci != current && tabs_->isVisible()) continue;  // hidden tabs update when shown
    double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
    double y2min = ymin, y2max = -ymin;
    for (Signal& s : c.signals_) {
      QList<QPointF> pts;
      if (s.box->isChecked() && n > 0) {
        // One min/max pair per two pixels of the plot: no more points than pixels.
        const auto px = std::size_t(std::max(2.0, c.chart->plotArea().width()));
        const std::size_t buckets = std::min({std::size_t(kMaxBuckets), px / 2, n});
        pts.reserve(qsizetype(2 * buckets));
        for (std::size_t b = 0; b < buckets; ++b) {
          const std::size_t i0 = first + b * n / buckets, i1 = first + (b + 1) * n / buckets;
          std::size_t imin = i0, imax = i0;
          double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
          bool any = false;
          for (std::size_t i = i0; i < i1; ++i) {
            const auto& smp = at(i);
            if (s.valid && !s.valid(smp)) continue;
            const double v = s.value(smp);
            if (!std::isfinite(v)) continue;
            any = true;
            if (v < vmin) {
              vmin = v;
              imin = i;
            }
            if (v > vmax) {
              vmax = v;
              imax = i;
            }
          }
          if (!any) continue;
          const std::size_t a = std::min(imin, imax), z = std::max(imin, imax);
          pts.append(QPointF(at(a).time, a == imin ? vmin : vmax));
          if (z != a) pts.append(QPointF(at(z).time, z == imin ? vmin : vmax));
          double& mn = s.right_axis ? y2min : ymin;
          double& mx = s.right_axis ? y2max : ymax;
          mn = std::min(mn, vmin);
          mx = std::max(mx, vmax);
        }
      }
      s.series->replace(pts);
    }
    if (c.limit_lo) {
      c.limit_lo->replace(QList<QPointF>{{t0, tau_min_}, {t1, tau_min_}});
      c.limit_hi->replace(QList<QPointF>{{t0, tau_max_}, {t1, tau_max_}});
      if (tau_max_ > tau_min_) {
        ymin = std::min(ymin, tau_min_);
        ymax = std::max(ymax, tau_max_);
      }
    }
    if (c.zoomed) continue;
    c.x->setRange(t0, std::max(t1, t0 + 1e-3));
    // Time ticks on round seconds (about five per window), not at the window's edge.
    set_tick_interval(c.x, nice_step((t1 - t0) / 5.0));
    auto fit = [&](QValueAxis* axis, double mn, double mx) {
      if (!axis) return;
      if (!std::isfinite(mn) || !std::isfinite(mx)) {
        if (axis->min() != -1 || axis->max() != 1) axis->setRange(-1, 1);
        return;
      }
      // At least one unit (mm, °, N, N·m) tall: a signal at rest is a line at its value, not
      // noise blown up to ±0.002.
      const double mid = 0.5 * (mn + mx), half = std::max(0.5 * (mx - mn), 0.5);
      const double pad = 0.08 * half;
      // A signal that is never negative (cable forces) keeps its axis at 0, not at −100.
      const double lo = mn >= 0.0 ? std::max(0.0, mid - half - pad) : mid - half - pad;
      const double hi = mid + half + pad;
      // Round ends and ticks on a 1-2-5 step (QValueAxis::applyNiceNumbers can end up with
      // 133.3-wide ticks whose labels are elided).
      const double step = nice_step((hi - lo) / 4.0);
      const double a = std::floor(lo / step) * step, b = std::ceil(hi / step) * step;
      if (axis->min() != a || axis->max() != b) axis->setRange(a, b);  // else no axis re-layout
      set_tick_interval(axis, step);
    };
    fit(c.y, ymin, ymax);
    fit(c.y2, y2min, y2max);
  }
}

}  // namespace dartcatch::ui
