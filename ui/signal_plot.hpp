#pragma once
// SignalPlot (issue 15 item 4): the one plot widget of the application, used by the live plots
// (PlotPanel) and the replay plots (ReplayPlots). Tabs of Qt Charts whose traces name signals of
// a SignalStore; each refresh takes the shown time range of the shown chart, reduces every trace
// to min/max pairs per bucket of two pixels (peaks survive, never more points than pixels) and
// calls QXYSeries::replace() (never clear-and-append), then fits the y axes on round 1-2-5 steps.
// Owners add what is theirs through hooks: an overlay painted over the plot area (the replay's
// event markers and cursors), the mouse (cursors, seeking, wheel zoom), a rubber-band zoom (live)
// and horizontal lines (τ_min / τ_max).

#include <QColor>
#include <QString>
#include <QWidget>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "ui/signal_store.hpp"

class QChart;
class QChartView;
class QHBoxLayout;
class QMouseEvent;
class QPainter;
class QTabWidget;
class QValueAxis;
class QWheelEvent;
class QXYSeries;

namespace dartcatch::ui {

/// One trace of a chart: a store signal in display units (value × scale).
struct PlotTrace {
  QString name;        ///< legend, CSV header
  std::string signal;  ///< SignalStore name
  double scale = 1.0;  ///< display unit per SI unit (1e3: mm)
  QColor color;
  bool dashed = false;      ///< re-run overlay
  bool scatter = false;     ///< sparse samples (valid predictions)
  bool right_axis = false;  ///< on the chart's second y axis
};

struct PlotChart {
  QString title;
  QString y_label;
  QString y2_label;  ///< "" = no second axis
  std::vector<PlotTrace> traces;
  QString x_label{};  ///< "" = engine time [s] (the store's time is the x axis, in its unit)
};

class SignalPlot : public QWidget {
  Q_OBJECT

 public:
  /// What an owner adds to the chart views. `t`: the time under the mouse [s].
  struct Hooks {
    std::function<void(QPainter*, QChart*)> overlay;
    std::function<void(QMouseEvent*, double t)> mouse;  ///< press, move, double click
    std::function<void(QWheelEvent*, double t)> wheel;
  };

  /// `legend`: Qt::AlignRight (live) or Qt::AlignTop (replay).
  explicit SignalPlot(Qt::Alignment legend = Qt::AlignRight, QWidget* parent = nullptr);

  void setStore(const SignalStore* store) { store_ = store; }
  /// Replaces the charts (tabs); the shown tab index is kept where it exists.
  void setCharts(std::vector<PlotChart> charts);
  void setHooks(Hooks hooks) { hooks_ = std::move(hooks); }
  /// Live: a left drag zooms the chart (its axes then stay), a right click returns.
  void setRubberBandZoom(bool on) { rubber_band_ = on; }
  void resetZoom();
  /// Shown time range [s] (x axes and the data reduced).
  void setRange(double t0, double t1);
  [[nodiscard]] std::pair<double, double> range() const { return {t0_, t1_}; }
  void setTraceVisible(int chart, int trace, bool visible);
  /// Dashed horizontal lines over the shown range (τ_min / τ_max), in the y fit too.
  void setHorizontalLines(int chart, std::vector<std::pair<QString, double>> lines);
  void setUseOpenGL(bool on);
  /// Recomputes the shown chart (all charts if the tabs are not visible).
  void refresh();
  /// Repaints the overlays (markers, cursors moved).
  void repaintOverlays();

  [[nodiscard]] int chartCount() const { return static_cast<int>(charts_.size()); }
  [[nodiscard]] int currentChart() const;
  void showChart(int chart);
  [[nodiscard]] const PlotChart& chart(int i) const {
    return charts_[static_cast<std::size_t>(i)].spec;
  }
  [[nodiscard]] QChartView* chartView(int i) const {
    return charts_[static_cast<std::size_t>(i)].view;
  }
  /// The row above a chart (owners put check boxes there).
  [[nodiscard]] QHBoxLayout* chartBar(int i) const {
    return charts_[static_cast<std::size_t>(i)].bar;
  }
  /// Points drawn in a trace (tests).
  [[nodiscard]] int pointCount(int chart, int trace) const;
  /// Value of a trace at t [s] in display units: the last sample at or before t (NaN if none).
  [[nodiscard]] double valueAt(int chart, int trace, double t) const;

 signals:
  void currentChanged(int chart);
  void framePainted();  ///< a chart view painted (frame-rate meters)

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  friend class PlotChartView;
  struct Chart {
    PlotChart spec;
    QChart* chart = nullptr;
    QChartView* view = nullptr;
    QHBoxLayout* bar = nullptr;
    QValueAxis* x = nullptr;
    QValueAxis* y = nullptr;
    QValueAxis* y2 = nullptr;
    std::vector<QXYSeries*> series;  ///< one per trace
    std::vector<std::pair<QString, double>> lines;
    std::vector<QXYSeries*> line_series;
    bool zoomed = false;
  };
  void update_chart(Chart& c);

  const SignalStore* store_ = nullptr;
  std::vector<Chart> charts_;
  QTabWidget* tabs_ = nullptr;
  Qt::Alignment legend_;
  Hooks hooks_;
  bool rubber_band_ = false;
  bool opengl_ = false;
  double t0_ = 0.0, t1_ = 1.0;
};

}  // namespace dartcatch::ui
