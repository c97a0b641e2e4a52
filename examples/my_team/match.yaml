# examples/my_team: the default match with the red team playing the team library my_team
# (its role `sweeper`, its predicate `ball_in_opponent_third`) through
# examples/my_team/rules.yaml.
#   ./quadsoccer match --config examples/my_team/match.yaml
# Every key not given here keeps its default (docs/config.md).
name: my_team
duration: 20         # s
log: logs/my_team.db
teams:
  red:
    numbers: [1, 2, 3]
    program: learning
    rules: examples/my_team/rules.yaml
    library: my_team   # lib my_team.so: build/lib/quadsoccer/teams, or a folder in QS_TEAM_PATH
  blue:
    numbers: [1, 2, 3]
    program: fixed
