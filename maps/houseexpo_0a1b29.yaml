# houseexpo_0a1b29: ExistentialRobotics/erl_geometry @ 2c10438596c9c1bb04e34686e98b096f716bf05f : data/house_expo_room_1451.json
# licence of the source: MIT (erl_geometry); HouseExpo dataset MIT (TeaganLi/HouseExpo)
# 237 x 227 cells, free area 114.12 m^2; suggested start (x, y) = (5.725, 4.575) m, clearance 0.53 m
# pixels: 254 free, 0 occupied, 205 unknown
image: houseexpo_0a1b29.pgm
mode: trinary
resolution: 0.05
origin: [-0.2000, -0.2000, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
start: [5.725, 4.575, 0.0]
