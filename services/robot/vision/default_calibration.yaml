# Vision calibration (draft): one overhead light, green carpet, the colours of
# deploy/fields/default.yaml. Read by services/robot/vision (load_calibration); format in
# services/robot/vision/calibration.hpp. The same values are built in (default_calibration())
# and a test keeps the two equal.
#
# Template bounds are inclusive 8-bit YUV levels as OpenCV's COLOR_BGR2YUV gives them
# (Y = 0.299 R + 0.587 G + 0.114 B, U = 128 + 0.492 (B - Y), V = 128 + 0.877 (R - Y)).
# They were derived from the field colours lit at brightness k (ambient 0.35 + direct
# light): horizontal surfaces (carpet) k = 0.8..1.0, vertical ones (walls, bands, uniforms)
# k = 0.45..0.95, the ball k = 0.55..1.0, with a margin for noise sigma 2. Weakest: the green
# bands against carpet in shade (below k = 0.75 the carpet has the bands' U); pairing with
# pink keeps such blobs out of beacons.
# This draft serves the synthetic frames of tools/synthetic_scene.hpp (the unit tests) and
# quadsoccer-vision without --calibration. The calibrations fitted to the simulator's
# rendered frames are deploy/calibration/overhead.yaml and spotlights.yaml
# (./quadsoccer calibrate, docs/vision.md); matches use those.
name: overhead-default
reference_width_px: 176        # px, image width the pixel figures below refer to
min_area_px: 12                # px, default area filter (a 3x3 opening leaves >= 9 px)
merge_gap_px: 3                # px, default merge gap between parts' boxes
too_close_area_px: 3000        # px, a player object this large: stop (about 0.3 m)

templates:
  orange:    {y: [55, 210], u: [40, 97], v: [165, 235], min_area_px: 9}   # ball
  pink:      {y: [55, 200], u: [127, 145], v: [150, 215]}                 # beacons
  yellow:    {y: [75, 230], u: [35, 97], v: [132, 163]}                   # beacons, goal
  blue:      {y: [40, 125], u: [148, 200], v: [60, 108]}                  # beacons, goal
  green:     {y: [40, 130], u: [114, 127], v: [45, 100]}                  # beacons (lit carpet has U <= 112)
  dark-blue: {y: [5, 40], u: [136, 180], v: [110, 130], merge_gap_px: 6}  # blue team
  red:       {y: [25, 100], u: [99, 124], v: [165, 255], merge_gap_px: 6} # red team
  white:     {y: [100, 255], u: [120, 136], v: [120, 136], min_area_px: 40, merge_gap_px: 6}  # walls

beacon:
  max_gap_px: 4                # px, empty rows allowed between the two bands
  min_overlap: 0.5             # 1, horizontal overlap / narrower band width
  max_area_ratio: 4.0          # 1, larger band area / smaller

# [feature, metres]; pinhole figures at 176 px and 52 deg (f = 180.4 px), interpolated in
# log-log, extended as a power law beyond the ends
distance:
  ball_area:   [[18, 3.0], [41, 2.0], [73, 1.5], [164, 1.0], [291, 0.75], [654, 0.5], [1818, 0.3], [4090, 0.2], [7272, 0.15]]
  beacon_area: [[41, 4.0], [72, 3.0], [163, 2.0], [289, 1.5], [651, 1.0], [1157, 0.75], [2604, 0.5], [7234, 0.3]]
  goal_height: [[7, 3.0], [11, 2.0], [14, 1.5], [22, 1.0], [29, 0.75], [43, 0.5], [72, 0.3]]
