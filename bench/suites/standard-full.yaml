# Written by tools/make_suites.cpp; docs/bench.md describes the format.
name: standard-full
description: standard with uniform-gvd as well (standard-full-wide runs the second robot)
planners: [gvdtg, nearest-frontier, explore-lite, uniform-gvd]
seeds: "1-3"
maps:
  - {name: office-s1, family: office, seed: 1, variant: clean, hash: 99e663e0d24f9c3f, start: [2.575, 6.125, 0], time_limit: 2078, reference_length: 253.602458, free_area: 616.88}
  - {name: office-s2-speckle, family: office, seed: 2, variant: speckle, hash: f05c4b290d98a6e1, start: [5.725, 5.375, 0], time_limit: 2681, reference_length: 330.355932, free_area: 754.665}
  - {name: office-s3-ragged, family: office, seed: 3, variant: ragged, hash: 2370ff4dac6ed4cd, start: [24.525, 4.825, 0], time_limit: 3634, reference_length: 439.4779542, free_area: 917.86}
  - {name: office-s4-leaks, family: office, seed: 4, variant: leaks, hash: 8034160eff875e5a, start: [5.525, 4.275, 0], time_limit: 3228, reference_length: 377.2503047, free_area: 877.47}
  - {name: office-s5-slam, family: office, seed: 5, variant: slam, hash: dc2fd2126f0ba813, start: [26.675, 6.625, 0], time_limit: 3232, reference_length: 362.8692603, free_area: 812.4875}
  - {name: apartment-s1, family: apartment, seed: 1, variant: clean, hash: f458dba6ee42ff3b, start: [10.125, 20.525, 0], time_limit: 2350, reference_length: 313.2759813, free_area: 597.9825}
  - {name: apartment-s2-speckle, family: apartment, seed: 2, variant: speckle, hash: 284a6f1c1f6e4628, start: [5.475, 14.725, 0], time_limit: 2244, reference_length: 268.0277391, free_area: 541.46}
  - {name: apartment-s3-ragged, family: apartment, seed: 3, variant: ragged, hash: d624f834f07d255b, start: [21.225, 8.775, 0], time_limit: 2079, reference_length: 276.4306686, free_area: 564.8}
  - {name: apartment-s4-leaks, family: apartment, seed: 4, variant: leaks, hash: 5d492a523f37cf1f, start: [5.575, 12.225, 0], time_limit: 2236, reference_length: 284.8058623, free_area: 516.6175}
  - {name: apartment-s5-slam, family: apartment, seed: 5, variant: slam, hash: 1a7b161b683c674a, start: [20.275, 15.425, 0], time_limit: 3372, reference_length: 404.2236149, free_area: 618.26}
  - {name: hall-sparse-s1, family: hall-sparse, seed: 1, variant: clean, hash: 33b7ff32193148c2, start: [1.725, 22.475, 0], time_limit: 1797, reference_length: 153.6599814, free_area: 798.5475}
  - {name: hall-sparse-s2-speckle, family: hall-sparse, seed: 2, variant: speckle, hash: 4659fd8c7f961bc5, start: [29.075, 32.325, 0], time_limit: 2249, reference_length: 192.792601, free_area: 999.2925}
  - {name: hall-sparse-s3-ragged, family: hall-sparse, seed: 3, variant: ragged, hash: fc30f89bd707a838, start: [1.725, 28.275, 0], time_limit: 1659, reference_length: 140.667911, free_area: 737.11}
  - {name: hall-sparse-s4-leaks, family: hall-sparse, seed: 4, variant: leaks, hash: 4146a1b09fa930e9, start: [24.975, 31.625, 0], time_limit: 1917, reference_length: 153.5542123, free_area: 851.845}
  - {name: hall-sparse-s5-slam, family: hall-sparse, seed: 5, variant: slam, hash: 73536bf916728974, start: [32.125, 1.725, 0], time_limit: 2491, reference_length: 216.5137895, free_area: 1107.0525}
  - {name: hall-dense-s1, family: hall-dense, seed: 1, variant: clean, hash: b332041704907151, start: [2.175, 2.325, 0], time_limit: 1388, reference_length: 182.3957581, free_area: 616.79}
  - {name: hall-dense-s2-speckle, family: hall-dense, seed: 2, variant: speckle, hash: bb92d2296f9bb483, start: [30.875, 21.275, 0], time_limit: 1401, reference_length: 180.7540438, free_area: 622.48}
  - {name: hall-dense-s3-ragged, family: hall-dense, seed: 3, variant: ragged, hash: 4e413d2b2177f74d, start: [20.375, 1.525, 0], time_limit: 1380, reference_length: 196.8272632, free_area: 609.98}
  - {name: hall-dense-s4-leaks, family: hall-dense, seed: 4, variant: leaks, hash: ba5941e1ce644b20, start: [33.175, 32.675, 0], time_limit: 2306, reference_length: 257.7385559, free_area: 1024.5775}
  - {name: hall-dense-s5-slam, family: hall-dense, seed: 5, variant: slam, hash: 3cd738b7b938a5ea, start: [21.475, 2.125, 0], time_limit: 1457, reference_length: 187.7323495, free_area: 574.155}
  - {name: warehouse-s1, family: warehouse, seed: 1, variant: clean, hash: 01e4f54cfb8ba327, start: [16.925, 2.775, 0], time_limit: 1701, reference_length: 231.003492, free_area: 755.735}
  - {name: warehouse-s2-speckle, family: warehouse, seed: 2, variant: speckle, hash: 4cb23c0d113828ba, start: [12.275, 3.575, 0], time_limit: 1983, reference_length: 267.3949395, free_area: 738.5}
  - {name: warehouse-s3-ragged, family: warehouse, seed: 3, variant: ragged, hash: 24a3ccf026a73045, start: [2.875, 16.175, 0], time_limit: 1900, reference_length: 268.9857408, free_area: 844.045}
  - {name: warehouse-s4-leaks, family: warehouse, seed: 4, variant: leaks, hash: 2a5545706d9cecba, start: [3.625, 12.775, 0], time_limit: 1309, reference_length: 190.6052142, free_area: 546.2975}
  - {name: warehouse-s5-slam, family: warehouse, seed: 5, variant: slam, hash: c8e6eaacb7d973ea, start: [2.925, 14.075, 0], time_limit: 1500, reference_length: 198.5169962, free_area: 533.6525}
  - {name: maze-s1, family: maze, seed: 1, variant: clean, hash: 9e6ef5d90ee31515, start: [13.075, 11.175, 0], time_limit: 1308, reference_length: 191.296057, free_area: 571.9175}
  - {name: maze-s2-speckle, family: maze, seed: 2, variant: speckle, hash: 294d4f6306b19d5c, start: [12.925, 13.625, 0], time_limit: 1841, reference_length: 254.9507197, free_area: 680.605}
  - {name: maze-s3-ragged, family: maze, seed: 3, variant: ragged, hash: 30fa176749d371d5, start: [10.975, 11.875, 0], time_limit: 1117, reference_length: 144.0522787, free_area: 496.205}
  - {name: maze-s4-leaks, family: maze, seed: 4, variant: leaks, hash: 45b808ba974f7a3d, start: [12.225, 12.225, 0], time_limit: 1235, reference_length: 185.4334825, free_area: 548.735}
  - {name: maze-s5-slam, family: maze, seed: 5, variant: slam, hash: 5df0c3ee02603e48, start: [13.775, 11.675, 0], time_limit: 1852, reference_length: 246.3669928, free_area: 581.78}
  - {name: cave-s1, family: cave, seed: 1, variant: clean, hash: ab3865a802f6c5c4, start: [15.075, 13.375, 0], time_limit: 1010, reference_length: 137.9675673, free_area: 448.84}
  - {name: cave-s2-speckle, family: cave, seed: 2, variant: speckle, hash: 97682ad6f26a9557, start: [10.425, 11.225, 0], time_limit: 658, reference_length: 79.51782575, free_area: 292.4175}
  - {name: cave-s3-ragged, family: cave, seed: 3, variant: ragged, hash: 92d5c18b8bf3a6b5, start: [13.225, 11.225, 0], time_limit: 777, reference_length: 81.22222963, free_area: 345.0575}
  - {name: cave-s4-leaks, family: cave, seed: 4, variant: leaks, hash: 2318a385853edb21, start: [16.025, 15.225, 0], time_limit: 1300, reference_length: 148.4570288, free_area: 577.6675}
  - {name: cave-s5-slam, family: cave, seed: 5, variant: slam, hash: 4e1fffcc1bfb7792, start: [14.825, 14.825, 0], time_limit: 1391, reference_length: 188.8005029, free_area: 454.9975}
  - {name: partitioned-s1, family: partitioned, seed: 1, variant: clean, hash: 932fb245c7433853, start: [8.325, 25.825, 0], time_limit: 1513, reference_length: 201.4597591, free_area: 573.5875}
  - {name: partitioned-s2-speckle, family: partitioned, seed: 2, variant: speckle, hash: 63899889f1fadf98, start: [3.075, 3.225, 0], time_limit: 1671, reference_length: 223.3584674, free_area: 672.455}
  - {name: partitioned-s3-ragged, family: partitioned, seed: 3, variant: ragged, hash: b2108f8b8a575fbe, start: [10.675, 21.025, 0], time_limit: 1465, reference_length: 205.23423, free_area: 639.9225}
  - {name: partitioned-s4-leaks, family: partitioned, seed: 4, variant: leaks, hash: 23e3fd364b060147, start: [0.825, 10.675, 0], time_limit: 2324, reference_length: 327.3479888, free_area: 869.87}
  - {name: partitioned-s5-slam, family: partitioned, seed: 5, variant: slam, hash: 41915ae0ed982c2c, start: [0.825, 17.425, 0], time_limit: 950, reference_length: 117.8594643, free_area: 358.5075}
  - {name: mixed-s1, family: mixed, seed: 1, variant: clean, hash: aa29e2543ad378d9, start: [20.325, 10.325, 0], time_limit: 1728, reference_length: 229.7600986, free_area: 767.95}
  - {name: mixed-s2-speckle, family: mixed, seed: 2, variant: speckle, hash: d2422aba6912475e, start: [15.925, 12.875, 0], time_limit: 2105, reference_length: 274.4308578, free_area: 757.02}
  - {name: mixed-s3-ragged, family: mixed, seed: 3, variant: ragged, hash: 8257a4960ad880a4, start: [19.675, 10.575, 0], time_limit: 1685, reference_length: 223.5429407, free_area: 724.1725}
  - {name: mixed-s4-leaks, family: mixed, seed: 4, variant: leaks, hash: d7409aedb00214e2, start: [19.525, 13.175, 0], time_limit: 2034, reference_length: 271.6027785, free_area: 853.9825}
  - {name: mixed-s5-slam, family: mixed, seed: 5, variant: slam, hash: a005c6120502fbb1, start: [18.175, 12.375, 0], time_limit: 2064, reference_length: 262.8192852, free_area: 737.615}
  - {name: S1, file: ../../maps/S1.yaml, hash: 82f6d929b0bdecfe, start: [1.525, 1.525, 0], time_limit: 782, reference_length: 80.41541953, free_area: 347.4175}
  - {name: S2, file: ../../maps/S2.yaml, hash: b7a2321468a9b894, start: [2.025, 2.025, 0], time_limit: 775, reference_length: 84.36191123, free_area: 344.0625}
  - {name: S3, file: ../../maps/S3.yaml, hash: 8cb06b35e84d54c9, start: [9.975, 2.025, 1.5708], time_limit: 794, reference_length: 90.80734102, free_area: 352.8825}
  - {name: S4, file: ../../maps/S4.yaml, hash: 8050a7743bd0723b, start: [2.525, 2.525, 0], time_limit: 877, reference_length: 112.7866002, free_area: 334.8475}
  - {name: houseexpo_0a1b29, file: ../../maps/houseexpo_0a1b29.yaml, hash: 7bc24ff6ac3f4160, start: [5.725, 4.575, 0], time_limit: 300, reference_length: 38.12593819, free_area: 114.0275}
  - {name: tuw_cave, file: ../../maps/tuw_cave.yaml, hash: a95fa57dce1a76ac, start: [-0.475, -0.825, 0], time_limit: 425, reference_length: 40.07692756, free_area: 188.6825}
  - {name: aws_small_warehouse, file: ../../maps/aws_small_warehouse.yaml, hash: 722819a93da6c73b, start: [0.025, -0.025, 0], time_limit: 514, reference_length: 57.01531204, free_area: 228.2425}
  - {name: kth_50052751, file: ../../maps/kth/kth_50052751.yaml, hash: 66728c242572573a, start: [39.275, 12.925, 0], time_limit: 3716, reference_length: 520.2915906, free_area: 1651.405}
  - {name: kth_50052754, file: ../../maps/kth/kth_50052754.yaml, hash: 475dff660256d327, start: [39.075, 12.925, 0], time_limit: 3699, reference_length: 519.8530887, free_area: 1643.9775}
