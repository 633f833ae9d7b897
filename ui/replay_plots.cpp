#include "ui/replay_plots.hpp"

#include <QChart>
#include <QChartView>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLegend>
#include <QLineSeries>
#include <QMouseEvent>
#include <QPushButton>
#include <QScatterSeries>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QValueAxis>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "ui/style.hpp"

namespace dartcatch::ui {

constexpr int kBuckets = 1500;  // min/max pairs per series and shown range

// A chart view that draws the event markers, the playback line and the cursors over the plot
// area, and turns mouse presses into cursor moves, double clicks into seeks, the wheel into
// time-axis zoom.
class ReplayChartView : public QChartView {
 public:
  ReplayChartView(QChart* chart, ReplayPlots* owner) : QChartView(chart), owner_(owner) {
    setRenderHint(QPainter::Antialiasing);
    setMouseTracking(false);
  }

 protected:
  void drawForeground(QPainter* p, const QRectF& rect) override {
    QChartView::drawForeground(p, rect);
    const QRectF area = chart()->plotArea();
    auto x_of = [&](double t) { return chart()->mapToPosition(QPointF(t, 0)).x(); };
    p->save();
    p->setClipRect(area.adjusted(-1, -14, 1, 1));
    QFont f = font();
    f.setPixelSize(10);
    p->setFont(f);
    double last_x = -1e9;
    int row = 0;
    for (const TimelineMarker& m : owner_->markers_) {
      const double x = x_of(m.time);
      if (x < area.left() - 1 || x > area.right() + 1) continue;
      p->setPen(QPen(m.color, 1.2, Qt::DashLine));
      p->drawLine(QPointF(x, area.top()), QPointF(x, area.bottom()));
      row = x - last_x < 64 ? row + 1 : 0;  // stagger the names of close markers
      last_x = x;
      p->setPen(m.color);
      p->drawText(QPointF(x + 3, area.top() + 11 + 12 * (row % 3)), m.label);
    }
    const double xp = x_of(owner_->time_);
    p->setPen(QPen(style::kText, 1.4));
    p->drawLine(QPointF(xp, area.top()), QPointF(xp, area.bottom()));
    const QColor cc[2] = {style::kAccent, style::kWarn};
    const char* names[2] = {"A", "B"};
    for (int k = 0; k < 2; ++k) {
      if (!owner_->cursor_[k]) continue;
      const double x = x_of(*owner_->cursor_[k]);
      p->setPen(QPen(cc[k], 1.6));
      p->drawLine(QPointF(x, area.top()), QPointF(x, area.bottom()));
      p->fillRect(QRectF(x - 7, area.bottom() - 15, 14, 14), cc[k]);
      p->setPen(style::kBackground);
      p->drawText(QRectF(x - 7, area.bottom() - 15, 14, 14), Qt::AlignCenter, names[k]);
    }
    p->restore();
  }
  void mousePressEvent(QMouseEvent* e) override { move_cursor(e); }
  void mouseMoveEvent(QMouseEvent* e) override { move_cursor(e); }
  void mouseDoubleClickEvent(QMouseEvent* e) override { emit owner_->seekRequested(time_at(e)); }
  void wheelEvent(QWheelEvent* e) override {
    const double t = chart()->mapToValue(e->position()).x();
    const double k = e->angleDelta().y() > 0 ? 0.8 : 1.25;
    const double t0 = t - (t - owner_->x0_) * k, t1 = t + (owner_->x1_ - t) * k;
    owner_->setShownRange(t0, t1);
    e->accept();
  }

