# Every planner driven as through a navigation stack (docs/simulator.md, "Navigation"): the
# simulator plans its own path to each goal on the explored map; everything else as the defaults.
sim:
  episode:
    navigation: own_path
