#include "ui/replay_browser.hpp"

#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QFileSystemWatcher>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QSet>
#include <QTableView>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>
#include <map>

#include "ui/style.hpp"

namespace dartcatch::ui {
namespace {

// Key timing [s] → "123" [ms], "—" if absent.
QString ms(double seconds) {
  return std::isfinite(seconds) ? QString::number(seconds * 1e3, 'f', 0) : QStringLiteral("—");
}

QVariant sortable(double v) { return std::isfinite(v) ? QVariant(v) : QVariant(); }

// Entries already read in this process (reopening the window, several windows), by path; valid
// while size and modification time match. UI thread only.
std::map<QString, ThrowEntry>& cache() {
  static std::map<QString, ThrowEntry> c;
  return c;
}

// The cached entry of a file, or a "reading…" placeholder.
ThrowEntry listed_entry(const QFileInfo& fi) {
  const auto it = cache().find(fi.absoluteFilePath());
  if (it != cache().end() && it->second.size == fi.size() &&
      it->second.modified == fi.lastModified()) {
    return it->second;
  }
  ThrowEntry e;
  e.path = fi.absoluteFilePath().toStdString();
  e.file = fi.fileName();
  e.size = fi.size();
  e.modified = fi.lastModified();
  e.loading = true;
  return e;
}

QString result_of(const ThrowEntry& e) {
  if (e.loading) return QStringLiteral("loading");
  if (!e.readable) return QStringLiteral("unreadable");
  if (!e.has_outcome || !e.thrown) return QStringLiteral("none");
  return e.hit ? QStringLiteral("hit") : QStringLiteral("miss");
}

}  // namespace

ThrowTableModel::ThrowTableModel(QObject* parent) : QAbstractTableModel(parent) {}

ThrowTableModel::~ThrowTableModel() {
  stop_ = true;
  if (worker_.joinable()) worker_.join();
}

void ThrowTableModel::setFolder(const QString& folder) {
  stop_ = true;  // the reader gives up the old folder after its current file
  beginResetModel();
  folder_ = folder;
  rows_.clear();
  endResetModel();
  rescan();
}

int ThrowTableModel::rowOf(const QString& file_name) const {
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    if (rows_[i].file == file_name) return static_cast<int>(i);
  }
  return -1;
}

int ThrowTableModel::rescan() {
  if (folder_.isEmpty()) return 0;
  const QDir dir(folder_);
  const QFileInfoList files = dir.entryInfoList(
      {QStringLiteral("throw_*.h5"), QStringLiteral("throw_*.broken")}, QDir::Files, QDir::Name);
  QSet<QString> present;
  int listed = 0;
  for (const QFileInfo& fi : files) {
    present.insert(fi.fileName());
    const int row = rowOf(fi.fileName());
    if (row >= 0) {
      const ThrowEntry& old = rows_[static_cast<std::size_t>(row)];
      if (old.size == fi.size() && old.modified == fi.lastModified()) continue;
      rows_[static_cast<std::size_t>(row)] = listed_entry(fi);
      emit dataChanged(index(row, 0), index(row, kColumnCount - 1));
    } else {
      ThrowEntry e = listed_entry(fi);
      const int at = static_cast<int>(rows_.size());
      beginInsertRows({}, at, at);
      rows_.push_back(std::move(e));
      endInsertRows();
    }
    ++listed;
  }
  for (int row = static_cast<int>(rows_.size()) - 1; row >= 0; --row) {
    if (present.contains(rows_[static_cast<std::size_t>(row)].file)) continue;
    beginRemoveRows({}, row, row);
    rows_.erase(rows_.begin() + row);
    endRemoveRows();
    ++listed;
  }
  start_reading();
  return listed;
}

