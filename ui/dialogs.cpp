#include "ui/dialogs.hpp"

#include <QEventLoop>

namespace dartcatch::ui {

int exec_without_blocking(QDialog& dialog) {
  dialog.setWindowModality(Qt::NonModal);
  QEventLoop loop;
  QObject::connect(&dialog, &QDialog::finished, &loop, &QEventLoop::quit);
  dialog.show();
  dialog.raise();
  dialog.activateWindow();
  loop.exec();
  return dialog.result();
}

namespace {

QString run_file_dialog(QWidget* parent, const QString& title, const QString& dir,
                        const QString& filter, QFileDialog::AcceptMode mode,
                        QFileDialog::FileMode file_mode) {
  QFileDialog d(parent, title, dir, filter);
  d.setAcceptMode(mode);
  d.setFileMode(file_mode);
  if (file_mode == QFileDialog::Directory) d.setOption(QFileDialog::ShowDirsOnly);
  // Qt's own dialog: a native one would be modal to the whole application.
  d.setOption(QFileDialog::DontUseNativeDialog);
  if (exec_without_blocking(d) != QDialog::Accepted || d.selectedFiles().isEmpty()) return {};
  return d.selectedFiles().front();
}

}  // namespace

QString open_file_name(QWidget* parent, const QString& title, const QString& dir,
                       const QString& filter) {
  return run_file_dialog(parent, title, dir, filter, QFileDialog::AcceptOpen,
                         QFileDialog::ExistingFile);
}

QString save_file_name(QWidget* parent, const QString& title, const QString& path,
                       const QString& filter) {
  return run_file_dialog(parent, title, path, filter, QFileDialog::AcceptSave,
                         QFileDialog::AnyFile);
}

QString existing_directory(QWidget* parent, const QString& title, const QString& dir) {
  return run_file_dialog(parent, title, dir, {}, QFileDialog::AcceptOpen, QFileDialog::Directory);
}

}  // namespace dartcatch::ui
