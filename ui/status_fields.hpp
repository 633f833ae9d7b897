#pragma once
// StatusFields: the main window's status bar (issue 8 "Main window"): what the engine is
// connected to, the flight recorder, control rate and overruns, camera rate, latency and link,
// the drives' CiA 402 states and link, pending parameters. Fields only: the window hands it the
// engine's info, the recorder's health and each snapshot (with the drive states its presenter
// decoded).

#include <QObject>
#include <array>

#include "runtime/engine_api.hpp"

class QLabel;
class QStatusBar;

namespace dartcatch::ui {

class StatusFields : public QObject {
  Q_OBJECT

 public:
  /// Adds the fields to `bar` (object names status_engine, status_recorder, status_control,
  /// status_camera, status_drives, status_pending).
  explicit StatusFields(QStatusBar* bar);

  void showEngine(const runtime::EngineInfo& info);
  /// The recorder's counters; `frames_unlogged`: the engine's own tracking → control losses.
  void showRecorder(const runtime::EngineInfo& info, const io::RecorderHealth& h,
                    std::uint64_t frames_unlogged);
  /// Control, camera, drives (`drives`: the short CiA 402 state per axis), parameters.
  void showHealth(const runtime::Snapshot& snap, const std::array<const char*, 6>& drives);

 private:
  QLabel* engine_ = nullptr;
  QLabel* recorder_ = nullptr;
  QLabel* control_ = nullptr;
  QLabel* camera_ = nullptr;
  QLabel* drives_ = nullptr;
  QLabel* pending_ = nullptr;
};

}  // namespace dartcatch::ui
