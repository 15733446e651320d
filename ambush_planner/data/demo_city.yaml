# Demo city district for ambush_planner: 120 x 80 cells at 0.5 m (60 m x 40 m), origin at the
# south-west corner. Three east-west streets (y = 3-7.5, 17-23 and 32.5-37 m) and four
# north-south streets (x = 2-7, 19-23.5, 36.5-41 and 53-58 m) between blocks of buildings, a
# park, a 2 m alley (y = 27-29 m) and a construction site of unknown occupancy.
# Depot (start): (3.0, 20.0) m, in the western yard.
# Bank (goal):   (57.0, 20.0) m, in the eastern forecourt.
# See demo_city.json for the same as data.
image: demo_city.pgm
mode: trinary
resolution: 0.5
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
