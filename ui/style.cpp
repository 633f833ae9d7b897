#include "ui/style.hpp"

#include <QApplication>
#include <QFont>
#include <QPalette>
#include <QStyleFactory>
#include <QValueAxis>
#include <algorithm>

namespace dartcatch::ui::style {

QColor tension_color(double tau, double tau_min, double tau_max) {
  const double span = std::max(1e-9, tau_max - tau_min);
  const double t = std::clamp((tau - tau_min) / span, 0.0, 1.0);
  // Three stops: blue (τ_min), violet (mid), red (τ_max).
  const QColor a(0x3b, 0x82, 0xf6), m(0xa8, 0x55, 0xf7), b(0xef, 0x44, 0x44);
  const QColor& lo = t < 0.5 ? a : m;
  const QColor& hi = t < 0.5 ? m : b;
  const double u = t < 0.5 ? 2 * t : 2 * t - 1;
  auto mix = [u](int x, int y) { return static_cast<int>(x + (y - x) * u + 0.5); };
  return {mix(lo.red(), hi.red()), mix(lo.green(), hi.green()), mix(lo.blue(), hi.blue())};
}

void apply(QApplication& app) {
  app.setStyle(QStyleFactory::create("Fusion"));
  QPalette p;
  p.setColor(QPalette::Window, kPanel);
  p.setColor(QPalette::WindowText, kText);
  p.setColor(QPalette::Base, kBackground);
  p.setColor(QPalette::AlternateBase, QColor(0x2b, 0x31, 0x39));
  p.setColor(QPalette::ToolTipBase, QColor(0x31, 0x37, 0x40));
  p.setColor(QPalette::ToolTipText, kText);
  p.setColor(QPalette::PlaceholderText, kTextDim);
  p.setColor(QPalette::Text, kText);
  p.setColor(QPalette::Button, QColor(0x30, 0x36, 0x3f));
  p.setColor(QPalette::ButtonText, kText);
  p.setColor(QPalette::BrightText, Qt::white);
  p.setColor(QPalette::Highlight, QColor(0x0e, 0x74, 0x90));
  p.setColor(QPalette::HighlightedText, Qt::white);
  p.setColor(QPalette::Link, kAccent);
  p.setColor(QPalette::Disabled, QPalette::Text, QColor(0x6b, 0x72, 0x7b));
  p.setColor(QPalette::Disabled, QPalette::ButtonText, QColor(0x6b, 0x72, 0x7b));
  p.setColor(QPalette::Disabled, QPalette::WindowText, QColor(0x6b, 0x72, 0x7b));
  app.setPalette(p);
  QFont f("DejaVu Sans");
  f.setPointSizeF(9.5);
  app.setFont(f);
  app.setStyleSheet(
      "QGroupBox { border: 1px solid #3a414b; border-radius: 4px; margin-top: 14px; "
      "padding: 8px 6px 6px 6px; font-weight: bold; }"
      "QGroupBox::title { subcontrol-origin: margin; left: 8px; padding: 0 4px; color: #9aa3ad; }"
      "QToolTip { border: 1px solid #3a414b; padding: 4px; }"
      "QDockWidget::title { background: #2b3139; padding: 4px 8px; }"
      "QStatusBar { border-top: 1px solid #3a414b; }"
      "QStatusBar QLabel { padding: 0 8px; }"
      "QLineEdit[invalid=\"true\"] { border: 1px solid #ef4444; background: #3a2326; }");
}

QString fixed(double v, int decimals, int width) {
  QString text = QString::number(v, 'f', decimals);
  if (text.startsWith('-') && text.mid(1).toDouble() == 0.0) text.remove(0, 1);
  return text.rightJustified(width, ' ');
}

void value_axis(QValueAxis* a, const QString& title) {
  a->setTitleText(title);
  QFont f = a->titleFont();
  f.setPointSizeF(8.5);
  f.setBold(false);
  a->setTitleFont(f);
  a->setGridLineColor(kGrid);
  a->setLabelsColor(kTextDim);
  a->setTitleBrush(kTextDim);
  a->setLabelFormat("%.4g");
}

}  // namespace dartcatch::ui::style
