#include "ui/status_fields.hpp"

#include <QLabel>
#include <QStatusBar>
#include <QStringList>

#include "ui/style.hpp"

namespace dartcatch::ui {
namespace {

QString link_style(bool ok) {
  return ok ? QString() : QString("color: %1; font-weight: bold").arg(style::css(style::kFault));
}

}  // namespace

StatusFields::StatusFields(QStatusBar* bar) : QObject(bar) {
  auto make = [bar](const QString& name) {
    auto* l = new QLabel(bar);
    l->setObjectName(name);
    bar->addPermanentWidget(l);
    return l;
  };
  engine_ = new QLabel(bar);  // left, stretching: what the engine is connected to
  engine_->setObjectName("status_engine");
  // Takes what the permanent fields leave (a long robot description must not clip them).
  engine_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  bar->addWidget(engine_, 1);
  recorder_ = make("status_recorder");
  control_ = make("status_control");
  camera_ = make("status_camera");
  drives_ = make("status_drives");
  pending_ = make("status_pending");
  drives_->setToolTip(
      tr("CiA 402 state per axis: OE operation enabled, SO switched on, "
         "RTSO ready to switch on, SOD switch-on disabled, QS quick stop"));
}

void StatusFields::showEngine(const runtime::EngineInfo& info) {
  const QString description = QString::fromStdString(info.description);
  engine_->setText(description);
  engine_->setToolTip(
      description + "\n" +
      (info.log_folder.empty()
           ? tr("not recording (start with --log DIR)")
           : tr("throw logs in %1").arg(QString::fromStdString(info.log_folder.string()))));
}

void StatusFields::showRecorder(const runtime::EngineInfo& info, const io::RecorderHealth& h,
                                std::uint64_t frames_unlogged) {
  if (info.log_folder.empty()) {
    recorder_->setText(tr("recorder off"));
    recorder_->setStyleSheet(QString("color: %1").arg(style::css(style::kTextDim)));
    return;
  }
  // The engine's own tracking → control ring loses frames for the log too (Snapshot).
  const std::uint64_t drops =
      h.cycles_dropped + h.frames_dropped + h.events_dropped + h.markers_dropped + frames_unlogged;
  const bool failing = h.state != io::RecorderState::kOk;
  QString text = (h.throws_written == 1 ? tr("recorder %1 throw · drops %2")
                                        : tr("recorder %1 throws · drops %2"))
                     .arg(h.throws_written)
                     .arg(drops);
  if (h.throws_failed > 0) text += tr(" · %1 failed").arg(h.throws_failed);
  if (failing) {
    text = tr("recorder %1: %2 · %3")
               .arg(io::to_string(h.state), QString::fromStdString(h.message), text);
  }
  recorder_->setText(text);
  recorder_->setToolTip(
      tr("flight recorder: throws written, samples dropped (a ring full: %1 cycles, %2 frames, "
         "%3 events, %4 markers in the recorder, %5 frames between tracking and control), last "
         "file %6")
          .arg(h.cycles_dropped)
          .arg(h.frames_dropped)
          .arg(h.events_dropped)
          .arg(h.markers_dropped)
          .arg(frames_unlogged)
          .arg(QString::fromStdString(h.last_file.string())));
  recorder_->setStyleSheet(failing || drops > 0 || h.throws_failed > 0
                               ? QString("color: %1; font-weight: bold")
                                     .arg(style::css(failing ? style::kFault : style::kWarn))
                               : QString());
}

void StatusFields::showHealth(const runtime::Snapshot& snap,
                              const std::array<const char*, 6>& drives) {
  control_->setText(tr("control %1 kHz · overruns %2")
                        .arg(snap.control_rate * 1e-3, 0, 'f', 2)
                        .arg(snap.overruns));
  QString camera = snap.camera_link_ok ? tr("camera %1 fps · latency %2 ms")
                                             .arg(snap.camera_rate, 0, 'f', 0)
                                             .arg(snap.camera_latency * 1e3, 0, 'f', 1)
                                       : tr("camera LINK LOST (no frames)");
  if (snap.camera_frames_dropped > 0) camera += tr(" · %1 dropped").arg(snap.camera_frames_dropped);
  camera_->setText(camera);
  camera_->setToolTip(tr("camera frames lost before the tracker (a queue full): %1")
                          .arg(snap.camera_frames_dropped));
  style::set_style_sheet(camera_, link_style(snap.camera_link_ok));
  QStringList names;
  for (const char* d : drives) names << QString::fromLatin1(d);
  drives_->setText(snap.drive_link_ok
                       ? tr("drives %1").arg(names.join(' '))
                       : tr("drives LINK LOST (no feedback) %1").arg(names.join(' ')));
  style::set_style_sheet(drives_, link_style(snap.drive_link_ok));
  pending_->setText(snap.params_pending ? tr("PARAMETERS PENDING") : tr("parameters in force"));
  style::set_style_sheet(pending_,
                         snap.params_pending
                             ? QString("color: %1; font-weight: bold").arg(style::css(style::kWarn))
                             : QString("color: %1").arg(style::css(style::kTextDim)));
}

}  // namespace dartcatch::ui
