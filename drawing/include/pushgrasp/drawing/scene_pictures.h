// Pictures of a part and a gripper: outcome strips of push-grasps (like the paper's Fig. 1), the
// frames of one push-grasp as an animation, and grasp maps. Each is written as PNG, SVG or PDF by the
// path's extension; each throws InputError for a bad extension or an unwritable file.
#pragma once

#include <string>
#include <vector>

#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/scenario.h"
#include "pushgrasp/evaluator/simulator.h"

namespace pushgrasp {

// Where a panel's frame (the gripper frame, or the part frame of a grasp map) lies on the page:
// page = (origin_x + scale·x, origin_y − scale·y), in points; PNG pixels are pixels_per_point times that.
struct PanelView {
  double origin_x = 0, origin_y = 0;
  double scale = 1;  // points per length unit
  Vec2 ToPage(const Vec2& p) const { return {origin_x + scale * p.x(), origin_y - scale * p.y()}; }
};

struct PictureLayout {
  double width = 0, height = 0;   // the page [pt]
  double pixels_per_point = 1.5;  // of PNG output
  std::vector<PanelView> panels;  // the order is each writer's
};

// One push-grasp to show: its pose error and what Simulator::Run reported for it.
struct PushGraspRun {
  std::string label;  // the column's heading, e.g. "sample 3"
  PoseError error;
  SimulationResult result;
};

struct PushGraspPicture {
  std::string title, subtitle;  // the title should name the part and the grasp
  std::string units = "mm";
  Part part;
  Gripper gripper;
  Grasp grasp;
  std::vector<PushGraspRun> runs;  // one column each, left to right, at least one
};

// One column per run (a new strip of columns every 8), one row per pose shown: the pre-grasp pose,
// after the push and after the close (contacts and friction cones drawn), the outcome under each
// column. Every panel shares one scale. A phase that did not run leaves its panel empty. In SVG and
// PDF each convex piece of the part is one filled path in the part's colour, each jaw one filled
// rectangle. Layout panels: run r's rows at 3r, 3r + 1, 3r + 2, in the gripper frame.
PictureLayout WritePushGraspPicture(const PushGraspPicture& picture, const std::string& path);

// The push-grasp of runs[0] frame by frame: the pre-grasp pose, then the states after its steps
// (recorded with SimulationResult::record_steps; at most `max_frames` of them, evenly spaced, the
// end of each phase always shown), then the outcome with its contacts. `.svg`: one animated SVG that
// loops (the frames are PNG images shown in turn); `.png`: numbered frames PATH_000.png, PATH_001.png,
// …; `.pdf`: one page per frame. Returns the files written.
std::vector<std::string> WritePushGraspAnimation(const PushGraspPicture& picture, const std::string& path,
                                                 int max_frames = 60);

// A grasp drawn on a grasp map.
struct MappedGrasp {
  std::string id;
  Grasp grasp;
  double value = 0;  // colours the line on the viridis scale, in [0, 1] (e.g. the posterior mean)
};

struct GraspMap {
  std::string title, subtitle;
  std::string units = "mm";
  std::string value_label = "posterior mean";  // the colour scale's label
  Part part;
  std::vector<MappedGrasp> grasps;
  int best = -1;               // index into grasps of the one highlighted, -1 for none
  bool label_grasps = false;   // write each grasp's id at the end of its line
};

// The part in its own frame, with axes in its unit, and every grasp as a line along its closing axis
// through its center, across the part's extent (within the opening), coloured by value; higher values
// on top, the best drawn last, thicker and outlined. Layout: one panel, in the part frame.
PictureLayout WriteGraspMap(const GraspMap& map, const std::string& path);

// The part alone in its own frame (what `pushgrasp part` read): the outline filled with its holes cut
// out, every vertex dotted so that the flattening of curves shows, the centroid marked, axes in `units`.
void WritePartPicture(const Part& part, const std::string& units, const std::string& title,
                      const std::string& subtitle, const std::string& path);

}  // namespace pushgrasp
