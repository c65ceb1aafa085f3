# Written by tools/make_suites.cpp; docs/bench.md describes the format.
name: holdout
description: "maps of the same families from generator seeds used for nothing else: accepts exploration changes, never chooses a default"
planners: [gvdtg, nearest-frontier, explore-lite]
seeds: "1-3"
maps:
  - {name: office-s1001, family: office, seed: 1001, variant: clean, hash: b0fd6de3a1bc3b4c, start: [24.325, 4.775, 0], time_limit: 3391, reference_length: 410.4161337, free_area: 938.5375}
  - {name: office-s1002-slam, family: office, seed: 1002, variant: slam, hash: 1729d8dc052910bc, start: [34.825, 5.275, 0], time_limit: 3806, reference_length: 458.8162003, free_area: 1002.2625}
  - {name: office-s1003-speckle, family: office, seed: 1003, variant: speckle, hash: 775a45016463f387, start: [2.225, 4.925, 0], time_limit: 4451, reference_length: 532.0705688, free_area: 1103.185}
  - {name: apartment-s1001, family: apartment, seed: 1001, variant: clean, hash: e3547ad1aa38d9f8, start: [13.475, 17.975, 0], time_limit: 2278, reference_length: 288.7313468, free_area: 603.0775}
  - {name: apartment-s1002-slam, family: apartment, seed: 1002, variant: slam, hash: 9295fd7070babaa8, start: [7.825, 12.075, 0], time_limit: 1693, reference_length: 217.223847, free_area: 441.5975}
  - {name: apartment-s1003-speckle, family: apartment, seed: 1003, variant: speckle, hash: f7002091fe1298f3, start: [6.225, 8.175, 0], time_limit: 1519, reference_length: 190.4813148, free_area: 380.3025}
  - {name: hall-sparse-s1001, family: hall-sparse, seed: 1001, variant: clean, hash: 9d637b90b35fe496, start: [26.175, 1.725, 0], time_limit: 1752, reference_length: 136.2824479, free_area: 778.4225}
  - {name: hall-sparse-s1002-slam, family: hall-sparse, seed: 1002, variant: slam, hash: 7149880be31c8859, start: [1.725, 1.725, 0], time_limit: 1291, reference_length: 121.3501496, free_area: 573.4075}
  - {name: hall-sparse-s1003-speckle, family: hall-sparse, seed: 1003, variant: speckle, hash: af52861645c287d9, start: [30.975, 1.725, 0], time_limit: 2181, reference_length: 190.1654363, free_area: 969.145}
  - {name: hall-dense-s1001, family: hall-dense, seed: 1001, variant: clean, hash: 549940e9517abd6c, start: [32.175, 18.175, 0], time_limit: 1282, reference_length: 165.5464489, free_area: 569.66}
  - {name: hall-dense-s1002-slam, family: hall-dense, seed: 1002, variant: slam, hash: 6c41ee63101dd6d1, start: [1.725, 20.225, 0], time_limit: 1566, reference_length: 207.3161181, free_area: 630.8275}
  - {name: hall-dense-s1003-speckle, family: hall-dense, seed: 1003, variant: speckle, hash: e51e766414a39f0d, start: [18.525, 31.575, 0], time_limit: 1315, reference_length: 164.99399, free_area: 584.3425}
  - {name: warehouse-s1001, family: warehouse, seed: 1001, variant: clean, hash: af1e771751ebfc99, start: [19.625, 2.975, 0], time_limit: 1653, reference_length: 191.2304586, free_area: 734.645}
  - {name: warehouse-s1002-slam, family: warehouse, seed: 1002, variant: slam, hash: 547f1864c333bc52, start: [18.925, 3.475, 0], time_limit: 2010, reference_length: 280.1646285, free_area: 892.99}
  - {name: warehouse-s1003-speckle, family: warehouse, seed: 1003, variant: speckle, hash: 65f7f9fcec84dc62, start: [3.225, 17.825, 0], time_limit: 1652, reference_length: 234.0390564, free_area: 681.795}
  - {name: maze-s1001, family: maze, seed: 1001, variant: clean, hash: 31574268204b2490, start: [11.375, 13.875, 0], time_limit: 1317, reference_length: 161.8356906, free_area: 585.0825}
  - {name: maze-s1002-slam, family: maze, seed: 1002, variant: slam, hash: 428d5c21a706a700, start: [11.125, 13.125, 0], time_limit: 1412, reference_length: 187.8119557, free_area: 526.8675}
  - {name: maze-s1003-speckle, family: maze, seed: 1003, variant: speckle, hash: e08fa84203f24c38, start: [13.075, 11.875, 0], time_limit: 1335, reference_length: 181.3423707, free_area: 571.075}
  - {name: cave-s1001, family: cave, seed: 1001, variant: clean, hash: 6dce5e00a382ef1f, start: [13.625, 15.225, 0], time_limit: 1101, reference_length: 147.7199636, free_area: 489.23}
  - {name: cave-s1002-slam, family: cave, seed: 1002, variant: slam, hash: b7085fe5f9fc8385, start: [15.225, 10.825, 0], time_limit: 879, reference_length: 114.7759444, free_area: 390.2975}
  - {name: cave-s1003-speckle, family: cave, seed: 1003, variant: speckle, hash: 4cf49f3c290447c3, start: [14.475, 11.625, 0], time_limit: 977, reference_length: 135.4058473, free_area: 434.1025}
  - {name: partitioned-s1001, family: partitioned, seed: 1001, variant: clean, hash: 0e9d38768638344a, start: [24.625, 4.575, 0], time_limit: 2075, reference_length: 290.7975911, free_area: 757.965}
  - {name: partitioned-s1002-slam, family: partitioned, seed: 1002, variant: slam, hash: 6067ee50c9368dfc, start: [24.325, 12.775, 0], time_limit: 2485, reference_length: 315.5249891, free_area: 830.385}
  - {name: partitioned-s1003-speckle, family: partitioned, seed: 1003, variant: speckle, hash: 2b6d37085c90dca8, start: [2.675, 4.175, 0], time_limit: 1163, reference_length: 157.7955874, free_area: 423.225}
  - {name: mixed-s1001, family: mixed, seed: 1001, variant: clean, hash: ce031b0eb1bbe1ac, start: [17.775, 10.025, 0], time_limit: 1478, reference_length: 195.5019244, free_area: 571.3175}
  - {name: mixed-s1002-slam, family: mixed, seed: 1002, variant: slam, hash: 9e4fb9749fc6585f, start: [20.825, 12.675, 0], time_limit: 2466, reference_length: 315.9131774, free_area: 879.8325}
  - {name: mixed-s1003-speckle, family: mixed, seed: 1003, variant: speckle, hash: f2ae823a387e937e, start: [18.775, 13.575, 0], time_limit: 1988, reference_length: 257.648526, free_area: 841.22}
