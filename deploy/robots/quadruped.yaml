# The quadruped of docs/paper.md (an approximation of LRP's 1998 prototype).
# Frames: trunk frame at the centre of the trunk box, x forward, y left, z up.
# Joint conventions: common/model/robot_model.hpp. SI units throughout.
name: quadruped                # identifier used in logs

trunk:
  length: 0.13                 # m, along x
  width: 0.10                  # m, along y
  height: 0.06                 # m, along z
  mass: 0.75                   # kg

head:
  neck_position: [0.075, 0.0, 0.035]  # m, trunk frame; the pan and tilt axes meet here
  length: 0.06                 # m, head box along the head's x
  width: 0.05                  # m, along the head's y
  height: 0.05                 # m, along the head's z
  mass: 0.15                   # kg
  camera_offset: [0.035, 0.0, 0.01]   # m, camera position in the head frame (front face)
  pan:                         # about the trunk z axis, positive to the left
    lower: -1.6                # rad
    upper: 1.6                 # rad
    max_torque: 0.5            # N m
    max_speed: 6.0             # rad/s
  tilt:                        # about the panned y axis, positive up
    lower: -1.2                # rad
    upper: 0.5                 # rad
    max_torque: 0.5            # N m
    max_speed: 6.0             # rad/s

legs:
  hip_x: 0.055                 # m, |x| of the hips in the trunk frame
  hip_y: 0.05                  # m, |y| of the hips
  hip_z: -0.02                 # m, z of the hips
  thigh_length: 0.065          # m, hip to knee
  shin_length: 0.07            # m, knee to the paw sphere's centre
  limb_radius: 0.008           # m, capsule radius of thigh and shin
  paw_radius: 0.01             # m, paw sphere
  thigh_mass: 0.06             # kg
  shin_mass: 0.04              # kg, paw included
  rotator:                     # shoulder rotator (pitch), positive swings the paw forward
    lower: -2.1                # rad
    upper: 2.1                 # rad
    max_torque: 1.2            # N m
    max_speed: 6.0             # rad/s
  elevator:                    # shoulder elevator (roll), positive swings the paw outward
    lower: -0.4                # rad
    upper: 1.6                 # rad
    max_torque: 1.2            # N m
    max_speed: 6.0             # rad/s
  knee:                        # knee (pitch), positive swings the paw forward
    lower: -2.3                # rad
    upper: 1.0                 # rad
    max_torque: 1.2            # N m
    max_speed: 6.0             # rad/s
  stand_pose: [0.7, 0.0, -1.4] # rad, rotator, elevator, knee; the same for every leg

servo:
  gain: 60.0                   # 1/s, commanded joint speed = gain * (target - angle), clamped to max_speed
