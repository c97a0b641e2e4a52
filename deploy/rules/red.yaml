# The red team's weighted rules (docs/paper.md): IF condition THEN role. Every weight starts at
# initial_weight and learns during play (C per ball touch, B per goal, decay epsilon per
# 200 ms cycle for the rules that did not fire; C, B, epsilon come from the match file).
# Selection: the triggered rule with the highest weight; equal weights go to the rule
# written first, so the order below is the priority before anything is learned
# (`selection: proportional` draws a triggered rule in proportion to its weight instead).
# Predicates, intervals (m) and roles: docs/strategy.md.
initial_weight: 500      # as in the paper
default_role: search     # when no rule triggers
fire: selected           # a cycle's selected rule is the one that fired; the others decay

rules:
  # the ball at my feet
  - name: shoot_when_goal_in_view
    if: [see_ball, {ball_distance: [0, 0.35]}, see_opponent_goal]
    then: kicker
  - name: play_ball_at_feet
    if: [see_ball, {ball_distance: [0, 0.3]}]
    then: go_to_ball
  - name: clear_ball_near_own_goal
    if: [see_ball, see_own_goal, in_own_half, {ball_distance: [0, 0.5]}]
    then: defender

  # I am the closest
  - name: closest_free_kicker
    if: [closest_to_ball, {not: {opponent_distance: [0, 0.5]}}]
    then: kicker
  - name: closest_go_to_ball
    if: [closest_to_ball, {ball_distance: [0, 1.0]}]
    then: go_to_ball
  - name: closest_attack
    if: [closest_to_ball, in_opponent_half]
    then: kicker
  - name: closest_defend
    if: [closest_to_ball, in_own_half]
    then: defender

  # an opponent has the ball
  - name: contest_opponent_at_ball
    if: [opponent_closest, {ball_distance: [0, 0.6]}]
    then: intercept
  - name: block_opponent_in_our_half
    if: [opponent_closest, in_own_half, {opponent_distance: [0, 0.8]}]
    then: defender
  - name: shadow_opponent_carrier
    if: [opponent_closest, {ball_distance: [0.6, 1.6]}]
    then: interceptor
  - name: guard_goal_against_carrier
    if: [opponent_closest, see_own_goal, {not: {ball_distance: [0, 0.5]}}]
    then: goalie
  - name: duel_close_opponent
    if: [see_opponent, {opponent_distance: [0, 0.3]}, {ball_distance: [0, 0.5]}]
    then: intercept

  # a partner has the ball
  - name: support_partner_near_ball
    if: [partner_closest, {partner_distance: [0, 0.6]}, {ball_distance: [0, 0.8]}]
    then: interceptor
  - name: support_partner_attacking
    if: [partner_closest, in_opponent_half]
    then: interceptor
  - name: back_up_partner_in_our_half
    if: [partner_closest, in_own_half, {not: {ball_distance: [0, 0.5]}}]
    then: interceptor
  - name: leave_far_ball_to_partner
    if: [partner_closest, {ball_distance: [1.0, .inf]}]
    then: withdraw

  # the ball is away or stale
  - name: chase_ball_in_view
    if: [see_ball, {ball_distance: [0.3, 1.2]}, {not: partner_closest}]
    then: go_to_ball
  - name: keep_goal_when_ball_far
    if: [in_own_half, see_own_goal, {ball_distance: [1.2, .inf]}]
    then: goalie
  - name: chase_far_ball_in_view
    if: [see_ball, {ball_distance: [1.2, .inf]}, {not: partner_closest}]
    then: go_to_ball
  - name: look_for_remembered_ball
    if: [{not: see_ball}, {ball_distance: [1.2, .inf]}]
    then: search
  - name: look_for_lost_ball
    if: {not: {ball_distance: [0, .inf]}}
    then: search
  - name: withdraw_when_lost_in_own_half
    if: [in_own_half, {not: {ball_distance: [0, .inf]}}, {not: see_opponent}]
    then: withdraw