void ThrowTableModel::start_reading() {
  if (worker_.joinable()) return;  // reader_done() starts the next batch
  std::vector<std::filesystem::path> todo;
  for (const ThrowEntry& e : rows_) {
    if (e.loading) {
      todo.push_back(e.path);
      in_flight_.insert(QString::fromStdString(e.path.string()));
    }
  }
  if (todo.empty()) return;
  stop_ = false;
  // HDF5 is built thread-safe on Debian (H5_HAVE_THREADSAFE): reading here while the recorder
  // writes on its own thread is allowed. Results come back as queued calls on this object
  // (dropped by Qt if it is gone by then; the destructor joins).
  worker_ = std::thread([this, todo = std::move(todo)] {
    for (const std::filesystem::path& p : todo) {
      if (stop_) break;
      ThrowEntry e = read_throw_entry(p);
      QMetaObject::invokeMethod(
          this, [this, e = std::move(e)] { deliver(e); }, Qt::QueuedConnection);
    }
    QMetaObject::invokeMethod(
        this, [this] { reader_done(); }, Qt::QueuedConnection);
  });
}

void ThrowTableModel::deliver(const ThrowEntry& e) {
  const QString key = QString::fromStdString(e.path.string());
  in_flight_.erase(key);
  cache()[key] = e;
  int row = -1;
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    if (rows_[i].path == e.path) row = static_cast<int>(i);
  }
  if (row < 0) return;  // removed meanwhile, or another folder by now
  ThrowEntry& r = rows_[static_cast<std::size_t>(row)];
  if (r.size != e.size || r.modified != e.modified) return;  // changed meanwhile: read again
  r = e;
  emit dataChanged(index(row, 0), index(row, kColumnCount - 1));
  emit entryLoaded(row);
}

void ThrowTableModel::reader_done() {
  if (worker_.joinable()) worker_.join();
  in_flight_.clear();
  start_reading();  // files listed (or changed) while the thread ran
  if (!loading()) emit idle();
}

int ThrowTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(rows_.size());
}
int ThrowTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumnCount;
}

QVariant ThrowTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= static_cast<int>(rows_.size())) return {};
  const ThrowEntry& e = rows_[static_cast<std::size_t>(index.row())];
  const int col = index.column();
  if (role == kResultRole) return result_of(e);
  if (e.loading) {
    if (role == Qt::DisplayRole) {
      return col == kFile ? e.file : col == kResult ? tr("reading…") : QString();
    }
    return role == Qt::ForegroundRole ? QVariant(style::kTextDim) : QVariant();
  }
  if (role == Qt::ToolTipRole) {
    if (!e.readable) return tr("%1 cannot be read:\n%2").arg(e.file, e.error);
    return tr("%1, %2 — %3 control cycles, %4 camera frames; timings after the %5")
        .arg(e.file, e.wall_time.toString(QStringLiteral("yyyy-MM-dd HH:mm:ss.zzz")))
        .arg(e.cycles)
        .arg(e.frames)
        .arg(e.from_release ? tr("release") : tr("throw start"));
  }
  if (role == Qt::ForegroundRole) {
    if (!e.readable) return style::kFault;
    if (col == kResult || col == kArea) {
      return !e.has_outcome || !e.thrown ? style::kTextDim : e.hit ? style::kOk : style::kFault;
    }
    return {};
  }
  if (role == Qt::TextAlignmentRole) {
    const bool numeric = col == kIndex || col == kMiss || (col >= kDetection && col <= kImpact);
    return QVariant::fromValue(Qt::Alignment(numeric ? Qt::AlignRight | Qt::AlignVCenter
                                                     : Qt::AlignLeft | Qt::AlignVCenter));
  }
  if (role == kSortRole) {
    switch (col) {
      case kIndex:
        return e.readable ? QVariant(e.index) : QVariant();
      case kTime:
        return e.readable ? QVariant(e.wall_time) : QVariant();
      case kMiss:
        return sortable(e.miss_distance);
      case kDetection:
        return sortable(e.detection);
      case kFirstPrediction:
        return sortable(e.first_prediction);
      case kSettled:
        return sortable(e.settled);
      case kImpact:
        return sortable(e.impact);
      default:
        break;
    }
    role = Qt::DisplayRole;
  }
  if (role != Qt::DisplayRole) return {};
  if (!e.readable) {
    if (col == kResult) return tr("✘ unreadable");
    if (col == kFile) return tr("%1 — %2").arg(e.file, e.error.section(": ", 1));
    return col == kIndex ? QString() : QStringLiteral("—");
  }
  switch (col) {
    case kIndex:
      return e.index;
    case kTime:
      return e.wall_time.toString(QStringLiteral("HH:mm:ss"));
    case kTarget:
      return e.target;
    case kArea:
      return e.has_outcome && e.thrown ? e.area : QStringLiteral("—");
    case kResult:
      if (!e.has_outcome) return tr("no outcome");
      if (!e.thrown) return tr("no throw");
      return e.hit ? tr("✔ hit") : tr("✘ miss");
    case kMiss:
      return std::isfinite(e.miss_distance) ? QString::number(e.miss_distance * 1e3, 'f', 1)
                                            : QStringLiteral("—");
    case kDetection:
      return ms(e.detection);
    case kFirstPrediction:
      return ms(e.first_prediction);
    case kSettled:
      return ms(e.settled);
    case kImpact:
      return ms(e.impact);
    case kProfile:
      return e.profile.isEmpty() ? QStringLiteral("—") : e.profile;
    case kFile:
      return e.file;
    default:
      return {};
  }
}

