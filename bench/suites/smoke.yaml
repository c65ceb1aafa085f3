# Written by tools/make_suites.cpp; docs/bench.md describes the format.
name: smoke
description: "two small maps, one seed: CI checks that a suite runs end to end"
planners: [gvdtg, nearest-frontier, explore-lite]
seeds: "1"
maps:
  - {name: S1, file: ../../maps/S1.yaml, hash: 82f6d929b0bdecfe, start: [1.525, 1.525, 0], time_limit: 782, reference_length: 80.41541953, free_area: 347.4175}
  - {name: office-s7-speckle, family: office, seed: 7, variant: speckle, hash: e2b2a7abc524685e, start: [7.725, 5.125, 0], time_limit: 3276, reference_length: 379.7482289, free_area: 777.23}
