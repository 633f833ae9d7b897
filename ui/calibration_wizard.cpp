#include "ui/calibration_wizard.hpp"

#include <yaml-cpp/yaml.h>

#include <QButtonGroup>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QRadioButton>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "ui/signal_plot.hpp"
#include "ui/style.hpp"

namespace dartcatch::ui {
namespace {

/// What each step identifies (the page's subtitle).
QString describe(const QString& step) {
  if (step == "cameras") {
    return QObject::tr(
        "camera.yaml extrinsic: the robot through 12 poses; at each standstill the board markers "
        "as the cameras see them against the forward kinematics (Kabsch, then "
        "Levenberg–Marquardt with outlier rejection).");
  }
  if (step == "board") {
    return QObject::tr(
        "board.yaml mount and surface_z: the same poses through the registration in force; the "
        "board's mounting on the end effector and its face plane.");
  }
  if (step == "frame") {
    return QObject::tr(
        "shaper.yaml frequency and damping: an unshaped test move, the seen board minus the "
        "forward kinematics, the DFT (Fig. 7.10) and Eq. 5.5 fitted (thesis Sect. 7.3).");
  }
  if (step == "latency") {
    return QObject::tr(
        "camera.yaml clock_offset: shaped moves in y, the seen board against the forward "
        "kinematics shifted by the clock offset τ.");
  }
  return QObject::tr(
      "dart.yaml aerodynamics (C_f, C_d, C_l of Eq. 6.20) and the marker spacing (Eq. 6.10) "
      "fitted over simulated flights.");
}

QString number(const QJsonValue& v) {
  if (!v.isDouble()) return QStringLiteral("—");
  return QString::number(v.toDouble(), 'g', 6);
}

const QColor kSeriesColors[] = {QColor(0x60, 0xa5, 0xfa), QColor(0xf5, 0x9e, 0x0b),
                                QColor(0x34, 0xd3, 0x99), QColor(0xf4, 0x72, 0xb6)};

/// Merges map `from` into `into` (later keys win; maps recursively).
void merge(YAML::Node into, const YAML::Node& from) {
  for (const auto& kv : from) {
    const std::string key = kv.first.as<std::string>();
    if (kv.second.IsMap() && into[key] && into[key].IsMap()) {
      merge(into[key], kv.second);
    } else {
      into[key] = YAML::Clone(kv.second);
    }
  }
}

}  // namespace

// ---- a step's page ---------------------------------------------------------------------------

CalibrationStepPage::CalibrationStepPage(CalibrationWizard* wizard, int index, const QString& step)
    : wizard_(wizard), index_(index), step_(step) {
  setTitle(tr("%1. %2").arg(index + 1).arg(step));
  setSubTitle(describe(step));
  auto* v = new QVBoxLayout(this);
  input_ = new QLabel(this);
  input_->setObjectName("calibration_input");
  input_->setWordWrap(true);
  v->addWidget(input_);
  auto* row = new QHBoxLayout;
  run_ = new QPushButton(tr("Run %1").arg(step), this);
  run_->setObjectName("calibration_run");
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1);
  progress_->setValue(0);
  progress_->setTextVisible(false);
  status_ = new QLabel(tr("not run"), this);
  status_->setObjectName("calibration_status");
  status_->setWordWrap(true);
  row->addWidget(run_);
  row->addWidget(progress_, 1);
  v->addLayout(row);
  v->addWidget(status_);
  table_ = new QTableWidget(0, 7, this);
  table_->setObjectName("calibration_table");
  table_->setHorizontalHeaderLabels(
      {tr("key"), tr("before"), tr("after"), tr("± 95 %"), tr("truth"), tr("error"), tr("within")});
  table_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
  table_->verticalHeader()->setVisible(false);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setMaximumHeight(170);
  v->addWidget(table_);
  plot_ = new SignalPlot(Qt::AlignTop, this);
  plot_->setStore(&store_);
  plot_->setMinimumHeight(220);
  v->addWidget(plot_, 1);
  log_ = new QPlainTextEdit(this);
  log_->setObjectName("calibration_log");
  log_->setReadOnly(true);
  log_->setMaximumHeight(80);
  v->addWidget(log_);
  auto* choice = new QHBoxLayout;
  accept_ = new QRadioButton(tr("Accept: the steps after this one use what it identified"), this);
  accept_->setObjectName("calibration_accept");
  reject_ = new QRadioButton(tr("Reject (or skip): they use the configuration before it"), this);
  reject_->setObjectName("calibration_reject");
  accept_->setEnabled(false);
  choice_ = new QButtonGroup(this);
  choice_->addButton(accept_);
  choice_->addButton(reject_);
  choice->addWidget(accept_);
  choice->addWidget(reject_);
  v->addLayout(choice);
  connect(run_, &QPushButton::clicked, this, &CalibrationStepPage::run);
  connect(choice_, &QButtonGroup::buttonToggled, this, [this] { emit completeChanged(); });
}