QVariant ThrowTableModel::headerData(int section, Qt::Orientation o, int role) const {
  if (o != Qt::Horizontal) return {};
  static const char* const kNames[kColumnCount] = {
      "#",          "time",         "target",          "area",          "result",
      "miss\n[mm]", "detect\n[ms]", "1st pred.\n[ms]", "settled\n[ms]", "impact\n[ms]",
      "profile",    "file"};
  static const char* const kTips[kColumnCount] = {
      "throw counter of the session",
      "wall-clock time of the throw start",
      "the chosen area",
      "the area hit (MISS: off the scoring areas, OFF: off the board)",
      "hit = area hit is the target",
      "impact point to the target point [mm]",
      "throw detected (hand-held → airborne), after the release",
      "first impact prediction passing the Sect. 7.4 gates, after the release",
      "board at rest at its final set-point, after the release",
      "the dart hit the board, after the release",
      "simulated thrower profile",
      "log file"};
  if (section < 0 || section >= kColumnCount) return {};
  if (role == Qt::DisplayRole) return tr(kNames[section]);
  if (role == Qt::ToolTipRole) return tr(kTips[section]);
  return {};
}

void ThrowFilterProxy::setText(const QString& text) {
  text_ = text.trimmed();
  invalidateRowsFilter();
}
void ThrowFilterProxy::setTarget(const QString& target) {
  target_ = target;
  invalidateRowsFilter();
}
void ThrowFilterProxy::setResult(const QString& result) {
  result_ = result;
  invalidateRowsFilter();
}

bool ThrowFilterProxy::filterAcceptsRow(int row, const QModelIndex& parent) const {
  const auto* m = static_cast<const ThrowTableModel*>(sourceModel());
  (void)parent;
  const ThrowEntry& e = m->entry(row);
  if (!target_.isEmpty() && e.target != target_) return false;
  if (!result_.isEmpty() &&
      m->data(m->index(row, 0), ThrowTableModel::kResultRole).toString() != result_) {
    return false;
  }
  if (text_.isEmpty()) return true;
  for (const QString& field :
       {e.file, e.target, e.area, e.profile, e.error, QString::number(e.index)}) {
    if (field.contains(text_, Qt::CaseInsensitive)) return true;
  }
  return false;
}

