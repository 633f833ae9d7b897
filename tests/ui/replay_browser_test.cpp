// The replay browser (issue 8) on real throw logs (replay_logs.hpp): it lists them as
// read_throw_log reads them, sorts and filters, survives crafted files next to good ones, and
// shows new throws as they land.

#include "ui/replay_browser.hpp"

#include <QAbstractScrollArea>
#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>
#include <QTextStream>
#include <QToolButton>

#include "engine/io/log_craft.hpp"
#include "io/log/throw_log.hpp"
#include "replay_logs.hpp"
#include "ui/replay_data.hpp"
#include "ui/replay_window.hpp"
#include "ui_test.hpp"

namespace {

namespace io = dartcatch::io;
namespace ui = dartcatch::ui;
using dartcatch::model::Ring;
using dartcatch::ui_test::logs;
using dartcatch::ui_test::make_window;
using dartcatch::ui_test::shown_files;
using dartcatch::ui_test::wait_listed;

class ReplayBrowserTest : public QObject {
  Q_OBJECT

 private slots:
  void browserListsEveryThrowAsTheReaderReadsIt() {
    auto w = make_window();
    ui::ThrowTableModel* m = w->browser()->model();
    QCOMPARE(m->rowCount(), 4);
    for (const QString& f : logs().files) {
      const io::ThrowLog log = io::read_throw_log(f.toStdString());
      const int row = m->rowOf(QFileInfo(f).fileName());
      QVERIFY2(row >= 0, qPrintable(f));
      const ui::ThrowEntry& e = m->entry(row);
      QVERIFY(e.readable);
      QCOMPARE(e.index, int(log.header.index));
      QCOMPARE(e.target.toStdString(), log.target_name);
      QCOMPARE(e.area.toStdString(), log.area_name);
      QCOMPARE(e.hit, log.outcome.area == log.header.target);
      QVERIFY(log.has_outcome && log.outcome.has_impact);
      QCOMPARE(e.miss_distance, log.outcome.miss_distance);
      auto cell = [&](int col) { return m->data(m->index(row, col)).toString(); };
      QCOMPARE(cell(ui::ThrowTableModel::kTarget), QString::fromStdString(log.target_name));
      QCOMPARE(cell(ui::ThrowTableModel::kArea), QString::fromStdString(log.area_name));
      QCOMPARE(cell(ui::ThrowTableModel::kMiss),
               QString::number(log.outcome.miss_distance * 1e3, 'f', 1));
      // Key timings: the events of the log, after the release.
      QVERIFY(e.from_release);
      for (const io::EventSample& ev : log.events) {
        if (ev.kind == std::uint8_t(io::EventKind::kImpact)) {
          QCOMPARE(e.impact, ev.time - log.outcome.release_time);
        }
      }
      QVERIFY(e.detection > 0 && e.first_prediction > e.detection && e.impact > e.settled);
    }
    // The corrupt file: listed as unreadable with the reader's message.
    const int bad = m->rowOf("throw_0099.h5");
    QVERIFY(bad >= 0);
    QVERIFY(!m->entry(bad).readable);
    QString reader_message;
    try {
      (void)io::read_throw_log(logs().corrupt.toStdString());
    } catch (const io::LogError& e) {
      reader_message = QString::fromUtf8(e.what());
    }
    QVERIFY(!reader_message.isEmpty());
    QCOMPARE(m->entry(bad).error, reader_message);
    QVERIFY2(m->data(m->index(bad, ui::ThrowTableModel::kResult)).toString().endsWith("unreadable"),
             qPrintable(m->data(m->index(bad, ui::ThrowTableModel::kResult)).toString()));
    QVERIFY(m->data(m->index(bad, 0), Qt::ToolTipRole).toString().contains(reader_message));
    QVERIFY(
        m->data(m->index(bad, ui::ThrowTableModel::kFile)).toString().contains("not an HDF5 file"));
    // Opening it is refused with the reader's message, not a crash.
    QVERIFY(!w->openThrow(logs().corrupt));
    QVERIFY2(w->errorText().contains(reader_message), qPrintable(w->errorText()));
  }