CalibrationStepPage::~CalibrationStepPage() {
  if (process_ != nullptr && process_->state() != QProcess::NotRunning) {
    process_->kill();
    process_->waitForFinished(2000);
  }
}

bool CalibrationStepPage::accepted() const {
  return outcome_ == Outcome::kIdentified && accept_->isChecked();
}

QString CalibrationStepPage::folder() const {
  return QDir(wizard_->outFolder()).filePath(QString("%1_%2").arg(index_ + 1).arg(step_));
}

QString CalibrationStepPage::statusText() const { return status_->text(); }
QString CalibrationStepPage::logText() const { return log_->toPlainText(); }

bool CalibrationStepPage::isComplete() const {
  if (outcome_ == Outcome::kRunning) return false;
  if (reject_->isChecked()) return true;  // rejected, refused, or skipped without a run
  return accepted() && input_->property("ran_on").toString() == wizard_->inputFolder(index_);
}

void CalibrationStepPage::initializePage() {
  const QString in = wizard_->inputFolder(index_);
  const QString ran = input_->property("ran_on").toString();
  input_->setText(tr("runs on the configuration in %1").arg(in));
  if (outcome_ != Outcome::kNotRun && ran != in) {
    // Its result is of another input: not accepted any more (the steps after it must not use it).
    set_status(tr("the configuration before this step changed since it ran: run it again"), true);
    outcome_ = Outcome::kNotRun;
    clear_choice();
    accept_->setEnabled(false);
  }
  emit completeChanged();
}

void CalibrationStepPage::clear_choice() {
  choice_->setExclusive(false);  // an exclusive group cannot uncheck its checked button
  accept_->setChecked(false);
  reject_->setChecked(false);
  choice_->setExclusive(true);
}

void CalibrationStepPage::set_status(const QString& text, bool error) {
  status_->setText(text);
  style::set_style_sheet(status_,
                         QString("color: %1").arg(style::css(error ? style::kFault : style::kOk)));
}

void CalibrationStepPage::run() {
  if (outcome_ == Outcome::kRunning) return;
  const QString in = wizard_->prepareInput(index_);
  const QString out = folder();
  QDir(out).removeRecursively();
  QString why;
  const QStringList args = wizard_->stepArguments(step_, in, out, &why);
  if (args.isEmpty()) {
    outcome_ = Outcome::kFailed;
    set_status(tr("%1: %2").arg(step_, why), true);
    clear_choice();
    reject_->setChecked(true);
    emit completeChanged();
    emit finished();
    return;
  }
  if (wizard_->onRobot() && step_ != "dart" && wizard_->options().release_robot) {
    wizard_->options().release_robot();  // one master at a time
  }
  input_->setProperty("ran_on", in);
  table_->setRowCount(0);
  store_.clear();
  plot_->setCharts({});
  log_->clear();
  log_->appendPlainText(QString("dartcatch-cli %1").arg(args.join(' ')));
  clear_choice();  // no choice until this run has ended
  accept_->setEnabled(false);
  outcome_ = Outcome::kRunning;
  run_->setEnabled(false);
  progress_->setRange(0, 0);  // busy
  set_status(tr("running…"), false);
  delete process_;
  process_ = new QProcess(this);
  process_->setProcessChannelMode(QProcess::MergedChannels);
  connect(process_, &QProcess::readyReadStandardOutput, this, [this] {
    log_->appendPlainText(QString::fromUtf8(process_->readAllStandardOutput()).trimmed());
  });
  connect(process_, &QProcess::finished, this, [this](int code, QProcess::ExitStatus st) {
    on_finished(st == QProcess::NormalExit ? code : -1);
  });
  connect(process_, &QProcess::errorOccurred, this, [this](QProcess::ProcessError e) {
    if (e == QProcess::FailedToStart) on_finished(-1);
  });
  emit completeChanged();
  process_->start(wizard_->options().cli, args);
}

