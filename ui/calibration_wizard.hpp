#pragma once
// CalibrationWizard (issue 18): the commissioning procedures of `dartcatch-cli calibrate`
// (docs/commissioning.md) from the window, one page per step — cameras, board, frame, latency,
// dart — then a summary.
//
// A step runs as the command line runs it, in a child process (QProcess: the window stays live,
// Cancel ends it): `dartcatch-cli --config IN calibrate STEP --world W --seed S --out
// OUT/N_STEP` in simulation, `… calibrate STEP --camera C --drives D --out …` on a robot (the
// first page names its endpoints: dartcatch-sim, or Motive and a drive gateway; the window's
// engine lets go of the robot first), where IN is the configuration the steps before identified and
// the operator accepted — the first step's the configuration in force, written to OUT/0_start. The
// page shows the step's progress (its output lines), the identified keys of its report.json
// (before, after, 95 % interval; in simulation the world's truth, the error and whether it lies
// within the documented tolerance), the fit as a plot (report.json `plot`, on the application's one
// plot widget) and a refusal's reason. **Accept** takes the step's configuration for the steps
// after it; **Reject** (or a refusal) runs them on the one before. The summary merges the accepted
// steps' overlay.yaml into OUT/overlay.yaml and copies the last accepted step's complete folder
// to OUT/final, the folder to start with (`dartcatch --config OUT/final`).
//
// Where the steps run: the simulated world the first page names, or the robot whose endpoints it
// names. The dart step fits simulated flights, or the throw logs of a folder (a robot's: needed
// there).

#include <QString>
#include <QStringList>
#include <QWizard>
#include <QWizardPage>
#include <functional>
#include <memory>
#include <vector>

#include "runtime/engine_api.hpp"  // io::ConfigTexts
#include "ui/signal_store.hpp"

class QButtonGroup;
class QComboBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QProcess;
class QProgressBar;
class QPushButton;
class QRadioButton;
class QSpinBox;
class QTableWidget;

namespace dartcatch::ui {

class SignalPlot;

struct CalibrationWizardOptions {
  QString cli;            ///< the dartcatch-cli executable
  io::ConfigTexts texts;  ///< the configuration in force (the first step's input)
  QString out;            ///< the output folder ("": under the user's data folder)
  QString world = "typical_lab";
  int seed = 1;
  int dart_throws = 40;  ///< simulated flights of the dart step
  /// A robot's endpoints "IPv4[:PORT]" (`calibrate … --camera C --drives D`); both empty: the
  /// simulated world.
  QString robot_camera, robot_multicast, robot_drives;
  QString dart_logs;  ///< the dart step's flights: a folder of throw logs ("" = simulated)
  /// l_D as the lab balanced the dart, in mm ("" = dart.yaml's; `--centre-of-gravity`).
  QString dart_centre_of_gravity_mm;
  /// Called before a step moves the robot: whoever holds its drives (the window's engine) lets
  /// go, since the robot serves one master at a time.
  std::function<void()> release_robot;
};

class CalibrationWizard;

/// One step's page: Run, progress, the identified keys, the fit plot, Accept / Reject.
class CalibrationStepPage : public QWizardPage {
  Q_OBJECT

 public:
  enum class Outcome : std::uint8_t { kNotRun, kRunning, kIdentified, kRefused, kFailed };

  CalibrationStepPage(CalibrationWizard* wizard, int index, const QString& step);
  ~CalibrationStepPage() override;

  [[nodiscard]] const QString& step() const { return step_; }
  [[nodiscard]] Outcome outcome() const { return outcome_; }
  [[nodiscard]] bool accepted() const;
  /// The folder the step writes (OUT/N_STEP).
  [[nodiscard]] QString folder() const;
  [[nodiscard]] QPushButton* runButton() const { return run_; }
  [[nodiscard]] QRadioButton* acceptButton() const { return accept_; }
  [[nodiscard]] QRadioButton* rejectButton() const { return reject_; }
  [[nodiscard]] QTableWidget* table() const { return table_; }
  [[nodiscard]] SignalPlot* plot() const { return plot_; }
  [[nodiscard]] QString statusText() const;
  [[nodiscard]] QString logText() const;

