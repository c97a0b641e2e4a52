# The Sony legged field of RoboCup-98, approximated (docs/paper.md: the exact 1998 figures
# are not documented). Field frame: origin at the centre spot, x toward the blue goal,
# y to the left seen from the red (yellow-goal) side, z up. SI units; colours RGB 0..255.
name: legged-1998                       # identifier used in logs

carpet:
  length: 2.8                  # m, along x, goal line to goal line
  width: 1.8                   # m, along y
  friction: 0.8                # Coulomb friction coefficient of paws and ball on the carpet

walls:
  height: 0.10                 # m, white walls all round
  thickness: 0.02              # m

goals:                         # yellow at x = -length/2 (red defends it), blue at +length/2
  width: 0.6                   # m, mouth along y, centred on the short wall
  depth: 0.2                   # m, behind the goal line
  height: 0.12                 # m, of the goal's back and side walls

beacons:                       # cylinders: a pink band above or below a coloured band
  radius: 0.05                 # m
  band_height: 0.1             # m, each of the two bands
  base_height: 0.1             # m, the bottom band starts this high above the carpet
  list:                        # x, y in m (field frame), just outside the walls
    - {id: 1, name: pink-yellow, x: -1.47, y: 0.97, top: pink, bottom: yellow}
    - {id: 2, name: yellow-pink, x: -1.47, y: -0.97, top: yellow, bottom: pink}
    - {id: 3, name: pink-green, x: 0.0, y: 0.97, top: pink, bottom: green}
    - {id: 4, name: green-pink, x: 0.0, y: -0.97, top: green, bottom: pink}
    - {id: 5, name: pink-blue, x: 1.47, y: 0.97, top: pink, bottom: blue}
    - {id: 6, name: blue-pink, x: 1.47, y: -0.97, top: blue, bottom: pink}

ball:
  radius: 0.04                 # m (8 cm diameter)
  mass: 0.05                   # kg, light
  rolling_friction: 0.02       # 1, rolling resistance: deceleration on the carpet = this * g
  restitution: 0.6             # 1, outgoing / incoming normal speed off walls and robots

neutral_spots:                 # where the referee drops a ball nobody played for ball_stuck_s: the free
                               # one nearest where it lay, of the centre spot and (+-x, +-y)
  x: 0.7                       # m, from the halfway line (a quarter of the length); x = y = 0: centre only
  y: 0.45                      # m, from the long axis (a quarter of the width)

lighting:
  kind: overhead               # one light above the centre spot: no strong shadows or highlights
  ambient: 0.35                # 1, fraction of full brightness with no direct light
  specular: 0.0                # 1, strength of highlights (0..1)
  noise_sigma: 2.0             # camera noise, standard deviation in 8-bit levels
  lights:
    - position: [0.0, 0.0, 2.5]  # m, field frame
      intensity: 1.0             # 1, relative
colours:                       # RGB 0..255 (linear reflectance x 255)
  carpet: [40, 140, 60]
  wall: [235, 235, 235]
  pink: [240, 110, 170]
  yellow: [235, 215, 40]
  blue: [40, 110, 220]
  green: [30, 170, 90]
  orange: [250, 120, 20]       # ball
  red: [210, 30, 30]           # red team uniform
  dark-blue: [20, 30, 110]     # blue team uniform
