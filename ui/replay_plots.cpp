#include "ui/replay_plots.hpp"

#include <QChart>
#include <QChartView>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "ui/style.hpp"

namespace dartcatch::ui {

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
  plot_ = new SignalPlot(Qt::AlignTop, this);
  plot_->setHooks({[this](QPainter* p, QChart* c) { paint_overlay(p, c); },
                   [this](QMouseEvent* e, double t) { mouse(e, t); },
                   [this](QWheelEvent* e, double t) { wheel(e, t); }});
  body->addWidget(plot_, 1);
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
  connect(plot_, &SignalPlot::currentChanged, this, [this] { update_readout(); });
  connect(fit, &QPushButton::clicked, this, [this] { setShownRange(begin_, end_); });
  connect(clear, &QPushButton::clicked, this, [this] {
    cursor_[0].reset();
    cursor_[1].reset();
    update_readout();
    plot_->repaintOverlays();
    emit cursorsChanged();
  });
  update_readout();
}

void ReplayPlots::setCharts(const SignalStore* store, std::vector<PlotChart> charts, double begin,
                            double end) {
  store_ = store;
  begin_ = begin;
  end_ = end > begin ? end : begin + 1e-3;
  x0_ = begin_;
  x1_ = end_;
  plot_->setStore(store);
  plot_->setRange(x0_, x1_);
  plot_->setCharts(std::move(charts));
  update_readout();
}

// The event markers, the playback line and the cursors over the plot area.
void ReplayPlots::paint_overlay(QPainter* p, QChart* chart) const {
  const QRectF area = chart->plotArea();
  auto x_of = [&](double t) { return chart->mapToPosition(QPointF(t, 0)).x(); };
  p->save();
  p->setClipRect(area.adjusted(-1, -14, 1, 1));
  QFont f = font();
  f.setPixelSize(10);
  p->setFont(f);
  double last_x = -1e9;
  int row = 0;
  for (const TimelineMarker& m : markers_) {
    const double x = x_of(m.time);
    if (x < area.left() - 1 || x > area.right() + 1) continue;
    p->setPen(QPen(m.color, 1.2, Qt::DashLine));
    p->drawLine(QPointF(x, area.top()), QPointF(x, area.bottom()));
    row = x - last_x < 64 ? row + 1 : 0;  // stagger the names of close markers
    last_x = x;
    p->setPen(m.color);
    p->drawText(QPointF(x + 3, area.top() + 11 + 12 * (row % 3)), m.label);
  }
  const double xp = x_of(time_);
  p->setPen(QPen(style::kText, 1.4));
  p->drawLine(QPointF(xp, area.top()), QPointF(xp, area.bottom()));
  const QColor cc[2] = {style::kAccent, style::kWarn};
  const char* names[2] = {"A", "B"};
  for (int k = 0; k < 2; ++k) {
    if (!cursor_[k]) continue;
    const double x = x_of(*cursor_[k]);
    p->setPen(QPen(cc[k], 1.6));
    p->drawLine(QPointF(x, area.top()), QPointF(x, area.bottom()));
    p->fillRect(QRectF(x - 7, area.bottom() - 15, 14, 14), cc[k]);
    p->setPen(style::kBackground);
    p->drawText(QRectF(x - 7, area.bottom() - 15, 14, 14), Qt::AlignCenter, names[k]);
  }
  p->restore();
}

void ReplayPlots::mouse(QMouseEvent* e, double t) {
  if (e->type() == QEvent::MouseButtonDblClick) {
    emit seekRequested(t);
    return;
  }
  const Qt::MouseButtons b = e->buttons() | e->button();
  const bool right =
      (b & Qt::RightButton) || ((b & Qt::LeftButton) && (e->modifiers() & Qt::ShiftModifier));
  if (!(b & (Qt::LeftButton | Qt::RightButton))) return;
  setCursor(right ? 1 : 0, std::clamp(t, begin_, end_));
}

void ReplayPlots::wheel(QWheelEvent* e, double t) {
  const double k = e->angleDelta().y() > 0 ? 0.8 : 1.25;
  setShownRange(t - (t - x0_) * k, t + (x1_ - t) * k);
}

void ReplayPlots::setShownRange(double t0, double t1) {
  t0 = std::max(t0, begin_);
  t1 = std::min(t1, end_);
  if (!(t1 - t0 > 1e-4)) return;
  x0_ = t0;
  x1_ = t1;
  plot_->setRange(x0_, x1_);
  plot_->refresh();
}

void ReplayPlots::setMarkers(std::vector<TimelineMarker> markers) {
  markers_ = std::move(markers);
  plot_->repaintOverlays();
}

void ReplayPlots::setTime(double t) {
  time_ = t;
  plot_->repaintOverlays();
}

void ReplayPlots::setCursor(int which, std::optional<double> t) {
  if (which < 0 || which > 1) return;
  cursor_[which] = t;
  update_readout();
  plot_->repaintOverlays();
  emit cursorsChanged();
}

std::optional<double> ReplayPlots::cursor(int which) const {
  return which == 0 || which == 1 ? cursor_[which] : std::nullopt;
}

std::optional<double> ReplayPlots::deltaT() const {
  if (!cursor_[0] || !cursor_[1]) return std::nullopt;
  return *cursor_[1] - *cursor_[0];
}

int ReplayPlots::chartCount() const { return plot_->chartCount(); }
int ReplayPlots::currentChart() const { return plot_->currentChart(); }
void ReplayPlots::showChart(int chart) { plot_->showChart(chart); }

ReplayChart ReplayPlots::chart(int i) const {
  const PlotChart& c = plot_->chart(i);
  ReplayChart out{c.title, c.y_label, {}};
  for (const PlotTrace& t : c.traces) out.series.push_back(series_of(t, *store_));
  return out;
}

std::vector<ReplaySeries> ReplayPlots::shownSeries() const {
  const int i = currentChart();
  if (i < 0 || i >= chartCount() || store_ == nullptr) return {};
  return chart(i).series;
}

QWidget* ReplayPlots::shownChartWidget() const {
  const int i = currentChart();
  return i >= 0 ? plot_->chartView(i) : nullptr;
}

int ReplayPlots::pointCount(int chart, int series) const {
  return plot_->pointCount(chart, series);
}

double ReplayPlots::cursorValue(int which, int series) const {
  const int shown = currentChart();
  if (!cursor(which) || shown < 0 || series < 0 ||
      series >= int(plot_->chart(shown).traces.size())) {
    return kNaN;
  }
  return plot_->valueAt(shown, series, *cursor(which));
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
  const int shown = currentChart();
  const std::size_t n = shown >= 0 ? plot_->chart(shown).traces.size() : 0;
  table_->setRowCount(int(n));
  auto cell = [](double v) {
    return std::isfinite(v) ? QString::number(v, 'f', 3) : QStringLiteral("—");
  };
  for (int i = 0; i < int(n); ++i) {
    const double a = cursorValue(0, i), b = cursorValue(1, i);
    const PlotTrace& trace = plot_->chart(shown).traces[std::size_t(i)];
    auto* name = new QTableWidgetItem(trace.name);
    name->setForeground(trace.color);
    table_->setItem(i, 0, name);
    table_->setItem(i, 1, new QTableWidgetItem(cell(a)));
    table_->setItem(i, 2, new QTableWidgetItem(cell(b)));
    table_->setItem(i, 3, new QTableWidgetItem(cell(b - a)));
    for (int col = 1; col < 4; ++col) {
      table_->item(i, col)->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    }
  }
}

}  // namespace dartcatch::ui
