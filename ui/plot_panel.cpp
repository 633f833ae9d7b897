#include "ui/plot_panel.hpp"

#include <QChartView>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <numbers>

#include "ui/signal_plot.hpp"
#include "ui/style.hpp"

namespace dartcatch::ui {
namespace {

constexpr double kMm = 1e3;
constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr int kForceChart = 2;

}  // namespace

std::vector<PlotChart> live_charts() {
  std::vector<PlotChart> c;
  const QColor e[3] = {QColor(0x60, 0xa5, 0xfa), QColor(0x34, 0xd3, 0x99),
                       QColor(0xfb, 0xbf, 0x24)};
  c.push_back({QObject::tr("Board position"),
               QObject::tr("x, y [mm]"),
               QObject::tr("φ [°]"),
               {{"x_d", "x_d", kMm, style::kSetpoint},
                {"y_d", "y_d", kMm, style::kSetpoint.darker(140)},
                {"x_est", "x_est", kMm, style::kEstimate},
                {"y_est", "y_est", kMm, style::kEstimate.darker(140)},
                {"φ_d", "φ_d", kDeg, QColor(0xfb, 0xbf, 0x24), false, false, true},
                {"φ_est", "φ_est", kDeg, QColor(0xf9, 0x73, 0x16), false, false, true}}});
  c.push_back({QObject::tr("Tracking error x_est − x_d"),
               QObject::tr("e_x, e_y [mm]"),
               QObject::tr("e_φ [mrad]"),
               {{"e_x", "e_x", kMm, e[0]},
                {"e_y", "e_y", kMm, e[1]},
                {"e_φ", "e_φ", 1e3, e[2], false, false, true}}});
  PlotChart forces{QObject::tr("Cable forces τ*"), QObject::tr("τ [N]"), {}, {}};
  PlotChart torques{QObject::tr("Motor torques T_d"), QObject::tr("T [N·m]"), {}, {}};
  for (int i = 0; i < kNumCables; ++i) {
    const std::string n = std::to_string(i + 1);
    forces.traces.push_back(
        {QString("τ%1").arg(i + 1), "τ" + n, 1.0, style::kCable[std::size_t(i)]});
    torques.traces.push_back(
        {QString("T%1").arg(i + 1), "T" + n, 1.0, style::kCable[std::size_t(i)]});
  }
  c.push_back(std::move(forces));
  c.push_back(std::move(torques));
  c.push_back({QObject::tr("Predicted impact point"),
               QObject::tr("x_p, y_p [mm]"),
               {},
               {{"x_p", "x_p", kMm, style::kImpact, false, true},
                {"y_p", "y_p", kMm, style::kPath, false, true}}});
  // In µm: the frame moves a few µm to tenths of a mm (a mm scale shows a flat line).
  c.push_back({QObject::tr("Frame vibration"),
               QObject::tr("sideways [µm]"),
               {},
               {{"frame", "frame", 1e6, QColor(0xa3, 0xe6, 0x35)}}});
  return c;
}

PlotPanel::PlotPanel(std::size_t capacity, QWidget* parent)
    : QWidget(parent), store_(std::max<std::size_t>(capacity, 16)) {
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
  plot_ = new SignalPlot(Qt::AlignRight, this);
  plot_->setStore(&store_);
  plot_->setRubberBandZoom(true);
  plot_->setCharts(live_charts());
  outer->addWidget(plot_, 1);
  add_signal_boxes();

  connect(plot_, &SignalPlot::framePainted, this, [this] { meter_.frame(); });
  connect(opengl_, &QCheckBox::toggled, plot_, &SignalPlot::setUseOpenGL);
  connect(reset, &QPushButton::clicked, this, [this] {
    plot_->resetZoom();
    refresh();
  });
  connect(pause_, &QCheckBox::toggled, this, [this](bool paused) {
    if (!paused) refresh();
  });
  connect(window_, &QDoubleSpinBox::valueChanged, this, [this] { refresh(); });
  connect(plot_, &SignalPlot::currentChanged, this, [this] { refresh(); });
  timer_ = new QTimer(this);
  // 15 Hz: enough to read a chart, and a chart frame (axis layout, path stroking) costs the GUI
  // thread as much as a 3D frame (docs/benchmarks.md, frame rate of the window).
  timer_->setInterval(66);
  connect(timer_, &QTimer::timeout, this, [this] {
    if ((dirty_ || store_.revision() != drawn_revision_) && !pause_->isChecked()) refresh();
  });
  timer_->start();
}

// One checkbox per trace, in its chart's bar, in the trace's colour.
void PlotPanel::add_signal_boxes() {
  for (int ci = 0; ci < plot_->chartCount(); ++ci) {
    QHBoxLayout* boxes = plot_->chartBar(ci);
    boxes->addWidget(new QLabel(tr("signals:"), this));
    const PlotChart& c = plot_->chart(ci);
    for (int k = 0; k < int(c.traces.size()); ++k) {
      auto* box = new QCheckBox(c.traces[std::size_t(k)].name, this);
      box->setChecked(true);
      box->setStyleSheet(
          QString("QCheckBox { color: %1 }").arg(c.traces[std::size_t(k)].color.name()));
      boxes->addWidget(box);
      connect(box, &QCheckBox::toggled, this, [this, ci, k](bool on) {
        plot_->setTraceVisible(ci, k, on);
        refresh();
      });
    }
    boxes->addStretch(1);
  }
}

void PlotPanel::append(std::span<const runtime::TelemetrySample> samples) {
  append_telemetry(store_, samples);
}

void PlotPanel::setForceLimits(double tau_min, double tau_max) {
  if (tau_min == tau_min_ && tau_max == tau_max_) return;
  tau_min_ = tau_min;
  tau_max_ = tau_max;
  std::vector<std::pair<QString, double>> lines;
  if (tau_max > tau_min) lines = {{"τ_min", tau_min}, {"τ_max", tau_max}};
  plot_->setHorizontalLines(kForceChart, std::move(lines));
  dirty_ = true;
}

std::size_t PlotPanel::size() const {
  return store_.all().empty() ? 0 : store_.all().front().size();
}

bool PlotPanel::paused() const { return pause_->isChecked(); }
void PlotPanel::setPaused(bool paused) { pause_->setChecked(paused); }

void PlotPanel::clear() {
  store_.clear();
  refresh();
}

int PlotPanel::pointCount(int chart, int signal) const { return plot_->pointCount(chart, signal); }
int PlotPanel::chartCount() const { return plot_->chartCount(); }
void PlotPanel::showChart(int chart) { plot_->showChart(chart); }
QWidget* PlotPanel::chartWidget(int chart) const { return plot_->chartView(chart); }

void PlotPanel::refresh() {
  dirty_ = false;
  drawn_revision_ = store_.revision();
  // The last `window` seconds of the samples kept.
  const double t1 = to_seconds(store_.end_ns());
  const double t0 = std::max(to_seconds(store_.begin_ns()), t1 - window_->value());
  plot_->setRange(t0, t1);
  plot_->refresh();
}

}  // namespace dartcatch::ui
