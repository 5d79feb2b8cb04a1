part: {vertices: [[0,0],[1,0],[0,1]], name: [x]}
grasp: {angle_deg: .inf, opening: -1}
evaluation: {samples: 99999999999999999999}
