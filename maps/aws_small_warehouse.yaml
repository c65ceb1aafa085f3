# aws_small_warehouse: aws-robotics/aws-robomaker-small-warehouse-world @ 3c23a698bf0b4e366ddf8b084af507c519bd3483 : maps/005/map_rotated.png
# licence of the source: MIT-0 (aws-robomaker-small-warehouse-world)
# 285 x 425 cells, free area 229.37 m^2; suggested start (x, y) = (0.025, -0.025) m, clearance 1.40 m
# pixels: 254 free, 0 occupied, 205 unknown
image: aws_small_warehouse.pgm
mode: trinary
resolution: 0.05
origin: [-7.2000, -10.7000, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
start: [0.025, -0.025, 0.0]
