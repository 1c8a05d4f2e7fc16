# The ChArUco board of `aom calibrate` (also its built-in default, and what
# mujoco_world lays on the table with calibration_board: true).
#
# Print it with `aom calibrate --board-image board.png` at 100 % (check one
# square with a ruler and correct `square` and `marker` if the printer scaled
# it), glue it flat, and lay it face up on the table. The board defines the
# table frame: its centre lies at `centre`, its x axis (the squares_x side,
# left to right as printed) points `yaw_deg` from the table's +x towards +y.
# With the defaults, the object stands at the origin and the board lies 0.2 m
# in front of it, towards a camera at -x that reads the print upright.
squares: [5, 4]        # squares along the board's x and y
square: 0.045          # m, side of a square
marker: 0.034          # m, side of an ArUco marker (inside the white squares)
dictionary: DICT_4X4_50
centre: [-0.2, 0.0]    # m, the board's centre in the table frame
yaw_deg: -90           # deg, direction of the board's x axis
height: 0.0002         # m, the printed surface above the table top (paper thickness)
