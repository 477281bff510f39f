description: Qhull 'Qx' stops in post-processing (QH7088) with the force cone's central direction. Found by fuzzing valid documents.
contacts:
- name: c0
  mu: 0.172
  sides: 8
  rotation:
  - - 1.0
    - 0.0
    - 0.0
  - - 0.0
    - 1.0
    - 0.0
  - - 0.0
    - 0.0
    - 1.0
  polygon:
    center:
    - 0.191
    - 0.121
    - 0.602
    vertices:
    - - 0.0013
      - 0.1
    - - -0.0496
      - 0.0868
    - - -0.0853
      - 0.0522
    - - -0.0992
      - -0.0128
    - - -0.0981
      - -0.0191
    - - 0.0292
      - -0.0956
- name: c1
  mu: 1.048
  normal:
  - 0.031
  - 0.38
  - 1.631
  position:
  - 0.405
  - -0.848
  - -0.159
- name: c2
  mu: 0.661
  normal:
  - 0.125
  - -0.265
  - 1.52
  polygon:
    center:
    - 0.077
    - -0.604
    - -0.448
    vertices:
    - - -0.0257
      - 0.0967
    - - -0.0943
      - 0.0332
    - - -0.0993
      - 0.0122
    - - -0.026
      - -0.0965
    - - -0.02
      - -0.098
    - - -0.0197
      - -0.098
    - - 0.0234
      - -0.0972
- name: c3
  mu: 0.258
  sides: 3
  normal:
  - 0.759
  - -0.068
  - 0.488
  position:
  - -0.019
  - 0.749
  - -0.613
com:
- -0.459
- -0.192
- 0.423
