#include "ui/signal_plot.hpp"

#include <QChart>
#include <QChartView>
#include <QHBoxLayout>
#include <QLegend>
#include <QLineSeries>
#include <QMouseEvent>
#include <QScatterSeries>
#include <QTabWidget>
#include <QVBoxLayout>
#include <QValueAxis>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <limits>

#include "ui/style.hpp"

namespace dartcatch::ui {
namespace {

constexpr int kMaxBuckets = 700;  // min/max pairs per trace and refresh: ≤ 1400 points

/// The 1-2-5 step nearest above `raw` (> 0): 0.5, 1, 2, 5, 10 …
double nice_step(double raw) {
  if (!(raw > 0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

// A changed tick interval or range lays the axis out again: only when it changes. The order
// keeps the tick count small in between (a wide range at a fine old step makes thousands of
// tick items): a coarser step before the range, a finer one after it.
void set_axis(QValueAxis* axis, double lo, double hi, double step) {
  const bool coarser = step > axis->tickInterval();
  if (coarser) axis->setTickInterval(step);
  if (axis->min() != lo || axis->max() != hi) axis->setRange(lo, hi);
  if (!coarser && axis->tickInterval() != step) axis->setTickInterval(step);
}

// Round ends and ticks on a 1-2-5 step, at least one unit (mm, °, N, N·m) tall: a signal at
// rest is a line at its value, not noise blown up to ±0.002; a signal never negative (cable
// forces) keeps its axis at 0.
void fit_axis(QValueAxis* axis, double mn, double mx) {
  if (axis == nullptr) return;
  if (!std::isfinite(mn) || !std::isfinite(mx)) {
    set_axis(axis, -1, 1, 0.5);
    return;
  }
  const double mid = 0.5 * (mn + mx), half = std::max(0.5 * (mx - mn), 0.5);
  const double pad = 0.08 * half;
  const double lo = mn >= 0.0 ? std::max(0.0, mid - half - pad) : mid - half - pad;
  const double hi = mid + half + pad;
  const double step = nice_step((hi - lo) / 4.0);
  set_axis(axis, std::floor(lo / step) * step, std::ceil(hi / step) * step, step);
}

QValueAxis* make_axis(const QString& label) {
  auto* a = new QValueAxis;
  style::value_axis(a, label);
  a->setTickType(QValueAxis::TicksDynamic);  // multiples of a 1-2-5 step (refresh sets it)
  a->setTickAnchor(0.0);
  a->setTickInterval(1.0);
  return a;
}

QXYSeries* make_series(const PlotTrace& t) {
  if (t.scatter) {
    auto* sc = new QScatterSeries;
    sc->setMarkerSize(t.dashed ? 7.0 : 4.5);
    sc->setMarkerShape(t.dashed ? QScatterSeries::MarkerShapeRectangle
                                : QScatterSeries::MarkerShapeCircle);
    sc->setBorderColor(t.color);
    sc->setColor(t.dashed ? Qt::transparent : t.color);
    if (t.dashed) sc->setPen(QPen(t.color, 1.2));
    sc->setName(t.name);
    return sc;
  }
  auto* l = new QLineSeries;
  l->setPen(QPen(t.color, t.dashed ? 1.8 : 1.4, t.dashed ? Qt::DashLine : Qt::SolidLine));
  l->setColor(t.color);
  l->setName(t.name);
  return l;
}

// The min/max reduction of one trace over [i0, i1): per time bucket the extreme samples in
// time order; y range accumulated into mn, mx.
QList<QPointF> reduce(const SignalSeries& s, std::size_t i0, std::size_t i1, double t0, double t1,
                      int buckets, double scale, double& mn, double& mx) {
  QList<QPointF> pts;
  pts.reserve(qsizetype(std::min<std::size_t>(i1 - i0, std::size_t(2 * buckets))));
  const auto point = [&](std::size_t i) {
    const double v = s.v[i] * scale;
    mn = std::min(mn, v);
    mx = std::max(mx, v);
    return QPointF(to_seconds(s.t[i]), v);
  };
  if (i1 - i0 <= std::size_t(2 * buckets)) {
    for (std::size_t i = i0; i < i1; ++i) {
      if (std::isfinite(s.v[i])) pts.append(point(i));
    }
    return pts;
  }
  const double w = (t1 - t0) / buckets;
  std::size_t i = i0;
  for (int b = 0; b < buckets && i < i1; ++b) {
    const double end = t0 + (b + 1) * w;
    std::size_t imin = i1, imax = i1;
    for (; i < i1 && (to_seconds(s.t[i]) < end || b == buckets - 1); ++i) {
      if (!std::isfinite(s.v[i])) continue;
      if (imin == i1 || s.v[i] < s.v[imin]) imin = i;
      if (imax == i1 || s.v[i] > s.v[imax]) imax = i;
    }
    if (imin == i1) continue;
    const std::size_t a = std::min(imin, imax), z = std::max(imin, imax);
    pts.append(point(a));
    if (z != a) pts.append(point(z));
  }
  return pts;
}

}  // namespace

// A chart view that paints the owner's overlay over the plot area and hands the mouse to the
// owner's hooks (or, live, zooms with a rubber band).
class PlotChartView : public QChartView {
 public:
  PlotChartView(QChart* chart, SignalPlot* owner, std::size_t index)
      : QChartView(chart), owner_(owner), index_(index) {
    setRenderHint(QPainter::Antialiasing);
    if (owner_->rubber_band_) setRubberBand(QChartView::RectangleRubberBand);
  }

 protected:
  void drawForeground(QPainter* p, const QRectF& rect) override {
    QChartView::drawForeground(p, rect);
    if (owner_->hooks_.overlay) owner_->hooks_.overlay(p, chart());
  }
  void mousePressEvent(QMouseEvent* e) override {
    if (owner_->hooks_.mouse) return owner_->hooks_.mouse(e, time_at(e));
    QChartView::mousePressEvent(e);
  }
  void mouseMoveEvent(QMouseEvent* e) override {
    if (owner_->hooks_.mouse) return owner_->hooks_.mouse(e, time_at(e));
    QChartView::mouseMoveEvent(e);
  }
  void mouseDoubleClickEvent(QMouseEvent* e) override {
    if (owner_->hooks_.mouse) return owner_->hooks_.mouse(e, time_at(e));
    QChartView::mouseDoubleClickEvent(e);
  }
  void mouseReleaseEvent(QMouseEvent* e) override {
    if (owner_->rubber_band_) {
      bool& zoomed = owner_->charts_[index_].zoomed;
      if (e->button() == Qt::RightButton) {  // right click: back to the owner's range
        zoomed = false;
        owner_->refresh();
        return;
      }
      if (e->button() == Qt::LeftButton) zoomed = true;
    }
    QChartView::mouseReleaseEvent(e);
  }
  void wheelEvent(QWheelEvent* e) override {
    if (!owner_->hooks_.wheel) return QChartView::wheelEvent(e);
    owner_->hooks_.wheel(e, chart()->mapToValue(e->position()).x());
    e->accept();
  }

 private:
  double time_at(QMouseEvent* e) const { return chart()->mapToValue(e->position()).x(); }
  SignalPlot* owner_;
  std::size_t index_;
};

SignalPlot::SignalPlot(Qt::Alignment legend, QWidget* parent) : QWidget(parent), legend_(legend) {
  auto* v = new QVBoxLayout(this);
  v->setContentsMargins(0, 0, 0, 0);
  tabs_ = new QTabWidget(this);
  tabs_->setDocumentMode(true);
  v->addWidget(tabs_);
  connect(tabs_, &QTabWidget::currentChanged, this, [this](int i) {
    refresh();
    emit currentChanged(i);
  });
}

void SignalPlot::setCharts(std::vector<PlotChart> charts) {
  const int shown = std::max(0, currentChart());
  const QSignalBlocker block(tabs_);
  while (tabs_->count() > 0) {
    QWidget* w = tabs_->widget(0);
    tabs_->removeTab(0);
    delete w;
  }
  charts_.clear();
  charts_.reserve(charts.size());
  for (PlotChart& spec : charts) {
    Chart c;
    c.spec = std::move(spec);
    c.chart = new QChart;
    c.chart->setTheme(QChart::ChartThemeDark);
    c.chart->setBackgroundBrush(style::kBackground);
    c.chart->setPlotAreaBackgroundVisible(false);
    c.chart->setMargins(QMargins(4, 4, 4, 4));
    c.chart->setAnimationOptions(QChart::NoAnimation);
    c.chart->legend()->setAlignment(legend_);
    c.chart->legend()->setLabelColor(style::kText);
    c.x = make_axis(c.spec.x_label.isEmpty() ? tr("engine time [s]") : c.spec.x_label);
    c.y = make_axis(c.spec.y_label);
    c.chart->addAxis(c.x, Qt::AlignBottom);
    c.chart->addAxis(c.y, Qt::AlignLeft);
    if (!c.spec.y2_label.isEmpty()) {
      c.y2 = make_axis(c.spec.y2_label);
      c.y2->setGridLineVisible(false);
      c.chart->addAxis(c.y2, Qt::AlignRight);
    }
    for (const PlotTrace& t : c.spec.traces) {
      QXYSeries* s = make_series(t);
      s->setUseOpenGL(opengl_);
      c.chart->addSeries(s);
      s->attachAxis(c.x);
      s->attachAxis(t.right_axis && c.y2 ? c.y2 : c.y);
      c.series.push_back(s);
    }
    c.view = new PlotChartView(c.chart, this, charts_.size());
    c.view->viewport()->installEventFilter(this);  // counts the frames drawn
    auto* page = new QWidget;
    auto* layout = new QVBoxLayout(page);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(2);
    c.bar = new QHBoxLayout;
    layout->addLayout(c.bar);
    layout->addWidget(c.view, 1);
    tabs_->addTab(page, c.spec.title);
    charts_.push_back(std::move(c));
  }
  if (shown < tabs_->count()) tabs_->setCurrentIndex(shown);
  refresh();
}

void SignalPlot::resetZoom() {
  for (Chart& c : charts_) {
    c.zoomed = false;
    c.chart->zoomReset();
  }
  refresh();
}

void SignalPlot::setRange(double t0, double t1) {
  t0_ = t0;
  t1_ = std::max(t1, t0 + 1e-3);
}

void SignalPlot::setTraceVisible(int chart, int trace, bool visible) {
  charts_.at(std::size_t(chart)).series.at(std::size_t(trace))->setVisible(visible);
  refresh();
}

void SignalPlot::setHorizontalLines(int chart, std::vector<std::pair<QString, double>> lines) {
  Chart& c = charts_.at(std::size_t(chart));
  if (c.lines == lines) return;
  c.lines = std::move(lines);
  while (c.line_series.size() < c.lines.size()) {
    auto* l = new QLineSeries;
    l->setPen(QPen(style::kFault, 1.2, Qt::DashLine));
    c.chart->addSeries(l);
    l->attachAxis(c.x);
    l->attachAxis(c.y);
    c.line_series.push_back(l);
  }
  for (std::size_t k = 0; k < c.line_series.size(); ++k) {
    c.line_series[k]->setVisible(k < c.lines.size());
    if (k < c.lines.size()) c.line_series[k]->setName(c.lines[k].first);
  }
}

void SignalPlot::setUseOpenGL(bool on) {
  opengl_ = on;
  for (Chart& c : charts_) {
    for (QXYSeries* s : c.series) s->setUseOpenGL(on);
  }
}

int SignalPlot::currentChart() const { return tabs_->currentIndex(); }
void SignalPlot::showChart(int chart) { tabs_->setCurrentIndex(chart); }

int SignalPlot::pointCount(int chart, int trace) const {
  return int(charts_.at(std::size_t(chart)).series.at(std::size_t(trace))->count());
}

double SignalPlot::valueAt(int chart, int trace, double t) const {
  const PlotTrace& tr = charts_.at(std::size_t(chart)).spec.traces.at(std::size_t(trace));
  const SignalSeries* s = store_ != nullptr ? store_->find(tr.signal) : nullptr;
  if (s == nullptr) return std::numeric_limits<double>::quiet_NaN();
  return s->value_at(to_ns(t)) * tr.scale;
}

bool SignalPlot::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::Paint) emit framePainted();
  return QWidget::eventFilter(watched, event);
}

void SignalPlot::refresh() {
  const int current = tabs_->currentIndex();
  for (int ci = 0; ci < chartCount(); ++ci) {
    if (ci != current && tabs_->isVisible()) continue;  // hidden tabs update when shown
    update_chart(charts_[std::size_t(ci)]);
  }
  repaintOverlays();
}

void SignalPlot::update_chart(Chart& c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double ymin = kInf, ymax = -kInf, y2min = kInf, y2max = -kInf;
  // One min/max pair per two pixels of the plot: no more points than pixels.
  const int buckets =
      std::clamp(int(c.chart->plotArea().width() / 2.0), 2, kMaxBuckets);  // ≥ 2 before layout
  const std::int64_t n0 = to_ns(t0_), n1 = to_ns(t1_);
  for (std::size_t k = 0; k < c.series.size(); ++k) {
    const PlotTrace& tr = c.spec.traces[k];
    const SignalSeries* s = store_ != nullptr ? store_->find(tr.signal) : nullptr;
    QList<QPointF> pts;
    if (s != nullptr && c.series[k]->isVisible()) {
      const std::size_t i0 = s->lower_bound(n0), i1 = s->lower_bound(n1 + 1);
      double& mn = tr.right_axis && c.y2 ? y2min : ymin;
      double& mx = tr.right_axis && c.y2 ? y2max : ymax;
      if (i1 > i0) pts = reduce(*s, i0, i1, t0_, t1_, buckets, tr.scale, mn, mx);
    }
    c.series[k]->replace(pts);
  }
  for (std::size_t k = 0; k < c.lines.size(); ++k) {
    const double v = c.lines[k].second;
    c.line_series[k]->replace(QList<QPointF>{{t0_, v}, {t1_, v}});
    ymin = std::min(ymin, v);
    ymax = std::max(ymax, v);
  }
  if (c.zoomed) return;                                   // the rubber band's axes stay
  set_axis(c.x, t0_, t1_, nice_step((t1_ - t0_) / 5.0));  // about five round time ticks
  fit_axis(c.y, ymin, ymax);
  fit_axis(c.y2, y2min, y2max);
}

void SignalPlot::repaintOverlays() {
  if (!hooks_.overlay) return;
  for (Chart& c : charts_) {
    // drawForeground is cached with the scene: invalidate the foreground layer.
    c.view->scene()->invalidate(c.view->sceneRect(), QGraphicsScene::ForegroundLayer);
    c.view->viewport()->update();
  }
}

}  // namespace dartcatch::ui
