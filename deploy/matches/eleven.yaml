# 11 v 11 on the field scaled for it (deploy/fields/eleven.yaml): red (learning rules) against
# blue (fixed four-point model), lockstep. Otherwise as default.yaml. Times are simulated seconds.
name: eleven
duration: 120          # s, whole match (two halves of 60 s)
halves: 2
seed: 1
mode: lockstep         # lockstep | realtime
domain: 7              # DDS domain id (0..230); give concurrent matches different ids
log: logs/eleven.db   # SQLite recording by the monitor; "" for none
field: deploy/fields/eleven.yaml
robot_model: deploy/robots/quadruped.yaml
calibration: auto      # vision calibration: auto = deploy/calibration/<field's lighting.kind>.yaml
                       # (fitted by ./quadsoccer calibrate); a file; or "" for the built-in draft
teams:
  red:
    numbers: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]
    program: learning
    rules: deploy/rules/red.yaml
  blue:
    numbers: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]
    program: fixed
timing:
  tick: 0.01           # s, control period: sensors out, joint commands in
  physics_step: 0.005  # s, two ODE steps per tick (docs/physics.md)
  tick_deadline: 10    # s wall, how long a lockstep tick waits for a live robot's command; only a
                       # hung process meets it (a dead or stopped one is not waited for once its
                       # DDS lease of 1 s runs out), and a missed tick makes the match unreproducible
  join_timeout: 60     # s wall, how long a simulator started by hand waits for every robot
  start_timeout_s: 10  # s wall, under ./quadsoccer match: every process ready by then, or exit 2
camera:
  rate: 15             # frames/s per robot
  width: 176           # px
  height: 144          # px
referee:
  ball_stuck_s: 15     # s untouched before the ball is dropped at a neutral spot
  fallen_reset_s: 0    # s lying before the referee puts a robot back; 0 = never
  lost_after_s: 2      # s without commands before a robot is reported lost (lockstep: simulated
                       # s, i.e. 200 missed ticks; real time: wall s)
monitor:
  camera_every: 15     # record every 15th camera frame per robot (1 per second)
learning:
  C: 120               # weight added to the selected rule on a ball touch
  B: 3000              # weight added on a goal
  epsilon: 0.003       # decay per 200 ms cycle of rules that did not fire
  weights_dir: ""      # "" = every match starts from the rule file's weights; a folder
                       # (e.g. --weights-dir logs/weights) loads them at the start and saves
                       # them at the end, so a series goes on learning
