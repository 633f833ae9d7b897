#pragma once
// PlotPanel (issue 8 "Live plots"): the live plots of the engine's decimated telemetry
// (runtime::TelemetrySample, ≈ 1 kHz): board position, tracking error, cable forces with τ_min /
// τ_max, motor torques, predicted impact point, frame vibration. The samples go into a
// SignalStore with explicit retention (`capacity` samples per signal, oldest dropped), drawn by
// the shared SignalPlot over the last `window` seconds on the panel's own 15 Hz timer. Pause
// freezes the view (samples keep arriving), rubber-band zoom, one checkbox per signal, OpenGL
// acceleration of the series switchable.

#include <QWidget>
#include <span>

#include "runtime/engine_api.hpp"
#include "ui/frame_rate.hpp"
#include "ui/signal_store.hpp"

class QCheckBox;
class QDoubleSpinBox;
class QTimer;

namespace dartcatch::ui {

class SignalPlot;

class PlotPanel : public QWidget {
  Q_OBJECT

 public:
  /// `capacity`: samples kept per signal (30,000 = 30 s at 1 kHz).
  explicit PlotPanel(std::size_t capacity = 30000, QWidget* parent = nullptr);

  /// Appends samples (time-ordered) to the store. Cheap; the charts update on the panel's timer.
  void append(std::span<const runtime::TelemetrySample> samples);
  /// τ_min / τ_max lines of the force chart [N].
  void setForceLimits(double tau_min, double tau_max);
  /// Recomputes the visible chart now (also called by the panel's 15 Hz timer).
  void refresh();
  void clear();

  /// Samples kept (of the first signal).
  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] const SignalStore& store() const { return store_; }
  [[nodiscard]] bool paused() const;
  void setPaused(bool paused);
  /// Points currently in a series (tests): chart index, signal index.
  [[nodiscard]] int pointCount(int chart, int signal) const;
  [[nodiscard]] int chartCount() const;
  /// Shows one chart's tab (screenshots).
  void showChart(int chart);
  /// The chart widget of one tab (screenshots).
  [[nodiscard]] QWidget* chartWidget(int chart) const;
  [[nodiscard]] SignalPlot* plot() const { return plot_; }
  /// Chart frames painted per second (paint events of the chart views) and since construction.
  [[nodiscard]] double frames_per_second() const { return meter_.rate(); }
  [[nodiscard]] qint64 frames_drawn() const { return meter_.frames(); }

 private:
  void add_signal_boxes();

  SignalStore store_;
  SignalPlot* plot_ = nullptr;
  QCheckBox* pause_ = nullptr;
  QCheckBox* opengl_ = nullptr;
  QDoubleSpinBox* window_ = nullptr;
  QTimer* timer_ = nullptr;
  double tau_min_ = 0.0, tau_max_ = 0.0;
  std::uint64_t drawn_revision_ = ~std::uint64_t{0};
  bool dirty_ = false;
  FrameRateMeter meter_;
};

/// The live charts: board position, tracking error, τ*, T_d, predicted impact, frame vibration.
[[nodiscard]] std::vector<struct PlotChart> live_charts();

}  // namespace dartcatch::ui