bool ThrowFilterProxy::lessThan(const QModelIndex& a, const QModelIndex& b) const {
  const QVariant va = a.data(ThrowTableModel::kSortRole), vb = b.data(ThrowTableModel::kSortRole);
  // Unknown values (no impact, unreadable) after every known one, whatever the order.
  const bool ka = va.isValid() && !va.toString().isEmpty(),
             kb = vb.isValid() && !vb.toString().isEmpty();
  if (ka != kb) return (sortOrder() == Qt::AscendingOrder) ? ka : kb;
  if (!ka) return a.row() < b.row();
  return QVariant::compare(va, vb) == QPartialOrdering::Less;
}

ThrowBrowser::ThrowBrowser(QWidget* parent) : QWidget(parent) {
  auto* v = new QVBoxLayout(this);
  v->setContentsMargins(6, 6, 6, 6);
  v->setSpacing(4);
  folder_label_ = new QLabel(this);
  folder_label_->setObjectName("replay_folder");
  folder_label_->setStyleSheet(QString("color: %1").arg(style::css(style::kTextDim)));
  folder_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  folder_label_->setWordWrap(true);
  v->addWidget(folder_label_);

  auto* bar = new QHBoxLayout;
  text_ = new QLineEdit(this);
  text_->setPlaceholderText(tr("filter: file, target, area, profile…"));
  text_->setClearButtonEnabled(true);
  target_ = new QComboBox(this);
  target_->setToolTip(tr("only throws at this target"));
  target_->addItem(tr("any target"), QString());
  result_ = new QComboBox(this);
  result_->setToolTip(tr("only hits / misses / unreadable files"));
  result_->addItem(tr("all"), QString());
  result_->addItem(tr("hits"), QStringLiteral("hit"));
  result_->addItem(tr("misses"), QStringLiteral("miss"));
  result_->addItem(tr("unreadable"), QStringLiteral("unreadable"));
  bar->addWidget(text_, 1);
  bar->addWidget(target_);
  bar->addWidget(result_);
  v->addLayout(bar);

  model_ = new ThrowTableModel(this);
  proxy_ = new ThrowFilterProxy(this);
  proxy_->setSourceModel(model_);
  proxy_->setSortRole(ThrowTableModel::kSortRole);
  view_ = new QTableView(this);
  view_->setObjectName("throw_table");
  view_->setModel(proxy_);
  view_->setSortingEnabled(true);
  view_->sortByColumn(ThrowTableModel::kIndex, Qt::DescendingOrder);
  view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  view_->setSelectionMode(QAbstractItemView::SingleSelection);
  view_->setAlternatingRowColors(true);
  view_->setWordWrap(false);
  view_->verticalHeader()->hide();
  view_->verticalHeader()->setDefaultSectionSize(22);
  QHeaderView* header = view_->horizontalHeader();
  header->setStretchLastSection(true);
  header->setMinimumSectionSize(30);
  header->setSectionResizeMode(QHeaderView::Interactive);
  // Widths that show every column but the file name in a 640 px dock (drag to change).
  const int widths[ThrowTableModel::kColumnCount] = {34, 66, 52, 52, 98, 54,
                                                     54, 66, 58, 58, 70, 200};
  for (int c = 0; c < ThrowTableModel::kColumnCount; ++c) header->resizeSection(c, widths[c]);
  v->addWidget(view_, 1);
  count_ = new QLabel(this);
  count_->setStyleSheet(QString("color: %1").arg(style::css(style::kTextDim)));
  v->addWidget(count_);

  auto update_count = [this] {
    int hits = 0, bad = 0;
    for (int r = 0; r < model_->rowCount(); ++r) {
      hits += model_->entry(r).readable && model_->entry(r).hit;
      bad += !model_->entry(r).readable;
    }
    count_->setText(tr("%1 of %2 throws shown · %3 hits%4")
                        .arg(proxy_->rowCount())
                        .arg(model_->rowCount())
                        .arg(hits)
                        .arg(bad ? tr(" · %1 unreadable").arg(bad) : QString()));
  };
  connect(proxy_, &QAbstractItemModel::rowsInserted, this, update_count);
  connect(proxy_, &QAbstractItemModel::rowsRemoved, this, update_count);
  connect(proxy_, &QAbstractItemModel::modelReset, this, update_count);
  connect(proxy_, &QAbstractItemModel::layoutChanged, this, update_count);
  connect(model_, &QAbstractItemModel::dataChanged, this, update_count);
  connect(model_, &ThrowTableModel::idle, this, &ThrowBrowser::update_targets);

  connect(text_, &QLineEdit::textChanged, proxy_, &ThrowFilterProxy::setText);
  connect(target_, &QComboBox::currentIndexChanged, this,
          [this] { proxy_->setTarget(target_->currentData().toString()); });
  connect(result_, &QComboBox::currentIndexChanged, this,
          [this] { proxy_->setResult(result_->currentData().toString()); });
  auto activate = [this](const QModelIndex& i) {
    if (!i.isValid()) return;
    const ThrowEntry& e = shownEntry(i.row());
    if (e.readable) emit throwActivated(QString::fromStdString(e.path.string()));
  };
  connect(view_, &QTableView::activated, this, activate);

  watcher_ = new QFileSystemWatcher(this);
  debounce_ = new QTimer(this);
  debounce_->setSingleShot(true);
  debounce_->setInterval(300);  // the recorder renames .part → .h5, then appends session.csv
  connect(debounce_, &QTimer::timeout, this, &ThrowBrowser::rescan);
  connect(watcher_, &QFileSystemWatcher::directoryChanged, debounce_, qOverload<>(&QTimer::start));
  poll_ = new QTimer(this);  // watchers miss changes on some file systems (NFS): poll as well
  poll_->setInterval(2000);
  connect(poll_, &QTimer::timeout, this, &ThrowBrowser::rescan);
  update_count();
}

