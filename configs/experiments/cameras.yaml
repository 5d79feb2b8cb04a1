# Two cameras for `pushgrasp tradeoff --sensors` (docs/tradeoff.md): B has twice A's error and is
# faster. Stds in the scenario's unit (mm); a camera's position error is the same along and across the
# closing axis, so each along_axis_std is its position_std (every sensor must give it).
pick_time_s: 4          # one pick attempt after sensing
retry_time_s: 3         # extra time a failed attempt costs (clearing, re-presenting the part)
sensors:
  - name: camera_a
    position_std: 5
    orientation_std_deg: 4
    along_axis_std: 5
    sensing_time_s: 1.5
  - name: camera_b
    position_std: 10
    orientation_std_deg: 8
    along_axis_std: 10
    sensing_time_s: 0.5
