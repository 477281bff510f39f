description: Qhull 'Qx' stops on a duplicated ridge (QH6271); 'Qx Q14' answers with cdd's 489 rows. Found by tools/fuzz_cli.py (seed 2026, case 9035).
contacts:
- mu: 0.151
  name: c0
  normal:
  - -0.115
  - 0.377
  - 0.737
  position:
  - -0.504
  - 0.891
  - -0.557
  sides: 3
- mu: 0.176
  name: c1
  normal:
  - -0.148
  - 0.367
  - 0.94
  position:
  - -0.43
  - 0.272
  - -0.493
  sides: 4
- mu: 0.891
  name: c2
  normal:
  - 0.174
  - -0.87
  - 1.244
  position:
  - -0.832
  - -0.234
  - -0.042
  sides: 5
- mu: 0.52
  name: c3
  normal:
  - -0.492
  - -0.183
  - 0.862
  polygon:
    center:
    - -0.962
    - 0.68
    - 0.657
    vertices:
    - - -0.0388
      - 0.0922
    - - -0.0976
      - 0.0219
    - - -0.0991
      - -0.0133
    - - -0.0945
      - -0.0326
    - - -0.0127
      - -0.0992
    - - 0.0308
      - -0.0951
- mu: 0.982
  name: c4
  normal:
  - 0.376
  - -0.52
  - 1.653
  position:
  - -0.334
  - 0.928
  - 0.174
  sides: 6
- mu: 0.859
  name: c5
  normal:
  - -0.326
  - 0.345
  - 1.736
  polygon:
    center:
    - 0.879
    - 0.998
    - -0.479
    vertices:
    - - -0.0943
      - 0.0334
    - - 0.0768
      - -0.0641
    - - 0.0815
      - -0.058
    - - 0.0909
      - -0.0417
  sides: 3
