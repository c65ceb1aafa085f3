# The second robot of suite standard-full-wide (docs/bench.md): a 0.2 m radius base with a 360°
# lidar of 8 m range; everything else as the defaults (gvdtg print-params). The planners take
# the robot radius from sim.robot.radius_m.
sim:
  robot:
    radius_m: 0.2
  lidar:
    fov_rad: 6.283185307179586
    range_max_m: 8.0