 private:
  double time_at(QMouseEvent* e) const { return chart()->mapToValue(e->position()).x(); }
  void move_cursor(QMouseEvent* e) {
    const Qt::MouseButtons b = e->buttons() | e->button();
    const bool right =
        (b & Qt::RightButton) || ((b & Qt::LeftButton) && (e->modifiers() & Qt::ShiftModifier));
    if (!(b & (Qt::LeftButton | Qt::RightButton))) return;
    owner_->setCursor(right ? 1 : 0, std::clamp(time_at(e), owner_->begin_, owner_->end_));
  }
  ReplayPlots* owner_;
};

ReplayPlots::ReplayPlots(QWidget* parent) : QWidget(parent) {
  auto* v = new QVBoxLayout(this);
  v->setContentsMargins(4, 2, 4, 2);
  v->setSpacing(3);
  auto* bar = new QHBoxLayout;
  readout_ = new QLabel(this);
  readout_->setObjectName("cursor_readout");
  readout_->setTextFormat(Qt::RichText);
  auto* fit = new QPushButton(tr("Fit"), this);
  fit->setToolTip(tr("Show the whole throw (the wheel zooms the time axis)"));
  fit->setFocusPolicy(Qt::NoFocus);
  auto* clear = new QPushButton(tr("Clear cursors"), this);
  clear->setFocusPolicy(Qt::NoFocus);
  bar->addWidget(readout_, 1);
  bar->addWidget(
      new QLabel(tr("left: cursor A · right: B · double click: seek · wheel: zoom"), this));
  bar->addWidget(clear);
  bar->addWidget(fit);
  v->addLayout(bar);
  auto* body = new QHBoxLayout;
  tabs_ = new QTabWidget(this);
  tabs_->setDocumentMode(true);
  body->addWidget(tabs_, 1);
  table_ = new QTableWidget(0, 4, this);
  table_->setObjectName("cursor_table");
  table_->setHorizontalHeaderLabels({tr("signal"), tr("at A"), tr("at B"), tr("B − A")});
  table_->verticalHeader()->hide();
  table_->verticalHeader()->setDefaultSectionSize(20);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionMode(QAbstractItemView::NoSelection);
  table_->setFocusPolicy(Qt::NoFocus);
  table_->setFixedWidth(300);
  body->addWidget(table_);
  v->addLayout(body, 1);
  connect(tabs_, &QTabWidget::currentChanged, this, [this] { update_readout(); });
  connect(fit, &QPushButton::clicked, this, [this] { setShownRange(begin_, end_); });
  connect(clear, &QPushButton::clicked, this, [this] {
    cursor_[0].reset();
    cursor_[1].reset();
    update_readout();
    repaint_views();
    emit cursorsChanged();
  });
  update_readout();
}

void ReplayPlots::setCharts(std::vector<ReplayChart> charts, double begin, double end) {
  const int shown = std::max(0, currentChart());
  while (tabs_->count() > 0) {
    QWidget* w = tabs_->widget(0);
    tabs_->removeTab(0);
    delete w;
  }
  charts_.clear();
  begin_ = begin;
  end_ = end > begin ? end : begin + 1e-3;
  x0_ = begin_;
  x1_ = end_;
  for (ReplayChart& spec : charts) {
    Chart c;
    c.data = std::move(spec);
    c.chart = new QChart;
    c.chart->setTheme(QChart::ChartThemeDark);
    c.chart->setBackgroundBrush(style::kBackground);
    c.chart->setPlotAreaBackgroundVisible(false);
    c.chart->setMargins(QMargins(4, 4, 4, 4));
    c.chart->setAnimationOptions(QChart::NoAnimation);
    c.chart->legend()->setAlignment(Qt::AlignTop);
    c.chart->legend()->setLabelColor(style::kText);
    auto axis = [](const QString& title) {
      auto* a = new QValueAxis;
      style::value_axis(a, title);
      return a;
    };
    c.x = axis(tr("engine time [s]"));
    c.y = axis(c.data.y_label);
    c.chart->addAxis(c.x, Qt::AlignBottom);
    c.chart->addAxis(c.y, Qt::AlignLeft);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const ReplaySeries& s : c.data.series) {
      QXYSeries* xy = nullptr;
      if (s.scatter) {
        auto* sc = new QScatterSeries;
        sc->setMarkerSize(s.dashed ? 7.0 : 4.5);
        sc->setMarkerShape(s.dashed ? QScatterSeries::MarkerShapeRectangle
                                    : QScatterSeries::MarkerShapeCircle);
        sc->setBorderColor(s.color);
        sc->setColor(s.dashed ? Qt::transparent : s.color);
        if (s.dashed) sc->setPen(QPen(s.color, 1.2));
        xy = sc;
      } else {
        xy = new QLineSeries;
        xy->setPen(QPen(s.color, s.dashed ? 1.8 : 1.4, s.dashed ? Qt::DashLine : Qt::SolidLine));
        xy->setColor(s.color);
      }
      xy->setName(s.name);
      c.chart->addSeries(xy);
      xy->attachAxis(c.x);
      xy->attachAxis(c.y);
      for (double v : s.v) {
        if (std::isfinite(v)) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      }
    }
    if (!std::isfinite(lo)) lo = hi = 0.0;
    const double pad = std::max(1e-3, 0.06 * (hi - lo));
    c.y->setRange(lo - pad, hi + pad);
    c.y->applyNiceNumbers();
    c.view = new ReplayChartView(c.chart, this);
    tabs_->addTab(c.view, c.data.title);
    charts_.push_back(std::move(c));
  }
  if (shown < tabs_->count()) tabs_->setCurrentIndex(shown);
  rebuild_points();
  update_readout();
}

void ReplayPlots::setShownRange(double t0, double t1) {
  t0 = std::max(t0, begin_);
  t1 = std::min(t1, end_);
  if (!(t1 - t0 > 1e-4)) return;
  x0_ = t0;
  x1_ = t1;
  rebuild_points();
}