void CalibrationStepPage::on_finished(int exit_code) {
  if (outcome_ != Outcome::kRunning) return;  // errorOccurred and finished both reported it
  log_->appendPlainText(QString::fromUtf8(process_->readAllStandardOutput()).trimmed());
  progress_->setRange(0, 1);
  progress_->setValue(1);
  run_->setEnabled(true);
  const QString report = QDir(folder()).filePath("report.json");
  if (exit_code == 0) {
    outcome_ = Outcome::kIdentified;
    show_report(report);
    accept_->setEnabled(true);
  } else if (exit_code == 3) {  // the data cannot support the fit
    outcome_ = Outcome::kRefused;
    show_report(report);
    reject_->setChecked(true);
  } else {
    outcome_ = Outcome::kFailed;
    // The CLI's reason is its last line ("calibrate STEP: …").
    const QStringList lines = log_->toPlainText().split('\n', Qt::SkipEmptyParts);
    const QString last = lines.isEmpty() ? QString() : lines.back().trimmed();
    const QString why =
        exit_code < 0
            ? tr("%1 did not run (%2)").arg(wizard_->options().cli, process_->errorString())
        : exit_code == 4
            ? tr("the robot did not answer or stopped the step (exit status 4): %1").arg(last)
            : tr("failed with exit status %1: %2").arg(exit_code).arg(last);
    set_status(tr("%1: %2").arg(step_, why), true);
    reject_->setChecked(true);
  }
  emit completeChanged();
  emit finished();
}

void CalibrationStepPage::show_report(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) {
    set_status(tr("no report: %1").arg(path), true);
    return;
  }
  const QJsonObject r = QJsonDocument::fromJson(f.readAll()).object();
  if (outcome_ == Outcome::kRefused) {
    set_status(tr("refused: %1").arg(r.value("refusal").toString()), true);
  } else {
    // The fit's residual: before → after where the step has both (the frame step: one).
    const QJsonObject fit = r.value("fit").toObject();
    const auto mm = [&](const char* key) {
      return QString::number(fit.value(key).toDouble(), 'f', 3);
    };
    const QString residual =
        fit.contains("residual_rms_mm_before")
            ? tr("residual RMS %1 mm → %2 mm")
                  .arg(mm("residual_rms_mm_before"), mm("residual_rms_mm_after"))
            : tr("residual RMS %1 mm").arg(mm("residual_rms_mm"));
    set_status(tr("identified in %1 s: %2 — accept or reject")
                   .arg(r.value("wall_seconds").toDouble(), 0, 'f', 1)
                   .arg(residual),
               false);
  }
  const QJsonArray params = r.value("parameters").toArray();
  table_->setRowCount(int(params.size()));
  for (int i = 0; i < int(params.size()); ++i) {
    const QJsonObject p = params[i].toObject();
    const QJsonObject t = p.value("truth").toObject();
    QString error = QStringLiteral("—");
    if (t.contains("error")) error = number(t.value("error"));
    if (t.contains("error_relative")) {
      error = QString("%1 %").arg(100.0 * t.value("error_relative").toDouble(), 0, 'f', 2);
    }
    const QString within = !t.contains("within_tolerance")        ? QStringLiteral("—")
                           : t.value("within_tolerance").toBool() ? tr("yes")
                                                                  : tr("NO");
    const QStringList cells = {p.value("key").toString(),
                               number(p.value("before")),
                               number(p.value("after")),
                               number(p.value("ci95")),
                               number(t.value("world")),
                               error,
                               within};
    for (int c = 0; c < int(cells.size()); ++c)
      table_->setItem(i, c, new QTableWidgetItem(cells[c]));
  }
  table_->resizeColumnsToContents();
  // The fit as a plot: report.json `plot`, x in the store's seconds (the axis names its unit).
  const QJsonObject plot = r.value("plot").toObject();
  const QJsonArray series = plot.value("series").toArray();
  PlotChart chart;
  chart.title = plot.value("title").toString();
  chart.y_label = plot.value("y_label").toString();
  chart.x_label = plot.value("x_label").toString();
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0;
  for (int i = 0; i < int(series.size()); ++i) {
    const QJsonObject s = series[i].toObject();
    const std::string signal = "series" + std::to_string(i);
    chart.traces.push_back({s.value("name").toString(), signal, 1.0, kSeriesColors[i % 4], false,
                            s.value("points").toBool()});
    const int id = store_.signal(signal);
    const QJsonArray xs = s.value("x").toArray(), ys = s.value("y").toArray();
    for (int k = 0; k < std::min(int(xs.size()), int(ys.size())); ++k) {
      if (!xs[k].isDouble() || !ys[k].isDouble()) continue;
      const double x = xs[k].toDouble();
      store_.push(id, to_ns(x), ys[k].toDouble());
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
    }
  }
  if (!chart.traces.empty() && x1 >= x0) {
    const double pad = x1 > x0 ? 0.03 * (x1 - x0) : 1.0;
    plot_->setCharts({chart});
    plot_->setRange(x0 - pad, x1 + pad);
    plot_->refresh();
  }
}

