# examples/external_robot: a short match in which robot/red/3 is a program of its own
# (docs/your-team.md, step c): red 1 plays the project's learning program, blue 1 the fixed
# model; the launcher starts everything but red/3 (--external red/3), and the simulator
# waits for it up to start_timeout_s.
name: external_robot
duration: 10
halves: 1
log: logs/external_robot.db
teams:
  red:
    numbers: [1, 3]
    program: learning
    rules: deploy/rules/red.yaml
  blue:
    numbers: [1]
    program: fixed
timing:
  start_timeout_s: 60  # s wall: time to start the external robot
