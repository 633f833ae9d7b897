#pragma once
// The application's look: a dark Fusion palette, one font, and the colours every view uses for
// the same thing (tension scale, set-point, estimate, prediction, target), so that a colour means
// the same in the 3D view, the 2D view and the plots.

#include <QColor>
#include <QString>
#include <QWidget>
#include <array>

class QApplication;

class QValueAxis;

namespace dartcatch::ui::style {

inline const QColor kBackground{0x1d, 0x21, 0x27};
inline const QColor kPanel{0x25, 0x2a, 0x31};
inline const QColor kGrid{0x3a, 0x41, 0x4b};
inline const QColor kText{0xe6, 0xe8, 0xeb};
inline const QColor kTextDim{0x9a, 0xa3, 0xad};
inline const QColor kAccent{0x22, 0xd3, 0xee};    ///< chosen target (cyan)
inline const QColor kSetpoint{0x4a, 0xde, 0x80};  ///< shaped set-point (green)
inline const QColor kEstimate{0x60, 0xa5, 0xfa};  ///< estimated pose x̂ (blue)
inline const QColor kTruth{0xf4, 0xf4, 0xf5};     ///< simulated true pose (white)
inline const QColor kPath{0xfb, 0x92, 0x3c};      ///< predicted flight path (orange)
inline const QColor kImpact{0xe8, 0x79, 0xf9};    ///< predicted impact (magenta)
inline const QColor kDart{0xfb, 0xbf, 0x24};      ///< dart markers (amber)
inline const QColor kRerun{0x2d, 0xd4, 0xbf};     ///< replay: re-run overlays (teal)
inline const QColor kRawMarker{0x9c, 0xa3, 0xaf};
inline const QColor kFrame{0x8a, 0x92, 0x9c};
inline const QColor kOk{0x22, 0xc5, 0x5e};
inline const QColor kWarn{0xf5, 0x9e, 0x0b};
inline const QColor kFault{0xef, 0x44, 0x44};

/// Cable tension colour: blue at τ_min, through violet, red at τ_max (clamped). [N]
[[nodiscard]] QColor tension_color(double tau, double tau_min, double tau_max);

/// Fusion style, dark palette, 10 pt UI font, tool-tip and group-box styling.
void apply(QApplication& app);

/// `v` with `decimals` decimals, right-aligned in `width` characters; a value that rounds to zero
/// prints as "0.0", never "-0.0" (read-outs of a board at rest).
[[nodiscard]] QString fixed(double v, int decimals, int width = 0);

/// A Qt Charts value axis in the application's look (title 8.5 pt, grid and label colours,
/// "%.4g" labels), for the live and the replay plots.
void value_axis(QValueAxis* axis, const QString& title);

/// A colour as "#rrggbb" for style sheets.
/// Cable i's colour in the plots (the sixth light grey: teal was τ2's twin).
inline const std::array<QColor, 6> kCable{QColor(0x60, 0xa5, 0xfa), QColor(0x34, 0xd3, 0x99),
                                          QColor(0xfb, 0xbf, 0x24), QColor(0xf8, 0x71, 0x71),
                                          QColor(0xc0, 0x84, 0xfc), QColor(0xe5, 0xe7, 0xeb)};
[[nodiscard]] inline QString css(const QColor& c) { return c.name(QColor::HexRgb); }
/// Sets a style sheet only when it changes: one set again, even the same, re-polishes the widget
/// and lays it out again (the windows present at 60 Hz).
inline void set_style_sheet(QWidget* w, const QString& sheet) {
  if (w->styleSheet() != sheet) w->setStyleSheet(sheet);
}

}  // namespace dartcatch::ui::style
