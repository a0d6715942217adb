<?xml version="1.0"?>
<opencv_storage>
<image_width>640</image_width>
<image_height>480</image_height>
<M1 type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    5.3589999999999998e+02 0. 3.4230000000000001e+02 0.
    5.3589999999999998e+02 2.3559999999999999e+02 0. 0. 1.</data></M1>
<D1 type_id="opencv-matrix">
  <rows>1</rows>
  <cols>5</cols>
  <dt>d</dt>
  <data>
    -2.6600000000000001e-01 -3.8600000000000002e-02
    1.7799999999999999e-03 -2.7999999999999998e-04
    2.3799999999999999e-01</data></D1>
<M2 type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    5.3589999999999998e+02 0. 3.4230000000000001e+02 0.
    5.3589999999999998e+02 2.3559999999999999e+02 0. 0. 1.</data></M2>
<D2 type_id="opencv-matrix">
  <rows>1</rows>
  <cols>5</cols>
  <dt>d</dt>
  <data>
    1.0000000000000001e-01 0. 0. 0. 0.</data></D2>
<R type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    1. 0. 0. 0. 1. 0. 0. 0. 1.</data></R>
<T type_id="opencv-matrix">
  <rows>3</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    -1.2000000000000000e-01 0. 0.</data></T>
<baseline>1.2000000000000000e-01</baseline>
</opencv_storage>