// ---- the wizard ------------------------------------------------------------------------------

const QStringList& CalibrationWizard::steps() {
  static const QStringList s = {"cameras", "board", "frame", "latency", "dart"};
  return s;
}

CalibrationWizard::CalibrationWizard(CalibrationWizardOptions options, QWidget* parent)
    : QWizard(parent), options_(std::move(options)) {
  setWindowTitle(tr("Commissioning"));
  setObjectName("calibration_wizard");
  setWizardStyle(QWizard::ClassicStyle);
  setOption(QWizard::NoBackButtonOnStartPage);
  resize(980, 820);

  auto* intro = new QWizardPage(this);
  intro->setTitle(tr("Commissioning"));
  intro->setSubTitle(
      tr("The five procedures of `dartcatch-cli calibrate`, each checked before the next one "
         "uses it. Each writes a configuration folder and a report; the last page writes the "
         "overlay of the accepted steps and the folder to start with."));
  auto* form = new QFormLayout(intro);
  QString out = options_.out;
  if (out.isEmpty()) {
    out =
        QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation))
            .filePath("commissioning-" + QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss"));
  }
  out_ = new QLineEdit(out, intro);
  out_->setObjectName("calibration_out");
  form->addRow(tr("Output folder"), out_);
  world_ = new QComboBox(intro);
  world_->setObjectName("calibration_world");
  world_->setEditable(true);  // a world file's path too
  world_->addItems({"nominal", "typical_lab", "rough_lab"});
  world_->setCurrentText(options_.world);
  form->addRow(tr("Simulated world"), world_);
  seed_ = new QSpinBox(intro);
  seed_->setRange(1, 1000000);
  seed_->setValue(options_.seed);
  form->addRow(tr("Seed"), seed_);
  // A text field of the first page: its object name (the UI tests find it), what empty means.
  const auto field = [&](const QString& text, const char* name, const QString& empty,
                         const QString& label) {
    auto* e = new QLineEdit(text, intro);
    e->setObjectName(name);
    e->setPlaceholderText(empty);
    form->addRow(label, e);
    return e;
  };
  camera_ = field(options_.robot_camera, "calibration_camera",
                  tr("simulated (e.g. 127.0.0.1:1510 for a robot)"), tr("Robot: camera server"));
  drives_ = field(options_.robot_drives, "calibration_drives",
                  tr("simulated (e.g. 127.0.0.1:3402 for a robot)"), tr("Robot: drive peer"));
  logs_ = field(options_.dart_logs, "calibration_logs",
                tr("simulated flights (a robot: the folder of its throw logs)"),
                tr("Dart: throw logs"));
  centre_of_gravity_ = field(options_.dart_centre_of_gravity_mm, "calibration_centre_of_gravity",
                             tr("dart.yaml's (the balance point behind marker F)"),
                             tr("Dart: centre of gravity [mm]"));
  centre_of_gravity_->setToolTip(
      tr("l_D: from the front marker F back to the point where the dart balances on a knife "
         "edge. The cameras cannot see it, and 1 mm of it moves the lift constant by about "
         "10 %."));
  // A robot's endpoints make the world and the seed meaningless: shown, but not editable.
  const auto where = [this] {
    world_->setEnabled(!onRobot());
    seed_->setEnabled(!onRobot());
  };
  connect(camera_, &QLineEdit::textChanged, this, where);
  connect(drives_, &QLineEdit::textChanged, this, where);
  where();
  auto* note = new QLabel(
      tr("Without a robot the procedures run in simulation, in the world named here (`calibrate "
         "STEP --world W`); with a robot's camera server or drive peer they move that robot "
         "(`calibrate STEP --camera C --drives D`: dartcatch-sim, or Motive and a drive "
         "gateway; the window's engine lets go of it first). The dart step fits the flights of "
         "a folder of throw logs if one is named — on a robot it needs them — with the dart's "
         "centre of gravity as balanced on a knife edge, if given (the cameras cannot see it)."),
      intro);
  note->setWordWrap(true);
  form->addRow(note);
  addPage(intro);

  for (int i = 0; i < int(steps().size()); ++i) {
    auto* p = new CalibrationStepPage(this, i, steps()[i]);
    pages_.push_back(p);
    addPage(p);
  }

  auto* done = new QWizardPage(this);
  done->setTitle(tr("Result"));
  done->setSubTitle(tr("The accepted steps' keys and the configuration folder they make."));
  auto* dv = new QVBoxLayout(done);
  summary_ = new QLabel(done);
  summary_->setObjectName("calibration_summary");
  summary_->setTextFormat(Qt::RichText);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  summary_->setWordWrap(true);
  summary_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  dv->addWidget(summary_, 1);
  const int done_id = addPage(done);
  connect(this, &QWizard::currentIdChanged, this, [this, done_id](int id) {
    if (id != done_id) return;
    const QString error = writeResult();
    if (!error.isEmpty()) {
      summary_->setText(QString("<span style='color:%1'>%2</span>")
                            .arg(style::css(style::kFault), error.toHtmlEscaped()));
    }
  });
}

