%YAML:1.0
---
image_width: 64
image_height: 48
M1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
