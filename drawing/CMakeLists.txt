# Pictures: one cairo code path (src/canvas.cc) for PNG, SVG and PDF, and everything drawn with it —
# the sweep's heatmap, line charts, push-grasp outcome strips and animations, grasp maps, the plan
# report. The only user of cairo.
pushgrasp_add_module(drawing
  src/canvas.cc
  src/heatmap.cc
  src/line_chart.cc
  src/scene_pictures.cc
  src/plan_report.cc
  src/tradeoff_report.cc
)
target_link_libraries(pushgrasp_drawing PUBLIC pushgrasp::evaluator PRIVATE PkgConfig::CAIRO)
