# An L: a 100 x 30 foot and a 30 x 50 upright on its left end (non-convex, area 4500).
name: l_shape
vertices: [[0, 0], [100, 0], [100, 30], [30, 30], [30, 80], [0, 80]]
