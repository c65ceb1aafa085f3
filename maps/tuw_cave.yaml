# tuw_cave: tuw-robotics/tuw_multi_robot @ 6863bf4f04c02e99f4bbe74fec48612f85125918 : tuw_multi_robot_demo/cfg/maps/cave/map.pgm
# licence of the source: BSD-3-Clause (tuw_multi_robot)
# 328 x 328 cells, free area 188.75 m^2; suggested start (x, y) = (-0.475, -0.825) m, clearance 0.53 m
# pixels: 254 free, 0 occupied, 205 unknown
image: tuw_cave.pgm
mode: trinary
resolution: 0.05
origin: [-8.2000, -8.2000, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
start: [-0.475, -0.825, 0.0]
