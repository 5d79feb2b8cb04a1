# A 60 x 60 square with a corner at the origin.
name: square
vertices: [[0, 0], [60, 0], [60, 60], [0, 60]]
