# Camera for aom: the pose of the camera in the table frame W (z up, table top at z = 0) and,
# when known, the intrinsics of its depth-registered RGB image. T_W_C maps camera coordinates
# (x right, y down, z forward, metres) to table coordinates; 4 x 4, row-major.
source: "synthetic test recording"
width: 32
height: 24
fx: 52.5
fy: 52.5
cx: 15.5
cy: 11.5
depth_factor: 5000
T_W_C: [0, -0.573576436351046, 0.819152044288992, -0.655321635431193,
        -1, -0, -0, 0,
        0, -0.819152044288992, -0.573576436351046, 0.458861149080837,
        0, 0, 0, 1]
# the same pose: position -0.655322, 0, 0.458861 m; quaternion (x, y, z, w) 0.627211, -0.627211, 0.326506, -0.326506
