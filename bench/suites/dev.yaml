# Written by tools/make_suites.cpp; docs/bench.md describes the format.
name: dev
description: "one clean map per family, one seed: the suite to iterate on"
planners: [gvdtg, nearest-frontier, explore-lite]
seeds: "1"
maps:
  - {name: office-s101, family: office, seed: 101, variant: clean, hash: 97cfa5a1d3d8909f, start: [11.525, 4.925, 0], time_limit: 2659, reference_length: 323.0088386, free_area: 722.0325}
  - {name: apartment-s101, family: apartment, seed: 101, variant: clean, hash: 49a35cf72584e426, start: [20.325, 11.825, 0], time_limit: 2349, reference_length: 301.8918926, free_area: 588.1025}
  - {name: hall-sparse-s101, family: hall-sparse, seed: 101, variant: clean, hash: 792efce47e2e6748, start: [1.725, 32.525, 0], time_limit: 1719, reference_length: 138.3954934, free_area: 763.705}
  - {name: hall-dense-s101, family: hall-dense, seed: 101, variant: clean, hash: e24580d279c56574, start: [34.225, 0.875, 0], time_limit: 2299, reference_length: 278.1250432, free_area: 1021.4175}
  - {name: warehouse-s101, family: warehouse, seed: 101, variant: clean, hash: 47679c446e8fa185, start: [12.225, 3.125, 0], time_limit: 1609, reference_length: 220.6238067, free_area: 714.9575}
  - {name: maze-s101, family: maze, seed: 101, variant: clean, hash: 1aea98c2ee4f0255, start: [12.125, 10.925, 0], time_limit: 1134, reference_length: 168.6708774, free_area: 487.9075}
  - {name: cave-s101, family: cave, seed: 101, variant: clean, hash: fd83433d4fb6655a, start: [12.775, 11.675, 0], time_limit: 787, reference_length: 99.89444979, free_area: 349.335}
  - {name: partitioned-s101, family: partitioned, seed: 101, variant: clean, hash: f4d5eb6fe92cf75b, start: [30.075, 4.325, 0], time_limit: 1564, reference_length: 223.4644879, free_area: 694.9225}
  - {name: mixed-s101, family: mixed, seed: 101, variant: clean, hash: d18186e3eccb3507, start: [17.175, 10.025, 0], time_limit: 1332, reference_length: 170.0295403, free_area: 579.28}
