description: The force cone's v gives the wrench generators a margin of 2.6e-4, the projected points spread 440 apart and Qhull stops on a duplicated ridge; the best-centred direction has margin 0.107 and
  gives cdd's 619 rows.
contacts:
- name: c0
  mu: 0.423
  sides: 4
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
  rectangle:
    center:
    - 0.845
    - 0.563
    - -0.56
    length: 0.08161889451036854
    width: 0.06089927024772003
- name: c1
  mu: 0.478
  sides: 5
  normal:
  - -0.429
  - -0.69
  - 1.893
  polygon:
    center:
    - 0.386
    - -0.509
    - 0.746
    vertices:
    - - 0.0596
      - 0.0803
    - - -0.0695
      - 0.0719
    - - -0.0936
      - 0.0352
    - - -0.0942
      - -0.0336
- name: c2
  mu: 0.592
  sides: 7
  normal:
  - -0.076
  - 0.093
  - 1.519
  position:
  - 0.031
  - -0.379
  - 0.548
- name: c3
  mu: 0.462
  sides: 5
  normal:
  - 0.368
  - 0.849
  - 0.121
  polygon:
    center:
    - -0.919
    - 0.221
    - -0.302
    vertices:
    - - 0.0853
      - 0.0522
    - - -0.0996
      - -0.009
    - - -0.0799
      - -0.0601
    - - -0.0396
      - -0.0918
    - - -0.0026
      - -0.1
    - - 0.0588
      - -0.0809
    - - 0.0926
      - -0.0377
    - - 0.0979
      - -0.0203
- name: c4
  mu: 1.119
  normal:
  - -0.667
  - -0.014
  - 0.891
  rectangle:
    center:
    - 0.771
    - 0.947
    - 0.279
    length: 0.3861755964347064
    width: 0.17696410494585957
- name: c5
  mu: 0.143
  sides: 3
  rotation:
  - - 0.0
    - 0.0
    - 1.0
  - - 1.0
    - 0.0
    - 0.0
  - - 0.0
    - 1.0
    - 0.0
  polygon:
    center:
    - -0.291
    - -0.476
    - -0.086
    vertices:
    - - 0.0809
      - 0.0588
    - - 0.036
      - 0.0933
    - - -0.0595
      - 0.0804
    - - -0.0959
      - 0.0283
    - - -0.0739
      - -0.0674
    - - 0.0886
      - -0.0464
- name: c6
  mu: 1.172
  normal:
  - -0.081
  - 0.116
  - 1.639
  polygon:
    center:
    - -0.709
    - 0.574
    - -0.784
    vertices:
    - - 0.0936
      - 0.0352
    - - 0.0274
      - 0.0962
    - - 0.0112
      - 0.0994
    - - -0.0251
      - 0.0968
    - - -0.0999
      - -0.0033
    - - -0.0978
      - -0.0208
    - - 0.0214
      - -0.0977
    - - 0.0285
      - -0.0959
com:
- -0.224
- 0.03
- 0.435
