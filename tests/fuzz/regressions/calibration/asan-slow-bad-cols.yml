%YAML:1.0
---
image_width: 64
image_height: 48
M1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 60., 0., 32., 0., 60., 24., 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.1, 0.01, 0., 0., 0. ]
M2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 61., 0., 31., 0., 61., 25., 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 0.99995, -0.00998, 0., 0.00998, 0.99995, 0., 0., 0., 1. ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -0.12, 0.001, 0.002 ]
