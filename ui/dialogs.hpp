#pragma once
// Dialogs that never block the emergency stop (issue 14 item 1). A modal dialog (QDialog::exec,
// the static QFileDialog functions, QMessageBox::open) blocks input to the main window — its
// E-stop button — and shadows its application-wide Esc shortcut. These run the dialog
// non-modal in a local event loop instead: the caller still gets the answer when it returns,
// and the main window's E-stop button and Esc keep working meanwhile (MainWindow also catches
// Esc typed into any dialog).

#include <QDialog>
#include <QFileDialog>
#include <QString>

namespace dartcatch::ui {

/// Shows `dialog` non-modal and returns its result (QDialog::Accepted / Rejected) once it is
/// finished, running the event loop meanwhile.
int exec_without_blocking(QDialog& dialog);

/// QFileDialog::getOpenFileName / getSaveFileName / getExistingDirectory, non-blocking as above.
/// An empty string if cancelled.
QString open_file_name(QWidget* parent, const QString& title, const QString& dir,
                       const QString& filter);
QString save_file_name(QWidget* parent, const QString& title, const QString& path,
                       const QString& filter);
QString existing_directory(QWidget* parent, const QString& title, const QString& dir);

}  // namespace dartcatch::ui