  bool isComplete() const override;
  void initializePage() override;

 signals:
  void finished();  ///< the step's process ended (any outcome)

 public slots:
  void run();

 private:
  void on_finished(int exit_code);
  void show_report(const QString& report_path);
  void set_status(const QString& text, bool error);
  void clear_choice();

  CalibrationWizard* wizard_;
  int index_;
  QString step_;
  Outcome outcome_ = Outcome::kNotRun;
  QLabel* input_ = nullptr;
  QPushButton* run_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  QTableWidget* table_ = nullptr;
  SignalPlot* plot_ = nullptr;
  SignalStore store_;
  QRadioButton* accept_ = nullptr;
  QRadioButton* reject_ = nullptr;
  QButtonGroup* choice_ = nullptr;
  QProcess* process_ = nullptr;
};

class CalibrationWizard : public QWizard {
  Q_OBJECT

 public:
  explicit CalibrationWizard(CalibrationWizardOptions options, QWidget* parent = nullptr);

  /// cameras, board, frame, latency, dart: the order of `calibrate all`.
  static const QStringList& steps();

  [[nodiscard]] const CalibrationWizardOptions& options() const { return options_; }
  [[nodiscard]] CalibrationStepPage* stepPage(int i) const {
    return pages_[static_cast<std::size_t>(i)];
  }
  /// The output folder, the world and the seed as the first page has them.
  [[nodiscard]] QString outFolder() const;
  [[nodiscard]] QString world() const;
  [[nodiscard]] int seed() const;
  /// The robot's endpoints as the first page has them; onRobot(): either is given.
  [[nodiscard]] QString robotCamera() const;
  [[nodiscard]] QString robotDrives() const;
  [[nodiscard]] bool onRobot() const;
  [[nodiscard]] QString dartLogs() const;
  /// The first page's centre of gravity [mm] as typed ("" = dart.yaml's).
  [[nodiscard]] QString dartCentreOfGravity() const;
  /// The command line of `step` (the arguments after the executable) on `in` into `out`; empty
  /// with `*why` set if the step cannot run so (the dart step on a robot without throw logs).
  [[nodiscard]] QStringList stepArguments(const QString& step, const QString& in,
                                          const QString& out, QString* why) const;
  /// The configuration step `index` runs on: the last accepted step's folder before it, else
  /// OUT/0_start.
  [[nodiscard]] QString inputFolder(int index) const;
  /// inputFolder(index), with OUT/0_start written from the configuration in force if that is it
  /// and it is not there yet (a step's run).
  QString prepareInput(int index);
  /// What the summary wrote ("" before it).
  [[nodiscard]] QString overlayPath() const { return overlay_path_; }
  [[nodiscard]] QString finalFolder() const { return final_folder_; }
  [[nodiscard]] QString summaryText() const;

  /// The summary page: merges the accepted overlays into OUT/overlay.yaml and copies the last
  /// accepted folder to OUT/final. Returns an error text ("" on success).
  QString writeResult();

 signals:
  /// The summary wrote OUT/final (the complete configuration folder).
  void configurationWritten(const QString& folder);

 private:
  CalibrationWizardOptions options_;
  std::vector<CalibrationStepPage*> pages_;
  QLineEdit* out_ = nullptr;
  QComboBox* world_ = nullptr;
  QSpinBox* seed_ = nullptr;
  QLineEdit* camera_ = nullptr;
  QLineEdit* drives_ = nullptr;
  QLineEdit* logs_ = nullptr;
  QLineEdit* centre_of_gravity_ = nullptr;
  QLabel* summary_ = nullptr;
  QString overlay_path_, final_folder_;
};

}  // namespace dartcatch::ui