  void anEpisodeWithoutAThrowIsListedAsSuch() {
    // Issue 19: an armed episode a stop (or a disarm) ended before any throw was listed as
    // "OFF ✘ miss". As the engine closes it: an outcome without an impact, release unknown.
    io::ThrowLog log;
    log.header.start_time = 12.0;
    log.header.target = {Ring::kTriple, 20};
    log.has_outcome = true;
    log.outcome.end_time = 13.0;
    log.area_name = "MISS";
    QVERIFY(!ui::summarize_throw(log).thrown);
    log.outcome.truth = 1;  // a release before the episode is not its throw either
    log.outcome.release_time = 5.0;
    QVERIFY(!ui::summarize_throw(log).thrown);
    log.outcome.release_time = 12.5;  // released in the episode: a dart that missed the board
    log.area_name = "OFF";
    QVERIFY(ui::summarize_throw(log).thrown);
    log.outcome.release_time = 0.0;  // a robot: the tracker saw the throw
    log.events.push_back(io::make_event(12.4, io::EventKind::kThrowDetected, "throw detected"));
    QVERIFY(ui::summarize_throw(log).thrown);
  }

  void browserSortsAndFilters() {
    auto w = make_window();
    ui::ThrowBrowser* b = w->browser();
    b->view()->sortByColumn(ui::ThrowTableModel::kMiss, Qt::AscendingOrder);
    std::vector<double> miss;
    for (int r = 0; r < b->proxy()->rowCount(); ++r) miss.push_back(b->shownEntry(r).miss_distance);
    QCOMPARE(int(miss.size()), 4);
    QVERIFY(std::is_sorted(miss.begin(), miss.begin() + 3));
    QVERIFY(std::isnan(miss[3]));  // the unreadable file (no miss) sorts last
    b->view()->sortByColumn(ui::ThrowTableModel::kMiss, Qt::DescendingOrder);
    QVERIFY(b->shownEntry(0).miss_distance >= b->shownEntry(1).miss_distance);
    QVERIFY(std::isnan(b->shownEntry(3).miss_distance));  // unknown last in both orders
    b->view()->sortByColumn(ui::ThrowTableModel::kIndex, Qt::AscendingOrder);
    QCOMPARE(shown_files(b),
             (QStringList{"throw_0001.h5", "throw_0002.h5", "throw_0003.h5", "throw_0099.h5"}));
    // Free text, target and result filters.
    QTest::keyClicks(b->filterEdit(), "d5");
    QCOMPARE(shown_files(b), QStringList{"throw_0002.h5"});
    b->filterEdit()->clear();
    QCOMPARE(b->proxy()->rowCount(), 4);
    const int t20 = b->targetBox()->findData("T20");
    QVERIFY(t20 > 0);
    b->targetBox()->setCurrentIndex(t20);
    QCOMPARE(shown_files(b), QStringList{"throw_0001.h5"});
    b->targetBox()->setCurrentIndex(0);
    b->resultBox()->setCurrentIndex(b->resultBox()->findData("unreadable"));
    QCOMPARE(shown_files(b), QStringList{"throw_0099.h5"});
    int hits = 0;
    for (int r = 0; r < b->model()->rowCount(); ++r) hits += b->model()->entry(r).hit;
    b->resultBox()->setCurrentIndex(b->resultBox()->findData("hit"));
    QCOMPARE(b->proxy()->rowCount(), hits);
    b->resultBox()->setCurrentIndex(b->resultBox()->findData("miss"));
    QCOMPARE(b->proxy()->rowCount(), 3 - hits);
  }

