# Vision calibration for deploy/fields/spotlights.yaml (spotlights lighting), fitted by quadsoccer-calibrate. Format: services/robot/vision/calibration.hpp.
# Made with (from the project folder):
#   ./quadsoccer calibrate --field deploy/fields/spotlights.yaml --frames 1500 --seed 1 --out deploy/calibration/spotlights.yaml --overlays docs/img/calibration/spotlights --overlay-frames 2
# fitted: seed 1, frames 1500, robot deploy/robots/quadruped.yaml
# Frames: random match situations rendered by sim/render with label images (tools/vision_eval/dataset.hpp).
# Templates: per colour the box maximising own pixels - 3.00 x other classes' pixels inside,
# started from the 0.2..99.8 % quantiles (eval/fit.hpp). Training pixels, own inside / own, others inside:
#   orange     73.16 % of 778748 px, 6196 px of others
#             (yellow 1528, red 4668)
#   pink      100.00 % of 169898 px, 1 px of others
#             (red 1)
#   yellow     96.55 % of 307480 px, 4866 px of others
#             (orange 4866)
#   blue       99.76 % of 308174 px, 164 px of others
#             (dark-blue 164)
#   green      27.57 % of 98504 px, 341 px of others
#             (background 341)
#   dark-blue  96.87 % of 292214 px, 898 px of others
#             (blue 279, background 619)
#   red        83.35 % of 314014 px, 746 px of others
#             (orange 742, pink 4)
#   white      99.73 % of 2896270 px, 34 px of others
#             (orange 34)
# Tables: median true horizontal distance per equal-count bin of the pipeline's feature
# (whole balls: 377, whole beacons: 455, goals: 471 samples), ends extended along the fitted power law.
# Area filter, merge gaps, beacon pairing and too-close area from the built-in default.
name: spotlights
reference_width_px: 176        # px, image width the pixel figures below refer to
min_area_px: 12                # px, default area filter
merge_gap_px: 3                # px, default merge gap between parts' boxes
too_close_area_px: 3000        # px, a player object this large: stop

templates:                     # inclusive YUV levels (OpenCV COLOR_BGR2YUV)
  orange:    {y: [32, 255], u: [62, 103], v: [160, 223], min_area_px: 9}
  pink:      {y: [60, 183], u: [122, 145], v: [154, 207]}
  yellow:    {y: [50, 229], u: [38, 91], v: [132, 159]}
  blue:      {y: [36, 171], u: [140, 197], v: [64, 109]}
  green:     {y: [56, 125], u: [120, 129], v: [62, 77]}
  dark-blue: {y: [0, 37], u: [138, 175], v: [108, 129], merge_gap_px: 6}
  red:       {y: [12, 87], u: [102, 125], v: [176, 247], merge_gap_px: 6}
  white:     {y: [84, 239], u: [116, 139], v: [116, 139], min_area_px: 40, merge_gap_px: 6}

beacon:
  max_gap_px: 4                # px, empty rows allowed between the two bands
  min_overlap: 0.5             # 1, horizontal overlap / narrower band width
  max_area_ratio: 4            # 1, larger band area / smaller

# [feature, metres]: horizontal distance from the camera to the object's centre
distance:
  ball_area:   [[7.1, 3.202], [28.3, 1.694], [56.5, 1.42], [113.1, 1.204], [153.9, 0.964], [254.5, 0.781], [615.8, 0.539], [907.9, 0.423], [1256.6, 0.343], [1963.5, 0.274], [3524.9, 0.194], [14099.5, 0.103]]
  beacon_area: [[19, 5.366], [76, 2.851], [88, 2.65], [102, 2.592], [119, 2.509], [136, 2.309], [153, 2.103], [186, 1.922], [236.5, 1.725], [323, 1.51], [472, 1.231], [1888, 0.654]]
  goal_height: [[2.2, 7.948], [8.9, 2.404], [10, 2.24], [12, 1.973], [13, 1.725], [15, 1.532], [19, 1.26], [22, 1.02], [29, 0.788], [47, 0.602], [188, 0.182]]
