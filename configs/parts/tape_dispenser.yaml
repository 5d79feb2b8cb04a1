# A tape dispenser's side profile (non-convex, 14 vertices): the bundled default part of issue 2.
# Lengths in the scenario's unit (mm in configs/default.yaml).
name: tape_dispenser
vertices: [[0,0],[150,0],[150,12],[135,15],[128,40],[140,48],[120,52],[95,35],[80,60],[60,72],[35,70],[15,58],[3,38],[0,20]]