const ThrowEntry& ThrowBrowser::shownEntry(int proxy_row) const {
  return model_->entry(proxy_->mapToSource(proxy_->index(proxy_row, 0)).row());
}

void ThrowBrowser::select(const QString& file_name) {
  const int row = model_->rowOf(file_name);
  if (row < 0) return;
  const QModelIndex i = proxy_->mapFromSource(model_->index(row, 0));
  if (i.isValid()) view_->selectRow(i.row());
}

void ThrowBrowser::setFolder(const QString& folder) {
  if (!watcher_->directories().isEmpty()) watcher_->removePaths(watcher_->directories());
  model_->setFolder(folder);
  if (!folder.isEmpty() && QFileInfo(folder).isDir()) watcher_->addPath(folder);
  if (folder.isEmpty()) {
    folder_label_->setText(tr("no log folder — File ▸ Open log folder…"));
    poll_->stop();
  } else {
    folder_label_->setText(tr("log folder: %1").arg(QDir::toNativeSeparators(folder)));
    poll_->start();
  }
  update_targets();
}

void ThrowBrowser::rescan() {
  if (model_->folder().isEmpty()) return;
  if (watcher_->directories().isEmpty() && QFileInfo(model_->folder()).isDir()) {
    watcher_->addPath(model_->folder());  // the recorder creates the folder at its first throw
  }
  if (model_->rescan() > 0) update_targets();  // cached rows (no reader pass, so no idle())
}

void ThrowBrowser::update_targets() {
  std::map<QString, int> seen;
  for (int r = 0; r < model_->rowCount(); ++r) {
    if (model_->entry(r).readable) ++seen[model_->entry(r).target];
  }
  const QString current = target_->currentData().toString();
  const QSignalBlocker block(target_);
  target_->clear();
  target_->addItem(tr("any target"), QString());
  for (const auto& [name, n] : seen) target_->addItem(QString("%1 (%2)").arg(name).arg(n), name);
  const int i = target_->findData(current);
  target_->setCurrentIndex(i >= 0 ? i : 0);
  if (i < 0 && !current.isEmpty()) proxy_->setTarget(QString());
}

}  // namespace dartcatch::ui
