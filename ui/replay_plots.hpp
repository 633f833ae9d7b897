#pragma once
// ReplayPlots (issue 8 "Replay and inspection"): the replayed throw's signals in the shared plot
// widget (SignalPlot over the window's SignalStore; one tab per chart: set-point x/y, φ,
// predicted impact, board pose, board φ, cable forces; re-run overlays dashed), with the log's
// events as vertical markers, the playback position, and two cursors A and B whose Δt and
// signal values are read out in a table below (signal | A | B | B − A).
// Mouse in a chart: left press/drag moves cursor A, right press/drag (or Shift + left) cursor B,
// double click seeks the playback there, the wheel zooms the time axis (all charts together),
// "Fit" shows the whole throw. Drawing reduces each trace to min/max pairs per two pixels; the
// read-out and the CSV export use the full-rate samples of the store.

#include <QWidget>
#include <optional>
#include <vector>

#include "ui/replay_data.hpp"
#include "ui/replay_timeline.hpp"
#include "ui/signal_plot.hpp"

class QLabel;
class QTableWidget;

namespace dartcatch::ui {

class ReplayPlots : public QWidget {
  Q_OBJECT

 public:
  explicit ReplayPlots(QWidget* parent = nullptr);

  /// The charts of `store`'s signals over [begin, end] [s]; the store outlives the charts.
  void setCharts(const SignalStore* store, std::vector<PlotChart> charts, double begin, double end);
  void setMarkers(std::vector<TimelineMarker> markers);
  void setTime(double t);  ///< playback position line
  /// Cursor 0 = A, 1 = B; nullopt removes it.
  void setCursor(int which, std::optional<double> t);
  [[nodiscard]] std::optional<double> cursor(int which) const;
  /// B − A [s] (nullopt unless both are set).
  [[nodiscard]] std::optional<double> deltaT() const;
  /// Value of trace `series` of the shown chart at a cursor (NaN if none / no sample yet).
  [[nodiscard]] double cursorValue(int which, int series) const;
  /// The cursor read-out line ("A 1.2340 s · B … · Δt …").
  [[nodiscard]] QString readoutText() const;

  [[nodiscard]] int chartCount() const;
  [[nodiscard]] int currentChart() const;
  void showChart(int chart);
  /// Chart i with its traces' samples (display units; series_of).
  [[nodiscard]] ReplayChart chart(int i) const;
  /// The traces of the shown chart as samples (CSV export) and the shown time range [s].
  [[nodiscard]] std::vector<ReplaySeries> shownSeries() const;
  [[nodiscard]] std::pair<double, double> shownRange() const { return {x0_, x1_}; }
  void setShownRange(double t0, double t1);
  /// The chart view of the shown tab (PNG export).
  [[nodiscard]] QWidget* shownChartWidget() const;
  /// Points drawn in series `series` of chart `chart` (tests).
  [[nodiscard]] int pointCount(int chart, int series) const;

 signals:
  void seekRequested(double t);
  void cursorsChanged();

 private:
  void paint_overlay(QPainter* p, QChart* chart) const;
  void mouse(QMouseEvent* e, double t);
  void wheel(QWheelEvent* e, double t);
  void update_readout();

  const SignalStore* store_ = nullptr;
  SignalPlot* plot_ = nullptr;
  std::vector<TimelineMarker> markers_;
  QTableWidget* table_ = nullptr;
  QLabel* readout_ = nullptr;
  double begin_ = 0.0, end_ = 1.0, x0_ = 0.0, x1_ = 1.0, time_ = 0.0;
  std::optional<double> cursor_[2];
};

}  // namespace dartcatch::ui
