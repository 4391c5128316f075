%YAML:1.0
# The default simulated scene: a table-top workspace in front of a Bumblebee2-like stereo rig.
# World frame: metres, z up, the table top at z = 0, the camera looking along +y.
# Texture assignment is seeded by texture_seed so the arm, gripper and background look the same
# in every session (an arm database trained once stays valid); held objects are chosen by
# sim.object_index, noise and illumination by the session seed.
texture_seed: 7

camera:
  position: [0.0, -1.0, 0.62]     # left camera centre; the right camera is baseline_m to its right
  look_at: [0.0, -0.3, 0.36]
  background_colour: [60, 60, 60] # BGR where nothing is drawn

table:
  centre: [0.0, 0.1]              # x, y of the table top's centre
  size: [1.6, 1.3]                # x, y extent
  edge_height: 0.04
  contrast: 0.3                   # the top is a plain material: fractal grain of this contrast
  colour: [90, 120, 150]          # BGR

wall:
  y: 0.95
  x_range: [-1.6, 1.6]
  z_range: [-0.8, 1.3]
  tiles: [4, 3]                   # posters across and up, each its own texture
  poster_fill: 0.92               # each poster covers this fraction of its tile; the wall shows between

background:
  - { type: box, centre: [-0.45, 0.35], size: [0.20, 0.15, 0.25], yaw_deg: 15 }
  - { type: box, centre: [-0.12, 0.58], size: [0.25, 0.12, 0.35], yaw_deg: -10 }
  - { type: box, centre: [0.18, 0.48], size: [0.18, 0.18, 0.18], yaw_deg: 30 }
  - { type: box, centre: [0.72, 0.05], size: [0.15, 0.10, 0.30], yaw_deg: -25 }
  - { type: box, centre: [-0.66, 0.02], size: [0.12, 0.12, 0.12], yaw_deg: 40 }
  - { type: cylinder, centre: [0.02, 0.28], radius: 0.05, height: 0.22 }
  - { type: cylinder, centre: [-0.36, 0.06], radius: 0.04, height: 0.15 }
  - { type: cylinder, centre: [0.62, -0.22], radius: 0.045, height: 0.20 }

arm:
  base: [0.45, 0.10, 0.0]
  shoulder_height: 0.50
  upper_length: 0.50
  fore_length: 0.45
  wrist_length: 0.08
  link_width: 0.07

gripper:
  palm: [0.11, 0.05, 0.035]       # x, y, z extent
  finger_length: 0.09
  finger_thickness: 0.015
  finger_depth: 0.035
  object_gap: 0.03                # the object is held by the finger tips, this far below the palm
  # Fingers of plain machined metal, or "photo" for the gripper's image (thin textured strips give
  # features whose support always straddles what is around them).
  finger_texture: plain

object:
  cube_size: 0.07
  can_radius: 0.033
  can_height: 0.12

path:                             # the paper's square, in the vertical x-z plane
  centre: [0.0, -0.35, 0.33]
  side: 0.50

workspace:                        # the arm's hard limits for the gripper position
  min: [-0.35, -0.50, 0.03]
  max: [0.35, 0.10, 0.70]
  max_speed: 0.25                 # m/s

distractor:                       # circles in the middle of the workspace (paper Table 2)
  centre: [0.0, -0.25, 0.33]     # 10 cm behind the path's plane
  radius: 0.10

marker:                           # a card on the palm's camera-facing side (paper Table 3)
  size: [0.08, 0.06]