QString CalibrationWizard::outFolder() const { return out_->text(); }
QString CalibrationWizard::world() const { return world_->currentText(); }
int CalibrationWizard::seed() const { return seed_->value(); }
QString CalibrationWizard::robotCamera() const { return camera_->text().trimmed(); }
QString CalibrationWizard::robotDrives() const { return drives_->text().trimmed(); }
bool CalibrationWizard::onRobot() const {
  return !robotCamera().isEmpty() || !robotDrives().isEmpty();
}
QString CalibrationWizard::dartLogs() const { return logs_->text().trimmed(); }
QString CalibrationWizard::dartCentreOfGravity() const {
  return centre_of_gravity_->text().trimmed();
}

QStringList CalibrationWizard::stepArguments(const QString& step, const QString& in,
                                             const QString& out, QString* why) const {
  QStringList args = {"--config", in, "calibrate", step};
  if (step == "dart") {
    if (!dartCentreOfGravity().isEmpty()) {
      bool ok = false;
      const double mm = dartCentreOfGravity().toDouble(&ok);
      if (!ok) {
        *why =
            tr("the centre of gravity is a distance in mm (got \"%1\")").arg(dartCentreOfGravity());
        return {};
      }
      args << "--centre-of-gravity" << QString::number(mm / 1000.0, 'g', 12);
    }
    if (!dartLogs().isEmpty()) {
      args << "--logs" << dartLogs();
    } else if (onRobot()) {
      *why =
          tr("on a robot the dart step fits the robot's own flights: name the folder of its "
             "throw logs on the first page");
      return {};
    } else {
      args << "--world" << world() << "--seed" << QString::number(seed()) << "--throws"
           << QString::number(options_.dart_throws);
    }
  } else if (onRobot()) {
    if (!robotCamera().isEmpty()) args << "--camera" << robotCamera();
    if (!options_.robot_multicast.isEmpty()) args << "--multicast" << options_.robot_multicast;
    if (!robotDrives().isEmpty()) args << "--drives" << robotDrives();
  } else {
    args << "--world" << world() << "--seed" << QString::number(seed());
  }
  return args << "--out" << out;
}
QString CalibrationWizard::summaryText() const { return summary_->text(); }

