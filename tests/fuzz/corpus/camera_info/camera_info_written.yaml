image_width: 640
image_height: 480
camera_name: camera
camera_matrix:
  rows: 3
  cols: 3
  data: [535.89999999999998, 0, 342.30000000000001, 0, 535.89999999999998, 235.59999999999999, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.26600000000000001, -0.038600000000000002, 0.0017799999999999999, -0.00027999999999999998, 0.23799999999999999]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [535.89999999999998, 0, 342.30000000000001, 0, 0, 535.89999999999998, 235.59999999999999, 0, 0, 0, 1, 0]
