# Vision calibration for deploy/fields/spotlights.yaml (spotlights lighting), fitted by quadsoccer-calibrate. Format: services/robot/vision/calibration.hpp.
# Made with (from the project folder):
#   ./quadsoccer calibrate --field deploy/fields/spotlights.yaml --frames 1500 --seed 1 --out deploy/calibration/spotlights.yaml --overlays docs/img/calibration/spotlights --overlay-frames 2
# fitted: seed 1, frames 1500, robot deploy/robots/quadruped.yaml
# Frames: random match situations rendered by sim/render with label images (services/robot/vision/eval/dataset.hpp).
# Templates: per colour the box maximising own pixels - 3.00 x other classes' pixels inside,
# started from the 0.2..99.8 % quantiles (eval/fit.hpp). Training pixels, own inside / own, others inside:
#   orange     73.17 % of 778748 px, 6230 px of others
#             (yellow 1338, red 4892)
#   pink      100.00 % of 169898 px, 0 px of others
#   yellow     95.97 % of 307480 px, 4131 px of others
#             (orange 4131)
#   blue       99.73 % of 308174 px, 126 px of others
#             (dark-blue 126)
#   green      27.10 % of 98504 px, 316 px of others
#             (background 316)
#   dark-blue  96.84 % of 292214 px, 988 px of others
#             (blue 268, background 720)
#   red        83.41 % of 314014 px, 758 px of others
#             (orange 754, pink 4)
#   white      99.73 % of 2896270 px, 28 px of others
#             (orange 28)
# Tables: median true horizontal distance per equal-count bin of the pipeline's feature
# (whole balls: 377, whole beacons: 455, goals: 470 samples), ends extended along the fitted power law.
# Area filter, merge gaps, beacon pairing and too-close area from the built-in default.
name: spotlights
reference_width_px: 176        # px, image width the pixel figures below refer to
min_area_px: 12                # px, default area filter
merge_gap_px: 3                # px, default merge gap between parts' boxes
too_close_area_px: 3000        # px, a player object this large: stop

templates:                     # inclusive YUV levels (OpenCV COLOR_BGR2YUV)
  orange:    {y: [26, 255], u: [62, 103], v: [160, 223], min_area_px: 9}
  pink:      {y: [64, 183], u: [122, 145], v: [154, 203]}
  yellow:    {y: [50, 231], u: [40, 89], v: [132, 159]}
  blue:      {y: [36, 171], u: [140, 197], v: [64, 109]}
  green:     {y: [56, 125], u: [120, 129], v: [60, 77]}
  dark-blue: {y: [0, 37], u: [138, 175], v: [108, 129], merge_gap_px: 6}
  red:       {y: [12, 87], u: [102, 125], v: [176, 247], merge_gap_px: 6}
  white:     {y: [84, 239], u: [116, 139], v: [116, 139], min_area_px: 40, merge_gap_px: 6}

beacon:
  max_gap_px: 4                # px, empty rows allowed between the two bands
  min_overlap: 0.5             # 1, horizontal overlap / narrower band width
  max_area_ratio: 4            # 1, larger band area / smaller

# [feature, metres]: horizontal distance from the camera to the object's centre
distance:
  ball_area:   [[7.1, 3.159], [28.3, 1.657], [63.6, 1.42], [113.1, 1.204], [153.9, 0.961], [254.5, 0.797], [571.8, 0.539], [907.9, 0.423], [1256.6, 0.343], [1963.5, 0.274], [3524.9, 0.194], [14099.5, 0.102]]
  beacon_area: [[19.3, 5.375], [77, 2.851], [88, 2.652], [104, 2.592], [119, 2.509], [136, 2.332], [152, 2.096], [186, 1.933], [235.5, 1.725], [323, 1.51], [471, 1.231], [1884, 0.653]]
  goal_height: [[2.3, 8.213], [9, 2.474], [10, 2.33], [12, 1.957], [13, 1.725], [15, 1.532], [19, 1.247], [22, 1.02], [29, 0.795], [49, 0.601], [196, 0.181]]
