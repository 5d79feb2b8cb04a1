# An isosceles triangle, base 100 on the x axis, height 80.
name: triangle
vertices: [[0, 0], [100, 0], [50, 80]]
