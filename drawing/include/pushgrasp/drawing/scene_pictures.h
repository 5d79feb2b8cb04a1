// Pictures of a part and a gripper: outcome strips of push-grasps (like the paper's Fig. 1), the
// frames of one push-grasp as an animation, and grasp maps. Each is written as PNG, SVG or PDF by the
// path's extension; each throws InputError for a bad extension or an unwritable file.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/push_grasp_runs.h"  // PushGraspRun: what is drawn, simulated elsewhere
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

struct PushGraspPicture {
  std::string title, subtitle;  // the title should name the part and the grasp
  std::string units = "mm";
  Part part;
  Gripper gripper;
  Grasp grasp;
  std::vector<PushGraspRun> runs;  // one column each, left to right, at least one
};

// The picture `pushgrasp render` (and Python's render) draws of `runs`, the push-grasps of `grasp`
// that SimulatePushGraspRuns(…, uncertainty, request) returned: titled by the part, subtitled by the
// grasp and, for sampled poses, by the seed and the stds they were drawn with.
PushGraspPicture RenderPicture(const std::string& units, const Part& part, const Gripper& gripper, const Grasp& grasp,
                               const Uncertainty& uncertainty, const PushGraspRunsRequest& request,
                               std::vector<PushGraspRun> runs);

// One column per run (a new strip of columns every 8), one row per pose shown: the pre-grasp pose,
// after the push and after the close (contacts and friction cones drawn), the outcome under each
// column. Every panel shares one scale. A phase that did not run leaves its panel empty. In SVG and
// PDF each convex piece of the part is one filled path in the part's colour, each jaw one filled
// path (JawOutline: a box with rounded tips). Layout panels: run r's rows at 3r, 3r + 1, 3r + 2, in the gripper frame.
PictureLayout WritePushGraspPicture(const PushGraspPicture& picture, const std::string& path);

// The push-grasp of runs[0] frame by frame: the pre-grasp pose, then the states after its steps
// (recorded with Simulator::Run's record_steps; at most `max_frames` of them, evenly spaced, the
// end of each phase always shown), then the outcome with its contacts. `.svg`: one animated SVG that
// loops (the frames are PNG images shown in turn); `.png`: numbered frames PATH_000.png, PATH_001.png,
// …; `.pdf`: one page per frame. Returns the files written. `stage`, if given, maps each file's name
// to the path actually written (e.g. a temporary that an output set renames later, apps/output_files.h).
std::vector<std::string> WritePushGraspAnimation(const PushGraspPicture& picture, const std::string& path,
                                                 int max_frames = 60,
                                                 const std::function<std::string(const std::string&)>& stage = {});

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
  std::string best_value_text;  // the best's value as the caption writes it; empty: to 3 decimals
  bool label_grasps = false;   // write each grasp's id near the end of its line, labels apart
  // Draw the best grasp's gripper in the part frame: both jaws (rounded tips) at the pre-grasp pose
  // and an arrow for the push direction (jaw 1 advances along the closing axis).
  Gripper gripper;
  bool draw_best_gripper = false;
};

// The part in its own frame, with axes in its unit, and every grasp as a line along its closing axis
// through its center, across the part's extent (within the opening), coloured by value; higher values
// on top, the best drawn last, thicker and outlined. Lines that nearly coincide (twins: a grasp and
// its 180° turn, or near-identical grasps) are drawn side by side (SeparateTwins); with label_grasps
// every line has an arrowhead at its push direction's end. Layout: one panel, in the part frame.
PictureLayout WriteGraspMap(const GraspMap& map, const std::string& path);

// A jaw's outline in the gripper frame, counter-clockwise: the box from its back to its face at
// x = face_x (side +1: jaw 1, the face on its +x side; side −1: jaw 2), y within ±jaw_length/2, its two
// face-side corners rounded by gripper.tip_radius as the simulator models them (at most the jaw's
// thickness and half its length).
std::vector<Vec2> JawOutline(double face_x, int side, const Gripper& gripper);

// A label's box on the page [pt], y down.
struct LabelBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool Overlaps(const LabelBox& other) const {
    return x0 < other.x1 && other.x0 < x1 && y0 < other.y1 && other.y0 < y1;
  }
};
// Where labels go so that none collides with another: label k (size w × h [pt]) is tried at
// positions around anchors[k], on rings of growing distance, and takes the first whose box overlaps
// no label placed before it (labels are placed in the order given, the most important first) and
// no box of `keep_out`. Rings grow by the label's height; after 100 rings (never seen with a map's
// few labels) the label takes its first position.
std::vector<LabelBox> PlaceLabels(const std::vector<Vec2>& anchors, const std::vector<Vec2>& sizes,
                                  const std::vector<LabelBox>& keep_out = {});

// Page offsets [pt] that draw nearly coinciding lines apart: lines whose two ends each lie within
// `gap` of the other line's ends (either way round, so twins count) form a group, and a group of k
// is spread across its first line's direction, `gap` apart and centred where it was; a line alone
// gets (0, 0).
std::vector<Vec2> SeparateTwins(const std::vector<std::pair<Vec2, Vec2>>& lines, double gap);

// The part alone in its own frame (what `pushgrasp part` read): the outline filled with its holes cut
// out, every vertex dotted so that the flattening of curves shows, the centroid marked, axes in `units`.
void WritePartPicture(const Part& part, const std::string& units, const std::string& title,
                      const std::string& subtitle, const std::string& path);

}  // namespace pushgrasp
