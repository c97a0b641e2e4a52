# The paper's learning series (docs/paper.md): red's weighted rules against blue's fixed model,
# rewarded +C per ball touch and +B per goal, decaying by epsilon per 200 ms cycle; one series
# per C, each of `games` seeded games whose learned weights carry to the next.
#   ./quadsoccer experiment deploy/experiments/paper.yaml [--jobs J] [--games N] [--replicates R]
# Keys, units and ranges: ./quadsoccer experiment --keys (and docs/experiments.md).
name: paper
match: deploy/matches/default.yaml   # 3 v 3, 120 s of play, lockstep
C: [150, 120, 90]
B: 3000
epsilon: 0.003
games: 10
replicates: 1
first_seed: 1        # replicate r: seeds 1 + (r-1)*games ...
domain_first: 100    # series k on DDS domain 100 + k
jobs: 2              # series at once (2 cores)
keep_recordings: true
