#pragma once
// The throw logs the replay tests share (replay_test.cpp, replay_browser_test.cpp): three
// throws of the lockstep catch loop (runtime::CatchLoop) recorded by the flight recorder into a
// temporary folder, once per test run, plus a corrupt file; and the replay window on them.

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QTemporaryDir>
#include <QTest>
#include <memory>
#include <vector>

#include "io/log/throw_log.hpp"
#include "runtime/catch_loop.hpp"
#include "ui/replay_browser.hpp"
#include "ui/replay_window.hpp"
#include "ui_test.hpp"

namespace dartcatch::ui_test {

namespace config = dartcatch::config;
namespace io = dartcatch::io;
namespace ui = dartcatch::ui;
using dartcatch::model::Ring;
using dartcatch::model::TargetArea;

// The logs, written once for the whole test object.
struct Logs {
  QTemporaryDir dir;
  io::ConfigTexts texts;
  std::vector<QString> files;  ///< the three throw files
  QString corrupt;

  Logs() {
    texts = config::load_config_with_texts(DARTCATCH_SOURCE_DIR "/resources/config").texts;
    const config::Config& cfg = shipped_config();
    io::RecorderParams rp = cfg.recorder;
    rp.folder = dir.path().toStdString();
    rp.fsync = false;
    {
      io::FlightRecorder recorder(rp, {texts, ""});
      struct Throw {
        const char* profile;
        TargetArea target;
        std::uint64_t seed;
      };
      const Throw throws[] = {{"amateur", {Ring::kTriple, 20}, 7},
                              {"amateur", {Ring::kDouble, 5}, 8},
                              {"wild", {Ring::kOuterSingle, 11}, 5}};
      int index = 1;
      for (const Throw& t : throws) {
        dartcatch::runtime::CatchLoopOptions o;
        o.profile = t.profile;
        dartcatch::runtime::CatchLoop loop(cfg, o);
        loop.set_recorder(&recorder);
        (void)loop.run_throw(t.target, t.seed, index++);
      }
      if (!recorder.wait_idle(60.0)) qFatal("the recorder did not finish");
    }
    for (const QFileInfo& f :
         QDir(dir.path()).entryInfoList({"throw_*.h5"}, QDir::Files, QDir::Name)) {
      files.push_back(f.absoluteFilePath());
    }
    corrupt = dir.filePath("throw_0099.h5");
    QFile bad(corrupt);
    if (!bad.open(QIODevice::WriteOnly)) qFatal("cannot write the corrupt file");
    bad.write(QByteArray(4096, 'x'));
  }
};

inline Logs& logs() {
  static Logs l;
  return l;
}

// Waits until the browser's reader thread has read every listed file.
inline void wait_listed(ui::ThrowBrowser* b) {
  if (!QTest::qWaitFor([b] { return !b->model()->loading(); }, 60000)) {
    qWarning("the throw browser is still reading after 60 s");
  }
}

inline std::unique_ptr<ui::ReplayWindow> make_window() {
  auto w = std::make_unique<ui::ReplayWindow>(shipped_config());
  w->resize(1680, 1000);
  w->show();
  [[maybe_unused]] const bool exposed = QTest::qWaitForWindowExposed(w.get());
  w->setFolder(logs().dir.path());
  wait_listed(w->browser());
  return w;
}

// The rows of the view (proxy order) as file names.
inline QStringList shown_files(const ui::ThrowBrowser* b) {
  QStringList out;
  for (int r = 0; r < b->proxy()->rowCount(); ++r) out << b->shownEntry(r).file;
  return out;
}

}  // namespace dartcatch::ui_test
