# Written by tools/make_suites.cpp; docs/bench.md describes the format.
name: standard-full-wide
description: "the maps of standard with a second robot: 0.2 m radius, 360 deg lidar of 8 m (configs/wide-robot.yaml); no reference tour; three seeds"
planners: [gvdtg, nearest-frontier, explore-lite, uniform-gvd]
seeds: "1-3"
config: configs/wide-robot.yaml
maps:
  - {name: office-s1, family: office, seed: 1, variant: clean, hash: 99e663e0d24f9c3f, start: [2.575, 6.125, 0], time_limit: 1387, reference_length: 0, free_area: 616.22}
  - {name: office-s2-speckle, family: office, seed: 2, variant: speckle, hash: f05c4b290d98a6e1, start: [5.725, 5.375, 0], time_limit: 1688, reference_length: 0, free_area: 749.92}
  - {name: office-s3-ragged, family: office, seed: 3, variant: ragged, hash: 2370ff4dac6ed4cd, start: [24.525, 4.825, 0], time_limit: 2061, reference_length: 0, free_area: 915.9725}
  - {name: office-s4-leaks, family: office, seed: 4, variant: leaks, hash: 8034160eff875e5a, start: [5.525, 4.275, 0], time_limit: 1972, reference_length: 0, free_area: 876.1625}
  - {name: office-s5-slam, family: office, seed: 5, variant: slam, hash: dc2fd2126f0ba813, start: [26.675, 6.625, 0], time_limit: 1805, reference_length: 0, free_area: 801.97}
  - {name: apartment-s1, family: apartment, seed: 1, variant: clean, hash: f458dba6ee42ff3b, start: [10.125, 20.525, 0], time_limit: 1344, reference_length: 0, free_area: 597.2225}
  - {name: apartment-s2-speckle, family: apartment, seed: 2, variant: speckle, hash: 284a6f1c1f6e4628, start: [5.475, 14.725, 0], time_limit: 1204, reference_length: 0, free_area: 535.0075}
  - {name: apartment-s3-ragged, family: apartment, seed: 3, variant: ragged, hash: d624f834f07d255b, start: [21.225, 8.775, 0], time_limit: 1269, reference_length: 0, free_area: 563.71}
  - {name: apartment-s4-leaks, family: apartment, seed: 4, variant: leaks, hash: 5d492a523f37cf1f, start: [5.575, 12.225, 0], time_limit: 1161, reference_length: 0, free_area: 515.76}
  - {name: apartment-s5-slam, family: apartment, seed: 5, variant: slam, hash: 1a7b161b683c674a, start: [20.275, 15.425, 0], time_limit: 1381, reference_length: 0, free_area: 613.3725}
  - {name: hall-sparse-s1, family: hall-sparse, seed: 1, variant: clean, hash: 33b7ff32193148c2, start: [1.725, 22.475, 0], time_limit: 1797, reference_length: 0, free_area: 798.5275}
  - {name: hall-sparse-s2-speckle, family: hall-sparse, seed: 2, variant: speckle, hash: 4659fd8c7f961bc5, start: [29.075, 32.325, 0], time_limit: 2245, reference_length: 0, free_area: 997.7425}
  - {name: hall-sparse-s3-ragged, family: hall-sparse, seed: 3, variant: ragged, hash: fc30f89bd707a838, start: [1.725, 28.275, 0], time_limit: 1659, reference_length: 0, free_area: 737.08}
  - {name: hall-sparse-s4-leaks, family: hall-sparse, seed: 4, variant: leaks, hash: 4146a1b09fa930e9, start: [24.975, 31.625, 0], time_limit: 1917, reference_length: 0, free_area: 851.76}
  - {name: hall-sparse-s5-slam, family: hall-sparse, seed: 5, variant: slam, hash: 73536bf916728974, start: [32.125, 1.725, 0], time_limit: 2489, reference_length: 0, free_area: 1105.8425}
  - {name: hall-dense-s1, family: hall-dense, seed: 1, variant: clean, hash: b332041704907151, start: [2.175, 2.325, 0], time_limit: 1388, reference_length: 0, free_area: 616.77}
  - {name: hall-dense-s2-speckle, family: hall-dense, seed: 2, variant: speckle, hash: bb92d2296f9bb483, start: [30.875, 21.275, 0], time_limit: 1396, reference_length: 0, free_area: 620.1825}
  - {name: hall-dense-s3-ragged, family: hall-dense, seed: 3, variant: ragged, hash: 4e413d2b2177f74d, start: [20.375, 1.525, 0], time_limit: 1373, reference_length: 0, free_area: 609.815}
  - {name: hall-dense-s4-leaks, family: hall-dense, seed: 4, variant: leaks, hash: ba5941e1ce644b20, start: [33.175, 32.675, 0], time_limit: 2306, reference_length: 0, free_area: 1024.505}
  - {name: hall-dense-s5-slam, family: hall-dense, seed: 5, variant: slam, hash: 3cd738b7b938a5ea, start: [21.475, 2.125, 0], time_limit: 1286, reference_length: 0, free_area: 571.3675}
  - {name: warehouse-s1, family: warehouse, seed: 1, variant: clean, hash: 01e4f54cfb8ba327, start: [16.925, 2.775, 0], time_limit: 1701, reference_length: 0, free_area: 755.69}
  - {name: warehouse-s2-speckle, family: warehouse, seed: 2, variant: speckle, hash: 4cb23c0d113828ba, start: [12.275, 3.575, 0], time_limit: 1652, reference_length: 0, free_area: 734.0475}
  - {name: warehouse-s3-ragged, family: warehouse, seed: 3, variant: ragged, hash: 24a3ccf026a73045, start: [2.875, 16.175, 0], time_limit: 1899, reference_length: 0, free_area: 843.6925}
  - {name: warehouse-s4-leaks, family: warehouse, seed: 4, variant: leaks, hash: 2a5545706d9cecba, start: [3.625, 12.775, 0], time_limit: 1230, reference_length: 0, free_area: 546.2525}
  - {name: warehouse-s5-slam, family: warehouse, seed: 5, variant: slam, hash: c8e6eaacb7d973ea, start: [2.925, 14.075, 0], time_limit: 1193, reference_length: 0, free_area: 530}
  - {name: maze-s1, family: maze, seed: 1, variant: clean, hash: 9e6ef5d90ee31515, start: [13.075, 11.175, 0], time_limit: 1287, reference_length: 0, free_area: 571.6175}
  - {name: maze-s2-speckle, family: maze, seed: 2, variant: speckle, hash: 294d4f6306b19d5c, start: [12.925, 13.625, 0], time_limit: 1522, reference_length: 0, free_area: 676.055}
  - {name: maze-s3-ragged, family: maze, seed: 3, variant: ragged, hash: 30fa176749d371d5, start: [10.975, 11.875, 0], time_limit: 1116, reference_length: 0, free_area: 495.7625}
  - {name: maze-s4-leaks, family: maze, seed: 4, variant: leaks, hash: 45b808ba974f7a3d, start: [12.225, 12.225, 0], time_limit: 1234, reference_length: 0, free_area: 548.37}
  - {name: maze-s5-slam, family: maze, seed: 5, variant: slam, hash: 5df0c3ee02603e48, start: [13.775, 11.675, 0], time_limit: 1300, reference_length: 0, free_area: 577.3375}
  - {name: cave-s1, family: cave, seed: 1, variant: clean, hash: ab3865a802f6c5c4, start: [15.075, 13.375, 0], time_limit: 1010, reference_length: 0, free_area: 448.635}
  - {name: cave-s2-speckle, family: cave, seed: 2, variant: speckle, hash: 97682ad6f26a9557, start: [10.425, 11.225, 0], time_limit: 657, reference_length: 0, free_area: 291.72}
  - {name: cave-s3-ragged, family: cave, seed: 3, variant: ragged, hash: 92d5c18b8bf3a6b5, start: [13.225, 11.225, 0], time_limit: 776, reference_length: 0, free_area: 344.8025}
  - {name: cave-s4-leaks, family: cave, seed: 4, variant: leaks, hash: 2318a385853edb21, start: [16.025, 15.225, 0], time_limit: 1300, reference_length: 0, free_area: 577.5775}
  - {name: cave-s5-slam, family: cave, seed: 5, variant: slam, hash: 4e1fffcc1bfb7792, start: [14.825, 14.825, 0], time_limit: 1006, reference_length: 0, free_area: 446.81}
  - {name: partitioned-s1, family: partitioned, seed: 1, variant: clean, hash: 932fb245c7433853, start: [8.325, 25.825, 0], time_limit: 1290, reference_length: 0, free_area: 573.2275}
  - {name: partitioned-s2-speckle, family: partitioned, seed: 2, variant: speckle, hash: 63899889f1fadf98, start: [3.075, 3.225, 0], time_limit: 1508, reference_length: 0, free_area: 670.1825}
  - {name: partitioned-s3-ragged, family: partitioned, seed: 3, variant: ragged, hash: b2108f8b8a575fbe, start: [10.675, 21.025, 0], time_limit: 1439, reference_length: 0, free_area: 639.29}
  - {name: partitioned-s4-leaks, family: partitioned, seed: 4, variant: leaks, hash: 23e3fd364b060147, start: [0.825, 10.675, 0], time_limit: 1956, reference_length: 0, free_area: 869.3175}
  - {name: partitioned-s5-slam, family: partitioned, seed: 5, variant: slam, hash: 41915ae0ed982c2c, start: [0.825, 17.425, 0], time_limit: 799, reference_length: 0, free_area: 354.7075}
  - {name: mixed-s1, family: mixed, seed: 1, variant: clean, hash: aa29e2543ad378d9, start: [20.325, 10.325, 0], time_limit: 1728, reference_length: 0, free_area: 767.6}
  - {name: mixed-s2-speckle, family: mixed, seed: 2, variant: speckle, hash: d2422aba6912475e, start: [15.925, 12.875, 0], time_limit: 1697, reference_length: 0, free_area: 753.8525}
  - {name: mixed-s3-ragged, family: mixed, seed: 3, variant: ragged, hash: 8257a4960ad880a4, start: [19.675, 10.575, 0], time_limit: 1629, reference_length: 0, free_area: 723.6025}
  - {name: mixed-s4-leaks, family: mixed, seed: 4, variant: leaks, hash: d7409aedb00214e2, start: [19.525, 13.175, 0], time_limit: 1921, reference_length: 0, free_area: 853.4075}
  - {name: mixed-s5-slam, family: mixed, seed: 5, variant: slam, hash: a005c6120502fbb1, start: [18.175, 12.375, 0], time_limit: 1650, reference_length: 0, free_area: 733.255}
  - {name: S1, file: ../../maps/S1.yaml, hash: 82f6d929b0bdecfe, start: [1.525, 1.525, 0], time_limit: 782, reference_length: 0, free_area: 347.3925}
  - {name: S2, file: ../../maps/S2.yaml, hash: b7a2321468a9b894, start: [2.025, 2.025, 0], time_limit: 774, reference_length: 0, free_area: 343.9675}
  - {name: S3, file: ../../maps/S3.yaml, hash: 8cb06b35e84d54c9, start: [9.975, 2.025, 1.5708], time_limit: 794, reference_length: 0, free_area: 352.7925}
  - {name: S4, file: ../../maps/S4.yaml, hash: 8050a7743bd0723b, start: [2.525, 2.525, 0], time_limit: 753, reference_length: 0, free_area: 334.5575}
  - {name: houseexpo_0a1b29, file: ../../maps/houseexpo_0a1b29.yaml, hash: 7bc24ff6ac3f4160, start: [5.725, 4.575, 0], time_limit: 300, reference_length: 0, free_area: 113.8325}
  - {name: tuw_cave, file: ../../maps/tuw_cave.yaml, hash: a95fa57dce1a76ac, start: [-0.475, -0.825, 0], time_limit: 425, reference_length: 0, free_area: 188.5825}
  - {name: aws_small_warehouse, file: ../../maps/aws_small_warehouse.yaml, hash: 722819a93da6c73b, start: [0.025, -0.025, 0], time_limit: 503, reference_length: 0, free_area: 223.26}
  - {name: kth_50052751, file: ../../maps/kth/kth_50052751.yaml, hash: 66728c242572573a, start: [39.275, 12.925, 0], time_limit: 3714, reference_length: 0, free_area: 1650.625}
  - {name: kth_50052754, file: ../../maps/kth/kth_50052754.yaml, hash: 475dff660256d327, start: [39.075, 12.925, 0], time_limit: 3696, reference_length: 0, free_area: 1642.475}