  // Issue 14, item 7: a folder of good logs next to crafted ones (a dataset of rank 8, an extent
  // far beyond the stored bytes, a truncated and an empty file, a kept `.broken` from a crash):
  // the browser lists every one, the bad ones as unreadable with the reader's message, the good
  // ones readable; the reading happens on the model's worker thread (setFolder returns with the
  // rows still "loading"); opening a bad one is refused; the process survives.
  void browserSurvivesCraftedFilesNextToGoodOnes() {
    QTemporaryDir dir;
    const auto at = [&](const char* n) { return dir.filePath(n); };
    for (const QString& f : logs().files) {
      QVERIFY(QFile::copy(f, dir.filePath(QFileInfo(f).fileName())));
    }
    QVERIFY(QFile::copy(logs().files[0], at("throw_0011.h5")));
    QVERIFY(dartcatch::test_log::replace_dataset(at("throw_0011.h5").toStdString(), "/cycles/time",
                                                 H5T_IEEE_F64LE, {8, 1, 1, 1, 1, 1, 1, 1},
                                                 {8, 1, 1, 1, 1, 1, 1, 1}, 8));
    QVERIFY(QFile::copy(logs().files[1], at("throw_0012.h5")));
    QVERIFY(dartcatch::test_log::replace_dataset(at("throw_0012.h5").toStdString(),
                                                 "/frames/covariance", H5T_IEEE_F64LE,
                                                 {5'000'000, 10, 10}, {16, 10, 10}, 16));
    QFile src(logs().files[2]);
    QVERIFY(src.open(QIODevice::ReadOnly));
    const QByteArray full = src.readAll();
    const auto put = [&](const char* n, const QByteArray& bytes) {
      QFile f(at(n));
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(bytes);
    };
    put("throw_0013.h5", full.left(full.size() / 3));
    put("throw_0014.h5", QByteArray());
    put("throw_0015.h5.broken", full.left(full.size() / 2));
    put("throw_0016.h5.part", full.left(100));  // being written: not listed
    ui::ThrowBrowser b;
    b.resize(1200, 500);
    b.show();
    b.setFolder(dir.path());
    ui::ThrowTableModel* m = b.model();
    QCOMPARE(m->rowCount(), 8);
    QVERIFY2(m->loading(), "the files are read off the GUI thread, after setFolder returned");
    wait_listed(&b);
    for (const QString& f : logs().files) {
      const int row = m->rowOf(QFileInfo(f).fileName());
      QVERIFY(row >= 0);
      QVERIFY2(m->entry(row).readable, qPrintable(m->entry(row).error));
    }
    const std::pair<const char*, const char*> bad[] = {
        {"throw_0011.h5", "dataset /cycles/time has rank 8, expected 1"},
        {"throw_0012.h5", "dataset /frames/covariance claims 4000000000 bytes but stores"},
        {"throw_0013.h5", "throw_0013.h5: "},
        {"throw_0014.h5", "throw_0014.h5: "},
        {"throw_0015.h5.broken", "kept by the next recorder at start"}};
    for (const auto& [file, what] : bad) {
      const int row = m->rowOf(file);
      QVERIFY2(row >= 0, file);
      const ui::ThrowEntry& e = m->entry(row);
      QVERIFY2(!e.readable, file);
      QVERIFY2(e.error.contains(what), qPrintable(QString(file) + ": " + e.error));
      const QString result = m->data(m->index(row, ui::ThrowTableModel::kResult)).toString();
      QVERIFY2(result.endsWith("unreadable"), qPrintable(result));
      QVERIFY(m->data(m->index(row, 0), Qt::ToolTipRole).toString().contains(e.error));
    }
    QCOMPARE(m->rowOf("throw_0016.h5.part"), -1);
    ui::ReplayWindow w(dartcatch::ui_test::shipped_config());
    QVERIFY(!w.openThrow(at("throw_0011.h5")));
    QVERIFY2(w.errorText().contains("rank 8"), qPrintable(w.errorText()));
    QVERIFY(w.openThrow(dir.filePath(QFileInfo(logs().files[0]).fileName())));
  }

  void newThrowsAppearAsTheyLand() {
    auto w = make_window();
    QCOMPARE(w->browser()->model()->rowCount(), 4);
    const QString copy = logs().dir.filePath("throw_0004.h5");
    QVERIFY(QFile::copy(logs().files[0], copy));
    // QFileSystemWatcher (debounced 300 ms), else the 2 s poll.
    QTRY_COMPARE_WITH_TIMEOUT(w->browser()->model()->rowCount(), 5, 8000);
    wait_listed(w->browser());
    const int row = w->browser()->model()->rowOf("throw_0004.h5");
    QVERIFY(w->browser()->model()->entry(row).readable);
    QCOMPARE(w->browser()->model()->entry(row).target, QString("T20"));
    QVERIFY(QFile::remove(copy));
    QTRY_COMPARE_WITH_TIMEOUT(w->browser()->model()->rowCount(), 4, 8000);
  }
};

dartcatch::ui_test::Register<ReplayBrowserTest> reg;

}  // namespace

#include "replay_browser_test.moc"
