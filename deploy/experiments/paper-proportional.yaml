# The paper's learning series (paper.yaml) with red's rules drawn in proportion to their
# weights rather than the highest weight taken: under that draw C changes the odds of every
# selection, so the three series play different games (docs/strategy.md, "Selection policy").
#   ./quadsoccer experiment deploy/experiments/paper-proportional.yaml [--jobs J] [--games N]
name: paper-proportional
match: deploy/matches/default.yaml   # 3 v 3, 120 s of play, lockstep
C: [150, 120, 90]
B: 3000
epsilon: 0.003
games: 10
replicates: 1
first_seed: 1        # the same seeds as paper.yaml: the games differ by the selection only
domain_first: 100    # series k on DDS domain 100 + k
jobs: 2              # series at once (2 cores)
keep_recordings: true
selection: proportional
