%YAML:1.0
----imÿÿÿÿwid
----imÿÿÿÿwidth: 64
image_th: 64
image_height: 48
M1: !!opencv-matrix
   ow