# Written by tools/make_suites.cpp; docs/bench.md describes the format.
name: large
description: "building-sized floors: the KTH plans, O1 and willow_garage; one seed"
planners: [gvdtg, nearest-frontier, explore-lite]
seeds: "1"
maps:
  - {name: O1, file: ../../maps/O1.yaml, hash: 6dd595b5bfe2df90, start: [33.275, 33.275, 0], time_limit: 20246, reference_length: 2794.084412, free_area: 8997.835}
  - {name: willow_garage, file: ../../maps/willow_garage.yaml, hash: 129293a21e615591, start: [24.825, 23.725, 0], time_limit: 4165, reference_length: 513.2654806, free_area: 1324.08}
  - {name: kth_50010535_PLAN1, file: ../../maps/kth/kth_50010535_PLAN1.yaml, hash: ae544b7d4b820391, start: [102.375, 29.325, 0], time_limit: 24683, reference_length: 2935.860465, free_area: 10970.1675}
  - {name: kth_50010536_PLAN3, file: ../../maps/kth/kth_50010536_PLAN3.yaml, hash: 2e74ecad7cfb1fd9, start: [100.825, 30.075, 0], time_limit: 21854, reference_length: 3136.041878, free_area: 9712.5575}
  - {name: kth_50015848, file: ../../maps/kth/kth_50015848.yaml, hash: 089e00dbe3bacf56, start: [131.875, 44.275, 0], time_limit: 40441, reference_length: 5243.949722, free_area: 17973.395}
  - {name: kth_50037765_PLAN3, file: ../../maps/kth/kth_50037765_PLAN3.yaml, hash: 74b17faff70d2f13, start: [136.025, 21.075, 0], time_limit: 13252, reference_length: 1582.504488, free_area: 5889.4375}
  - {name: kth_50052748, file: ../../maps/kth/kth_50052748.yaml, hash: 50261d52da72ca19, start: [43.075, 21.525, 0], time_limit: 5604, reference_length: 672.8924671, free_area: 2490.4775}
  - {name: kth_50052750, file: ../../maps/kth/kth_50052750.yaml, hash: e294bc61aab270f7, start: [45.125, 32.425, 0], time_limit: 9440, reference_length: 1061.704333, free_area: 4195.2675}
  - {name: kth_50052751, file: ../../maps/kth/kth_50052751.yaml, hash: 66728c242572573a, start: [39.275, 12.925, 0], time_limit: 3716, reference_length: 520.7560164, free_area: 1651.405}
  - {name: kth_50052754, file: ../../maps/kth/kth_50052754.yaml, hash: 475dff660256d327, start: [39.075, 12.925, 0], time_limit: 3699, reference_length: 520.0603855, free_area: 1643.9775}
