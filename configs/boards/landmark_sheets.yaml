# Landmark sheets for `aom calibrate CONFIG --sheets configs/boards/landmark_sheets.yaml`:
# plain white sheets of paper lying flat on the table at known places define
# the table frame (x, y on the table top, z up, origin where the object stands).
# Measure each sheet's centre and the direction of its first side (size[0])
# from +x on the table, write them here, and keep the sheets flat and in view.
#
#   centre:  [x, y] of the sheet's centre, metres, table frame
#   yaw_deg: direction of the sheet's size[0] side from +x, about +z (degrees)
#   size:    A3, A4, A5, letter, or [w, l] in metres (w = the yaw_deg side)
#
# At least two sheets, and no half turn of the table may map the layout onto
# itself (two equal sheets turned alike are symmetric: turn one of them).
# White paper on a darker table works best; bright objects off the table plane
# are ignored. The tests use this layout with the sim's camera from -x.
height: 0.0001   # the sheets' surface above the table top, m (paper)
sheets:
  - {centre: [-0.05, 0.17], yaw_deg: 10, size: A4}
  - {centre: [-0.12, -0.17], yaw_deg: 35, size: A5}
  - {centre: [0.22, 0.0], yaw_deg: 100, size: A5}
