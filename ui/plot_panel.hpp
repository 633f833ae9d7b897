#pragma once
// PlotPanel (issue 8 "Live plots"): Qt Charts of the engine's decimated telemetry
// (runtime::TelemetrySample, ≈ 1 kHz): board position, tracking error, cable forces with τ_min /
// τ_max, motor torques, predicted impact point, frame vibration. The samples live in a bounded
// ring (retention explicit: `capacity` samples, oldest dropped); each refresh picks the shown
// time window, reduces it to min/max pairs per pixel-sized bucket and calls QXYSeries::replace()
// (never clear-and-append). Pause freezes the view (samples keep arriving), rubber-band zoom,
// one checkbox per signal, OpenGL acceleration of the series switchable.

#include <QWidget>
#include <functional>
#include <span>
#include <vector>

#include "runtime/engine_api.hpp"
#include "ui/frame_rate.hpp"

class QCheckBox;
class QDoubleSpinBox;
class QTabWidget;
class QXYSeries;
class QChart;
class QChartView;
class QValueAxis;
class QTimer;

namespace dartcatch::ui {

class PlotPanel : public QWidget {
  Q_OBJECT

 public:
  /// `capacity`: samples kept (30,000 = 30 s at 1 kHz).
  explicit PlotPanel(std::size_t capacity = 30000, QWidget* parent = nullptr);

  /// Appends samples (time-ordered). Cheap; the charts update on the panel's own timer.
  void append(std::span<const runtime::TelemetrySample> samples);
  /// τ_min / τ_max lines of the force chart [N].
  void setForceLimits(double tau_min, double tau_max);
  /// Recomputes every visible series now (also called by the panel's 15 Hz timer).
  void refresh();
  void clear();

  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] bool paused() const;
  void setPaused(bool paused);
  /// Points currently in a series (tests): chart index, signal index.
  [[nodiscard]] int pointCount(int chart, int signal) const;
  [[nodiscard]] int chartCount() const { return static_cast<int>(charts_.size()); }
  /// Shows one chart's tab (screenshots).
  void showChart(int chart);
  /// The chart widget of one tab (screenshots).
  [[nodiscard]] QWidget* chartWidget(int chart) const;
  /// Chart frames painted per second (paint events of the chart views) and since construction.
  [[nodiscard]] double frames_per_second() const { return meter_.rate(); }
  [[nodiscard]] qint64 frames_drawn() const { return meter_.frames(); }

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  struct Signal {
    QXYSeries* series = nullptr;
    QCheckBox* box = nullptr;
    std::function<double(const runtime::TelemetrySample&)> value;
    std::function<bool(const runtime::TelemetrySample&)> valid;  ///< null = always
    bool right_axis = false;
  };
  struct Chart {
    QChart* chart = nullptr;
    QChartView* view = nullptr;
    QValueAxis* x = nullptr;
    QValueAxis* y = nullptr;
    QValueAxis* y2 = nullptr;
    std::vector<Signal> signals_;
    QXYSeries* limit_lo = nullptr;
    QXYSeries* limit_hi = nullptr;
    bool zoomed = false;
  };
  Chart& add_chart(const QString& title, const QString& y_label, const QString& y2_label = {});
  void add_signal(Chart& c, const QString& name, const QColor& color,
                  std::function<double(const runtime::TelemetrySample&)> value,
                  std::function<bool(const runtime::TelemetrySample&)> valid = {},
                  bool scatter = false, bool right_axis = false);
  [[nodiscard]] const runtime::TelemetrySample& at(std::size_t i) const;  ///< 0 = oldest

  std::vector<runtime::TelemetrySample> ring_;
  std::size_t head_ = 0, count_ = 0;
  std::vector<Chart> charts_;
  QTabWidget* tabs_ = nullptr;
  QCheckBox* pause_ = nullptr;
  QCheckBox* opengl_ = nullptr;
  QDoubleSpinBox* window_ = nullptr;
  QTimer* timer_ = nullptr;
  double tau_min_ = 0.0, tau_max_ = 0.0;
  bool dirty_ = false;
  FrameRateMeter meter_;
};

}  // namespace dartcatch::ui