void ReplayPlots::rebuild_points() {
  for (Chart& c : charts_) {
    c.x->setRange(x0_, x1_);
    const QList<QAbstractSeries*> list = c.chart->series();
    for (std::size_t k = 0; k < c.data.series.size() && k < std::size_t(list.size()); ++k) {
      const ReplaySeries& s = c.data.series[k];
      auto* xy = static_cast<QXYSeries*>(list[qsizetype(k)]);
      const auto first = std::lower_bound(s.t.begin(), s.t.end(), x0_);
      const auto last = std::upper_bound(s.t.begin(), s.t.end(), x1_);
      const std::size_t i0 = std::size_t(first - s.t.begin()), i1 = std::size_t(last - s.t.begin());
      QList<QPointF> pts;
      if (i1 - i0 <= std::size_t(2 * kBuckets) || s.scatter) {
        pts.reserve(qsizetype(i1 - i0));
        for (std::size_t i = i0; i < i1; ++i) {
          if (std::isfinite(s.v[i])) pts.append(QPointF(s.t[i], s.v[i]));
        }
      } else {  // min/max per bucket, in time order: peaks survive
        pts.reserve(2 * kBuckets);
        const double w = (x1_ - x0_) / kBuckets;
        std::size_t i = i0;
        for (int b = 0; b < kBuckets && i < i1; ++b) {
          const double end = x0_ + (b + 1) * w;
          std::size_t imin = i1, imax = i1;
          for (; i < i1 && (s.t[i] < end || b == kBuckets - 1); ++i) {
            if (!std::isfinite(s.v[i])) continue;
            if (imin == i1 || s.v[i] < s.v[imin]) imin = i;
            if (imax == i1 || s.v[i] > s.v[imax]) imax = i;
          }
          if (imin == i1) continue;
          const std::size_t a = std::min(imin, imax), z = std::max(imin, imax);
          pts.append(QPointF(s.t[a], s.v[a]));
          if (z != a) pts.append(QPointF(s.t[z], s.v[z]));
        }
      }
      xy->replace(pts);
    }
  }
  repaint_views();
}

void ReplayPlots::setMarkers(std::vector<TimelineMarker> markers) {
  markers_ = std::move(markers);
  repaint_views();
}

void ReplayPlots::setTime(double t) {
  time_ = t;
  repaint_views();
}

void ReplayPlots::setCursor(int which, std::optional<double> t) {
  if (which < 0 || which > 1) return;
  cursor_[which] = t;
  update_readout();
  repaint_views();
  emit cursorsChanged();
}

std::optional<double> ReplayPlots::cursor(int which) const {
  return which == 0 || which == 1 ? cursor_[which] : std::nullopt;
}

std::optional<double> ReplayPlots::deltaT() const {
  if (!cursor_[0] || !cursor_[1]) return std::nullopt;
  return *cursor_[1] - *cursor_[0];
}

int ReplayPlots::currentChart() const { return tabs_->currentIndex(); }
void ReplayPlots::showChart(int chart) { tabs_->setCurrentIndex(chart); }

std::span<const ReplaySeries> ReplayPlots::shownSeries() const {
  const int i = currentChart();
  if (i < 0 || i >= chartCount()) return {};
  return charts_[std::size_t(i)].data.series;
}

QWidget* ReplayPlots::shownChartWidget() const { return tabs_->currentWidget(); }

int ReplayPlots::pointCount(int chart, int series) const {
  const QList<QAbstractSeries*> list = charts_[std::size_t(chart)].chart->series();
  return int(static_cast<QXYSeries*>(list[series])->count());
}

double ReplayPlots::cursorValue(int which, int series) const {
  const std::span<const ReplaySeries> s = shownSeries();
  if (!cursor(which) || series < 0 || series >= int(s.size())) return kNaN;
  return value_at(s[std::size_t(series)], *cursor(which));
}

QString ReplayPlots::readoutText() const { return readout_->text(); }

void ReplayPlots::update_readout() {
  auto t = [](const std::optional<double>& c) {
    return c ? QString("%1 s").arg(*c, 0, 'f', 4) : QStringLiteral("—");
  };
  QString text =
      tr("<span style='color:%1'><b>A</b> %2</span> &nbsp; "
         "<span style='color:%3'><b>B</b> %4</span>")
          .arg(style::css(style::kAccent), t(cursor_[0]), style::css(style::kWarn), t(cursor_[1]));
  if (const auto dt = deltaT()) text += tr(" &nbsp; <b>Δt = %1 ms</b>").arg(*dt * 1e3, 0, 'f', 2);
  readout_->setText(text);
  const std::span<const ReplaySeries> s = shownSeries();
  table_->setRowCount(int(s.size()));
  auto cell = [](double v) {
    return std::isfinite(v) ? QString::number(v, 'f', 3) : QStringLiteral("—");
  };
  for (int i = 0; i < int(s.size()); ++i) {
    const double a = cursorValue(0, i), b = cursorValue(1, i);
    auto* name = new QTableWidgetItem(s[std::size_t(i)].name);
    name->setForeground(s[std::size_t(i)].color);
    table_->setItem(i, 0, name);
    table_->setItem(i, 1, new QTableWidgetItem(cell(a)));
    table_->setItem(i, 2, new QTableWidgetItem(cell(b)));
    table_->setItem(i, 3, new QTableWidgetItem(cell(b - a)));
    for (int col = 1; col < 4; ++col) {
      table_->item(i, col)->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    }
  }
}

void ReplayPlots::repaint_views() {
  for (Chart& c : charts_) {
    // drawForeground is cached with the scene: invalidate the foreground layer.
    c.view->scene()->invalidate(c.view->sceneRect(), QGraphicsScene::ForegroundLayer);
    c.view->viewport()->update();
  }
}

}  // namespace dartcatch::ui
