#pragma once
// ReplayPlots (issue 8 "Replay and inspection"): Qt Charts of a replayed throw's signals (one tab
// per ReplayChart: set-point x/y, φ, predicted impact, board pose, cable forces; re-run overlays
// dashed), with the log's events as vertical markers, the playback position, and two cursors
// A and B whose Δt and signal values are read out in a table below (signal | A | B | B − A).
// Mouse in a chart: left press/drag moves cursor A, right press/drag (or Shift + left) cursor B,
// double click seeks the playback there, the wheel zooms the time axis (all charts together),
// "Fit" shows the whole throw. A series is reduced to ≤ 2 × 1500 min/max points per shown range
// for drawing; the readout and the CSV export use the full-rate samples.

#include <QWidget>
#include <optional>
#include <span>
#include <vector>

#include "ui/replay_data.hpp"
#include "ui/replay_timeline.hpp"

class QChart;
class QChartView;
class QLabel;
class QTabWidget;
class QTableWidget;
class QValueAxis;

namespace dartcatch::ui {

class ReplayPlots : public QWidget {
  Q_OBJECT

 public:
  explicit ReplayPlots(QWidget* parent = nullptr);

  void setCharts(std::vector<ReplayChart> charts, double begin, double end);
  void setMarkers(std::vector<TimelineMarker> markers);
  void setTime(double t);  ///< playback position line
  /// Cursor 0 = A, 1 = B; nullopt removes it.
  void setCursor(int which, std::optional<double> t);
  [[nodiscard]] std::optional<double> cursor(int which) const;
  /// B − A [s] (nullopt unless both are set).
  [[nodiscard]] std::optional<double> deltaT() const;
  /// Value of series `series` of the shown chart at a cursor (NaN if none / no sample yet).
  [[nodiscard]] double cursorValue(int which, int series) const;
  /// The cursor read-out line ("A 1.2340 s · B … · Δt …").
  [[nodiscard]] QString readoutText() const;

  [[nodiscard]] int chartCount() const { return static_cast<int>(charts_.size()); }
  [[nodiscard]] int currentChart() const;
  void showChart(int chart);
  [[nodiscard]] const ReplayChart& chart(int i) const {
    return charts_[static_cast<std::size_t>(i)].data;
  }
  /// The series of the shown chart and the shown time range [s] (CSV export).
  [[nodiscard]] std::span<const ReplaySeries> shownSeries() const;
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
  friend class ReplayChartView;
  struct Chart {
    ReplayChart data;
    QChart* chart = nullptr;
    QChartView* view = nullptr;
    QValueAxis* x = nullptr;
    QValueAxis* y = nullptr;
  };
  void rebuild_points();
  void update_readout();
  void repaint_views();

  std::vector<Chart> charts_;
  std::vector<TimelineMarker> markers_;
  QTabWidget* tabs_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* readout_ = nullptr;
  double begin_ = 0.0, end_ = 1.0, x0_ = 0.0, x1_ = 1.0, time_ = 0.0;
  std::optional<double> cursor_[2];
};

}  // namespace dartcatch::ui
