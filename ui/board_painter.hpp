#pragma once
// Drawing of a regulation dartboard from model::Dartboard (engine/model/dartboard.hpp): the 82
// scoring areas as painter paths in board coordinates (metres, x right, y up, origin at the bull),
// their regulation colours and the number ring. Shared by the target picker, the 2D board view and
// the texture of the 3D view, so that all three show the same board. Not real-time code.

#include <QColor>
#include <QImage>
#include <QPainterPath>
#include <QTransform>
#include <optional>

#include "model/dartboard.hpp"

namespace dartcatch::ui {

/// Outline of one scoring area in board coordinates [m] (annular sector; bulls are discs/annuli).
[[nodiscard]] QPainterPath area_path(const model::Dartboard& board, const model::TargetArea& area);

/// Regulation colour of an area: singles black/cream, doubles and triples red/green alternating
/// with segment 20 black/red, outer bull green, bull red.
[[nodiscard]] QColor area_color(const model::Dartboard& board, const model::TargetArea& area);

/// Maps board coordinates [m] to pixels: the bull at `centre`, `pixels_per_metre`, y up.
[[nodiscard]] QTransform board_to_pixels(const QPointF& centre, double pixels_per_metre);

struct BoardPaintOptions {
  std::optional<model::TargetArea> hovered;   ///< drawn lighter
  std::optional<model::TargetArea> selected;  ///< drawn with a bright outline and tint
  bool numbers = true;                        ///< the number ring
  bool transparent_outside = true;            ///< nothing drawn beyond the board face
};

/// Paints the whole board (face, 82 areas, wires, numbers) with `to_pixels` (board metres →
/// device pixels, see board_to_pixels). The painter's own transform is left unchanged.
void paint_board(QPainter& painter, const model::Dartboard& board, const QTransform& to_pixels,
                 const BoardPaintOptions& options = {});

/// The board face as a square RGBA image of `size` pixels: the face circle touches the edges
/// (texture of the 3D view; outside the face is transparent).
[[nodiscard]] QImage board_image(const model::Dartboard& board, int size);

}  // namespace dartcatch::ui
