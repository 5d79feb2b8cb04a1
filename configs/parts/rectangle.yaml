# A 120 x 40 rectangle with a corner at the origin.
name: rectangle
vertices: [[0, 0], [120, 0], [120, 40], [0, 40]]
