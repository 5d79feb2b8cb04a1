// A picture ready to draw: its page size, its layout and the function that draws it, so that one
// drawing serves a file (any format) and a PNG embedded in the plan report.
#pragma once

#include "canvas.h"
#include "pushgrasp/drawing/scene_pictures.h"

namespace pushgrasp {

struct Figure {
  PictureLayout layout;  // layout.width × layout.height is the page
  DrawPage draw;         // refers to the input it was made from: use it while that lives
};

Figure PushGraspFigure(const PushGraspPicture& picture);
Figure GraspMapFigure(const GraspMap& map);

}  // namespace pushgrasp
