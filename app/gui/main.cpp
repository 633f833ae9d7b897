// dartcatch: the operator application (docs/operator-app.md) on the embedded simulator.
//   dartcatch [--config DIR] [--no-gl] [--profile NAME] [--seed N] [--auto-throw]
//             [--log DIR] [--screenshot FILE --quit-after S]
#include <QApplication>
#include <QCommandLineParser>
#include <QMessageBox>
#include <QTimer>
#include <cstdio>

#include "io/config.hpp"
#include "runtime/engine_api.hpp"
#include "ui/board_view_3d.hpp"
#include "ui/main_window.hpp"
#include "ui/style.hpp"

int main(int argc, char** argv) {
  using namespace dartcatch;
  ui::set_default_gl_format();  // before QApplication: core 3.3 for every GL widget
  QApplication app(argc, argv);
  QApplication::setApplicationName("dartcatch");
  QApplication::setOrganizationName("dartcatch");
  QApplication::setApplicationVersion("0.1");
  ui::style::apply(app);

  QCommandLineParser cli;
  cli.setApplicationDescription("Dartcatch operator application (embedded simulator)");
  cli.addHelpOption();
  cli.addVersionOption();
  const QCommandLineOption config_opt("config", "Configuration folder (default: the shipped one).",
                                      "DIR", QString::fromStdString(io::default_config_dir().string()));
  const QCommandLineOption no_gl("no-gl", "Never use OpenGL: the 2D QPainter view.");
  const QCommandLineOption profile("profile", "Simulated thrower profile.", "NAME", "amateur");
  const QCommandLineOption seed("seed", "Seed of the simulation.", "N", "1");
  const QCommandLineOption auto_throw("auto-throw", "Start with a throw every few seconds.");
  const QCommandLineOption log_dir("log", "Flight recorder folder (throw logs).", "DIR");
  const QCommandLineOption shot("screenshot", "Save the window as PNG before quitting.", "FILE");
  const QCommandLineOption quit("quit-after", "Quit after S seconds (with --screenshot).", "S");
  cli.addOptions({config_opt, no_gl, profile, seed, auto_throw, log_dir, shot, quit});
  cli.process(app);

  io::LoadedConfig loaded;
  try {
    loaded = io::load_config_with_texts(cli.value(config_opt).toStdString());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dartcatch: %s\n", e.what());
    QMessageBox::critical(nullptr, "Dartcatch", QString::fromUtf8(e.what()));
    return 2;
  }
  runtime::SimulatedEngineOptions options;
  options.seed = cli.value(seed).toULongLong();
  options.profile = cli.value(profile).toStdString();
  options.auto_throw = cli.isSet(auto_throw);
  options.log_folder = cli.value(log_dir).toStdString();
  std::unique_ptr<runtime::Engine> engine;
  try {
    engine = runtime::make_simulated_engine(loaded.config, options);
    engine->start();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dartcatch: cannot start the engine: %s\n", e.what());
    QMessageBox::critical(nullptr, "Dartcatch", QString::fromUtf8(e.what()));
    return 2;
  }
  ui::MainWindowOptions window_options;
  window_options.force_2d = cli.isSet(no_gl);
  ui::MainWindow window(std::move(engine), std::move(loaded.texts), window_options);
  window.show();
  if (cli.isSet(quit)) {
    QTimer::singleShot(int(cli.value(quit).toDouble() * 1000), &window, [&] {
      if (cli.isSet(shot)) window.grab().save(cli.value(shot));
      QApplication::quit();
    });
  }
  return QApplication::exec();
}
