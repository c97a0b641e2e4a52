# Vision calibration for deploy/fields/default.yaml (overhead lighting), fitted by quadsoccer-calibrate. Format: services/robot/vision/calibration.hpp.
# Made with (from the project folder):
#   ./quadsoccer calibrate --field deploy/fields/default.yaml --frames 1500 --seed 1 --false-cost-for orange=8 --out deploy/calibration/overhead.yaml --overlays docs/img/calibration/overhead --overlay-frames 2
# fitted: seed 1, frames 1500, robot deploy/robots/quadruped.yaml
# Frames: random match situations rendered by sim/render with label images (tools/vision_eval/dataset.hpp).
# Templates: per colour the box maximising own pixels - 3.00 (orange 8) x other classes' pixels inside,
# started from the 0.2..99.8 % quantiles (eval/fit.hpp). Training pixels, own inside / own, others inside:
#   orange     94.86 % of 778748 px, 1597 px of others
#             (yellow 120, red 1477)
#   pink      100.00 % of 169898 px, 0 px of others
#   yellow     99.99 % of 307480 px, 10 px of others
#             (orange 10)
#   blue       99.63 % of 308174 px, 961 px of others
#             (dark-blue 961)
#   green     100.00 % of 98504 px, 0 px of others
#   dark-blue  99.45 % of 292214 px, 966 px of others
#             (blue 950, background 16)
#   red        94.60 % of 314014 px, 678 px of others
#             (orange 652, pink 26)
#   white     100.00 % of 2896270 px, 0 px of others
# Tables: median true horizontal distance per equal-count bin of the pipeline's feature
# (whole balls: 397, whole beacons: 644, goals: 473 samples), ends extended along the fitted power law.
# Area filter, merge gaps, beacon pairing and too-close area from the built-in default.
name: overhead
reference_width_px: 176        # px, image width the pixel figures below refer to
min_area_px: 12                # px, default area filter
merge_gap_px: 3                # px, default merge gap between parts' boxes
too_close_area_px: 3000        # px, a player object this large: stop

templates:                     # inclusive YUV levels (OpenCV COLOR_BGR2YUV)
  orange:    {y: [46, 157], u: [58, 107], v: [156, 221], min_area_px: 9}
  pink:      {y: [48, 147], u: [122, 141], v: [146, 191]}
  yellow:    {y: [64, 191], u: [50, 107], v: [130, 159]}
  blue:      {y: [32, 101], u: [140, 187], v: [70, 111]}
  green:     {y: [34, 79], u: [112, 131], v: [74, 109]}
  dark-blue: {y: [6, 39], u: [136, 171], v: [112, 131], merge_gap_px: 6}
  red:       {y: [22, 85], u: [110, 125], v: [162, 241], merge_gap_px: 6}
  white:     {y: [74, 235], u: [120, 135], v: [120, 135], min_area_px: 40, merge_gap_px: 6}

beacon:
  max_gap_px: 4                # px, empty rows allowed between the two bands
  min_overlap: 0.5             # 1, horizontal overlap / narrower band width
  max_area_ratio: 4            # 1, larger band area / smaller

# [feature, metres]: horizontal distance from the camera to the object's centre
distance:
  ball_area:   [[8.5, 4.019], [34, 2.002], [63.6, 1.538], [88.5, 1.27], [153.9, 1.059], [227, 0.828], [397.4, 0.636], [804.2, 0.432], [1256.6, 0.356], [1963.5, 0.282], [3421.2, 0.198], [13684.8, 0.098]]
  beacon_area: [[20.6, 5.378], [82.5, 2.792], [102, 2.632], [123, 2.498], [144, 2.198], [177, 1.963], [228.5, 1.741], [276, 1.624], [355, 1.427], [437.5, 1.285], [799, 0.979], [3196, 0.508]]
  goal_height: [[2.3, 8.314], [9, 2.489], [10, 2.334], [12, 1.988], [13, 1.755], [15, 1.534], [19, 1.264], [22, 1.05], [29, 0.795], [47.5, 0.585], [189.9, 0.175]]