QString CalibrationWizard::inputFolder(int index) const {
  for (int j = index - 1; j >= 0; --j) {
    if (pages_[std::size_t(j)]->accepted()) return pages_[std::size_t(j)]->folder();
  }
  return QDir(outFolder()).filePath("0_start");
}

QString CalibrationWizard::prepareInput(int index) {
  const QString in = inputFolder(index);
  const QString start = QDir(outFolder()).filePath("0_start");
  // The configuration in force, as files (written once per output folder).
  if (in == start && !QFileInfo::exists(QDir(start).filePath("robot.yaml"))) {
    QDir().mkpath(start);
    for (const auto& [name, text] : options_.texts) {
      std::ofstream(QDir(start).filePath(QString::fromStdString(name)).toStdString(),
                    std::ios::binary)
          << text;
    }
  }
  return in;
}

QString CalibrationWizard::writeResult() {
  overlay_path_.clear();
  final_folder_.clear();
  QStringList accepted;
  const CalibrationStepPage* last = nullptr;
  YAML::Node merged(YAML::NodeType::Map);
  for (const CalibrationStepPage* p : pages_) {
    if (!p->accepted()) continue;
    accepted << p->step();
    last = p;
    try {
      merge(merged, YAML::LoadFile(QDir(p->folder()).filePath("overlay.yaml").toStdString()));
    } catch (const YAML::Exception& e) {
      return tr("%1: overlay.yaml: %2").arg(p->folder(), QString::fromStdString(e.what()));
    }
  }
  if (last == nullptr) {
    summary_->setText(
        tr("No step was accepted: nothing written; the configuration in force "
           "stays as it is."));
    return "";
  }
  YAML::Emitter yaml;
  yaml.SetDoublePrecision(17);
  yaml << merged;
  const QString where = onRobot()
                            ? tr("robot: cameras %1, drives %2")
                                  .arg(robotCamera().isEmpty() ? tr("natnet.yaml") : robotCamera(),
                                       robotDrives().isEmpty() ? tr("drives.yaml") : robotDrives())
                            : tr("world %1, seed %2").arg(world()).arg(seed());
  const QString header =
      tr("# Commissioning (dartcatch window, %1): %2\n").arg(where, accepted.join(", "));
  const QString text = header + QString::fromUtf8(yaml.c_str()) + "\n";
  const QDir out(outFolder());
  const QString final_dir = out.filePath("final");
  QDir(final_dir).removeRecursively();
  QDir().mkpath(final_dir);
  for (const QFileInfo& f : QDir(last->folder()).entryInfoList({"*.yaml"}, QDir::Files)) {
    if (f.fileName() == "overlay.yaml") continue;
    if (!QFile::copy(f.filePath(), QDir(final_dir).filePath(f.fileName()))) {
      return tr("cannot copy %1 to %2").arg(f.filePath(), final_dir);
    }
  }
  for (const QString& path :
       {out.filePath("overlay.yaml"), QDir(final_dir).filePath("overlay.yaml")}) {
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate) || f.write(text.toUtf8()) < 0) {
      return tr("cannot write %1").arg(path);
    }
  }
  try {
    (void)config::load_config(final_dir.toStdString());  // what `--config final` will load
  } catch (const std::exception& e) {
    return tr("%1 does not load: %2").arg(final_dir, QString::fromUtf8(e.what()));
  }
  overlay_path_ = out.filePath("overlay.yaml");
  final_folder_ = final_dir;
  summary_->setText(
      tr("<b>Accepted:</b> %1<br><b>Overlay</b> (the accepted keys): %2<pre>%3</pre>"
         "<b>Configuration folder</b>: %4<br>start with <code>dartcatch --config %4</code> (or "
         "<code>dartcatch-cli --config %4 …</code>)")
          .arg(accepted.join(", "), overlay_path_.toHtmlEscaped(), text.toHtmlEscaped(),
               final_folder_.toHtmlEscaped()));
  emit configurationWritten(final_folder_);
  return "";
}

}  // namespace dartcatch::ui
