# willow_garage: ros-planning/navigation_tutorials @ 115e46ec9e65d49756b5d2155326ad2c1694d1e6 : navigation_stage/stage_config/maps/willow-full-0.05.pgm
# licence of the source: BSD (navigation_stage package.xml)
# 1147 x 950 cells, free area 1333.66 m^2; suggested start (x, y) = (24.825, 23.725) m, clearance 0.51 m
# pixels: 254 free, 0 occupied, 205 unknown
image: willow_garage.pgm
mode: trinary
resolution: 0.05
origin: [-0.3000, -0.3000, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
start: [24.825, 23.725, 0.0]
