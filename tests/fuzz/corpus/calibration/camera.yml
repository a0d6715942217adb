%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.3589999999999998e+02, 0., 3.4230000000000001e+02, 0.,
       5.3589999999999998e+02, 2.3559999999999999e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -2.6600000000000001e-01, -3.8600000000000002e-02,
       1.7799999999999999e-03, -2.7999999999999998e-04,
       2.3799999999999999e-01 ]
