%YAML:1.0
---
image_width: 848
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 426.88250360402361, 0., 424.99696244351532, 0., 429.4438220039055, 245.66951373382361, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 5.4832401049058898e-05, -4.3854069355583028e-05, -0.00020332907329503183, 0.00016572677706572472, 0. ]
