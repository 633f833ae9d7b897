#pragma once
// ThrowBrowser (issue 8 "Replay and inspection"): the throw logs of one folder (throw_*.h5, as the
// flight recorder writes them, docs/log-format.md) in a table — #, time, target, area hit, result,
// miss distance, the key timings (throw detected, first valid prediction, board settled, impact)
// — sorted and filtered through a QSortFilterProxyModel (free text, target, hit/miss/unreadable).
// A file the reader refuses is listed as unreadable with the reader's message (tool tip and
// "result" column), never a crash; so is a `throw_*.broken` file (a `.part` the flight recorder
// found at start, left by a process that died while writing it). Files are read by
// io::read_throw_log on the model's own worker thread — never on the GUI thread nor on an engine
// thread; the reader treats every file as untrusted (checked ranks, shapes, types, sizes capped
// by the file's storage and a limit; fuzzed: docs/log-format.md "Untrusted files"). The folder is
// watched (QFileSystemWatcher plus a 2 s poll): new throws appear as they land. A file is read once
// per (size, modification time), on a background thread (a whole log takes ≈ 0.1 s): its row shows
// "reading…" until then.

#include <QAbstractTableModel>
#include <QSortFilterProxyModel>
#include <QString>
#include <QWidget>
#include <atomic>
#include <set>
#include <thread>
#include <vector>

#include "ui/replay_data.hpp"

class QComboBox;
class QFileSystemWatcher;
class QLabel;
class QLineEdit;
class QTableView;
class QTimer;

namespace dartcatch::ui {

/// The rows: one ThrowEntry per throw_*.h5 (and throw_*.broken) file of the folder.
class ThrowTableModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column {
    kIndex,
    kTime,
    kTarget,
    kArea,
    kResult,
    kMiss,
    kDetection,
    kFirstPrediction,
    kSettled,
    kImpact,
    kProfile,
    kFile,
    kColumnCount
  };
  /// Sort role: the raw value (numbers as double, NaN/unknown sorts last).
  static constexpr int kSortRole = Qt::UserRole + 1;
  /// Row role of column 0: "hit", "miss", "none" (no outcome) or "unreadable".
  static constexpr int kResultRole = Qt::UserRole + 2;

  explicit ThrowTableModel(QObject* parent = nullptr);
  /// Stops the reader thread (after the file it is reading).
  ~ThrowTableModel() override;

  /// Rescans the folder: new or changed files are listed and queued for reading, vanished ones
  /// removed. Returns the number of rows added, changed or removed.
  int rescan();
  /// True while files are being read (tests wait for false).
  [[nodiscard]] bool loading() const { return !in_flight_.empty() || worker_.joinable(); }
  void setFolder(const QString& folder);
  [[nodiscard]] const QString& folder() const { return folder_; }
  [[nodiscard]] const ThrowEntry& entry(int row) const {
    return rows_[static_cast<std::size_t>(row)];
  }
  [[nodiscard]] int rowOf(const QString& file_name) const;

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation o, int role = Qt::DisplayRole) const override;

 signals:
  /// A file was read (its row changed); `idle`: nothing is being read any more.
  void entryLoaded(int row);
  void idle();

 private:
  void start_reading();
  void deliver(const ThrowEntry& e);
  void reader_done();

  QString folder_;
  std::vector<ThrowEntry> rows_;
  std::set<QString> in_flight_;  ///< paths handed to the reader thread
  std::thread worker_;           ///< at most one; joined when it reports done
  std::atomic<bool> stop_{false};
};

/// Filter: free text (file, target, area, profile, error; case-insensitive), the target name
/// ("" = any) and the result ("" = all, "hit", "miss", "unreadable").
class ThrowFilterProxy : public QSortFilterProxyModel {
  Q_OBJECT

 public:
  using QSortFilterProxyModel::QSortFilterProxyModel;
  void setText(const QString& text);
  void setTarget(const QString& target);
  void setResult(const QString& result);

 protected:
  bool filterAcceptsRow(int row, const QModelIndex& parent) const override;
  bool lessThan(const QModelIndex& a, const QModelIndex& b) const override;

 private:
  QString text_, target_, result_;
};

class ThrowBrowser : public QWidget {
  Q_OBJECT

 public:
  explicit ThrowBrowser(QWidget* parent = nullptr);

  /// Lists `folder` (created entries appear as they land).
  void setFolder(const QString& folder);
  [[nodiscard]] QString folder() const { return model_->folder(); }
  [[nodiscard]] ThrowTableModel* model() const { return model_; }
  [[nodiscard]] ThrowFilterProxy* proxy() const { return proxy_; }
  [[nodiscard]] QTableView* view() const { return view_; }
  [[nodiscard]] QLineEdit* filterEdit() const { return text_; }
  [[nodiscard]] QComboBox* targetBox() const { return target_; }
  [[nodiscard]] QComboBox* resultBox() const { return result_; }
  /// Selects the row of `file_name` (if listed and shown).
  void select(const QString& file_name);
  /// The entry of a row of the view (proxy row).
  [[nodiscard]] const ThrowEntry& shownEntry(int proxy_row) const;

 public slots:
  void rescan();

 signals:
  /// A readable throw was activated (double click / Enter).
  void throwActivated(const QString& path);

 private:
  void update_targets();

  ThrowTableModel* model_ = nullptr;
  ThrowFilterProxy* proxy_ = nullptr;
  QTableView* view_ = nullptr;
  QLineEdit* text_ = nullptr;
  QComboBox* target_ = nullptr;
  QComboBox* result_ = nullptr;
  QLabel* folder_label_ = nullptr;
  QLabel* count_ = nullptr;
  QFileSystemWatcher* watcher_ = nullptr;
  QTimer* debounce_ = nullptr;
  QTimer* poll_ = nullptr;
};

}  // namespace dartcatch::ui
