# Vision calibration for deploy/fields/default.yaml (overhead lighting), fitted by quadsoccer-calibrate. Format: services/robot/vision/calibration.hpp.
# Made with (from the project folder):
#   ./quadsoccer calibrate --field deploy/fields/default.yaml --frames 1500 --seed 1 --false-cost-for orange=8 --out deploy/calibration/overhead.yaml --overlays docs/img/calibration/overhead --overlay-frames 2
# fitted: seed 1, frames 1500, robot deploy/robots/quadruped.yaml
# Frames: random match situations rendered by sim/render with label images (services/robot/vision/eval/dataset.hpp).
# Templates: per colour the box maximising own pixels - 3.00 (orange 8) x other classes' pixels inside,
# started from the 0.2..99.8 % quantiles (eval/fit.hpp). Training pixels, own inside / own, others inside:
#   orange     95.01 % of 778748 px, 1659 px of others
#             (yellow 170, red 1489)
#   pink      100.00 % of 169898 px, 0 px of others
#   yellow     99.99 % of 307480 px, 9 px of others
#             (orange 9)
#   blue       99.59 % of 308174 px, 909 px of others
#             (dark-blue 909)
#   green     100.00 % of 98504 px, 0 px of others
#   dark-blue  99.41 % of 292214 px, 1189 px of others
#             (blue 1150, background 39)
#   red        94.54 % of 314014 px, 1070 px of others
#             (orange 1034, pink 36)
#   white     100.00 % of 2896270 px, 0 px of others
# Tables: median true horizontal distance per equal-count bin of the pipeline's feature
# (whole balls: 397, whole beacons: 645, goals: 473 samples), ends extended along the fitted power law.
# Area filter, merge gaps, beacon pairing and too-close area from the built-in default.
name: overhead
reference_width_px: 176        # px, image width the pixel figures below refer to
min_area_px: 12                # px, default area filter
merge_gap_px: 3                # px, default merge gap between parts' boxes
too_close_area_px: 3000        # px, a player object this large: stop

templates:                     # inclusive YUV levels (OpenCV COLOR_BGR2YUV)
  orange:    {y: [44, 157], u: [58, 107], v: [156, 221], min_area_px: 9}
  pink:      {y: [46, 151], u: [124, 141], v: [146, 189]}
  yellow:    {y: [64, 191], u: [50, 107], v: [132, 159]}
  blue:      {y: [30, 101], u: [142, 187], v: [70, 111]}
  green:     {y: [34, 79], u: [112, 131], v: [68, 107]}
  dark-blue: {y: [4, 39], u: [136, 171], v: [112, 131], merge_gap_px: 6}
  red:       {y: [22, 85], u: [110, 125], v: [162, 241], merge_gap_px: 6}
  white:     {y: [76, 235], u: [120, 135], v: [120, 135], min_area_px: 40, merge_gap_px: 6}

beacon:
  max_gap_px: 4                # px, empty rows allowed between the two bands
  min_overlap: 0.5             # 1, horizontal overlap / narrower band width
  max_area_ratio: 4            # 1, larger band area / smaller

# [feature, metres]: horizontal distance from the camera to the object's centre
distance:
  ball_area:   [[8.3, 4.032], [33, 2.002], [63.6, 1.539], [88.9, 1.278], [153.9, 1.059], [227, 0.828], [380.1, 0.636], [804.2, 0.432], [1256.6, 0.356], [1885.7, 0.282], [3421.2, 0.198], [13684.8, 0.098]]
  beacon_area: [[20.6, 5.315], [82.5, 2.758], [102, 2.633], [124, 2.5], [146, 2.197], [178, 1.962], [229, 1.749], [273.5, 1.624], [358, 1.427], [434.5, 1.285], [787, 0.979], [3148, 0.508]]
  goal_height: [[2.3, 8.255], [9, 2.478], [10, 2.337], [12, 1.984], [13, 1.723], [15, 1.534], [19, 1.254], [22, 1.02], [29, 0.795], [47.5, 0.602], [189.9, 0.181]]
