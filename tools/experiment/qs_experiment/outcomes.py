"""The paper's reported outcomes (docs/paper.md) side by side with what a
results file measured: for each outcome a measure per series (one replicate), its mean over
replicates with a 95 % interval, the criterion that counts as reproduced, and where it is
not, by how much and the measured cause. Rule-based outcomes name rules of
deploy/rules/red.yaml. Reads the report's Data; writes nothing itself."""

import math


def _keys(d, C, r, part="all"):
    games = sorted(g for (c, rr, g) in d.by if c == C and rr == r)
    third = max(1, len(games) // 3)
    if part == "early":
        games = games[:third]
    elif part == "later":
        games = games[third:] or games[-1:]
    return [(C, r, g) for g in games]


def _win_share(team, part):
    def f(d, C, r):
        keys = _keys(d, C, r, part)
        return 100.0 * sum(d.by[k]["winner"] == team for k in keys) / len(keys)
    return f


def _role_share(*roles):
    def f(d, C, r):
        keys = _keys(d, C, r)
        return 100.0 * sum(d.shares[k].get(role, 0.0) for k in keys for role in roles) / len(keys)
    return f


def _goals_per_game(d, C, r):
    keys = _keys(d, C, r)
    return sum(d.by[k]["score_red"] + d.by[k]["score_blue"] for k in keys) / len(keys)


def _goal_diff(d, C, r):
    keys = _keys(d, C, r)
    return sum(d.by[k]["score_red"] - d.by[k]["score_blue"] for k in keys) / len(keys)


def _rule_rank(rule):
    def f(d, C, r):
        last = _keys(d, C, r)[-1]
        w = {name: sum(v) / len(v) for name, v in d.weights[last].items() if v}
        order = sorted(w, key=lambda n: -w[n])
        return float(order.index(rule) + 1) if rule in order else float("nan")
    return f


def _role_rank(role):
    def f(d, C, r):
        keys = _keys(d, C, r)
        total = {}
        for k in keys:
            for name, s in d.shares[k].items():
                total[name] = total.get(name, 0.0) + s
        order = sorted(total, key=lambda n: -total[n])
        return float(order.index(role) + 1) if role in order else float("nan")
    return f


# (C, reported, what is measured, unit, measure, criterion text, criterion, kind of cause)
OUTCOMES = [
    (150, "early games won by blue", "blue's wins in the first third of the games", "%",
     _win_share("blue", "early"), "> 50 %", lambda v: v > 50, "wins"),
    (150, "red picks \"go to the ball and kick\" more than 90 % of the time", "red's play time as go_to_ball", "%",
     _role_share("go_to_ball"), "> 90 %", lambda v: v > 90, "role"),
    (150, "few goals", "goals per game, both teams", " goals", _goals_per_game, "between 0.1 and 2",
     lambda v: 0.1 <= v <= 2, "goals"),
    (120, "later games mostly won by red", "red's wins after the first third of the games", "%",
     _win_share("red", "later"), "> 50 %", lambda v: v > 50, "wins"),
    (120, "kicker often chosen", "red's play time as kicker", "%", _role_share("kicker"), ">= 20 %",
     lambda v: v >= 20, "role"),
    (120, "combinations such as intercept then go to the ball",
     "red's play time as intercept plus go_to_ball (the order is not measured)", "%",
     _role_share("intercept", "go_to_ball"), ">= 10 %", lambda v: v >= 10, "role"),
    (90, "clear red domination", "goal difference red - blue per game", " goals", _goal_diff, ">= 1",
     lambda v: v >= 1, "wins"),
    (90, "interceptor chosen most when the robot and a partner are near the ball",
     "rank of support_partner_near_ball (partner closest and near, ball near -> interceptor) among red's rules "
     "by weight after the last game", "", _rule_rank("support_partner_near_ball"), "rank <= 3",
     lambda v: v <= 3, "rank"),
    (90, "kicker chosen when no opponent is near",
     "rank of closest_free_kicker (closest, no opponent within 0.5 m -> kicker) among red's rules by weight "
     "after the last game", "", _rule_rank("closest_free_kicker"), "rank <= 3", lambda v: v <= 3, "rank"),
]


def _facts(d, C):
    """What the games at this C did, for the cause column."""
    keys = [k for k in d.by if k[0] == C]
    shares = {}
    for k in keys:
        for role, s in d.shares[k].items():
            shares[role] = shares.get(role, 0.0) + s / len(keys)
    top_role = max(shares, key=shares.get) if shares else "none"
    return {"games": len(keys), "draws": sum(d.by[k]["winner"] == "draw" for k in keys),
            "red_goals": sum(d.by[k]["score_red"] for k in keys), "blue_goals": sum(d.by[k]["score_blue"] for k in keys),
            "red_touches": sum(d.touches[k]["red"] for k in keys) / len(keys),
            "blue_touches": sum(d.touches[k]["blue"] for k in keys) / len(keys),
            "top_role": top_role, "shares": shares, "top_rules": d.top_rules(C, 2)}


def _plural(n, word):
    return f"{n} {word}" + ("" if n == 1 else "s")


def _cause(d, C, kind, unit, v, crit_text):
    f = _facts(d, C)
    gap = f"measured {v:.2f}{unit}, criterion {crit_text}. " if unit == " goals" else f"measured {v:.1f}{unit}, criterion {crit_text}. "
    goals = (f"{f['draws']} of {f['games']} games drawn; {_plural(f['red_goals'], 'goal')} by red, "
             f"{f['blue_goals']} by blue; red {f['red_touches']:.0f}, blue {f['blue_touches']:.0f} touches per game")
    if kind == "wins":
        return gap + goals + (": the play almost never scores, so the goal reward B hardly fires and the weights "
                              "learn from touches (C) alone.")
    if kind == "role":
        both = 100 * (f["shares"].get("go_to_ball", 0) + f["shares"].get("kicker", 0))
        return (gap + f"Red's most played role is {f['top_role']} ({100 * f['shares'][f['top_role']]:.0f} %); "
                f"go_to_ball and kicker together {both:.0f} %; top rules {', '.join(f['top_rules'])}.")
    if kind == "rank":
        return (gap + f"Red's top rules after the last game: {', '.join(f['top_rules'])}; a rule gains only when "
                "the robot touches the ball while it is selected and decays otherwise.")
    return gap + goals + "."


def section(d) -> list:
    from .report import fmt, mean_ci
    lines = ["## The paper's outcomes side by side", "",
             "Each outcome is measured per series, then averaged over the replicates (± 95 % interval when there "
             "are several); early games: the first third of a series, later games: the rest.", "",
             "| C | the paper reports | measured | criterion | value | reproduced | by how much, and the measured cause |",
             "|---|---|---|---|---|---|---|"]
    for C, reported, what, unit, measure, crit_text, crit, kind in OUTCOMES:
        if C not in d.Cs:
            lines.append(f"| {C} | {reported} | {what} | {crit_text} | not run | - | no series at C = {C} |")
            continue
        m, h = mean_ci([measure(d, C, r) for r in d.replicates if (C, r, 1) in d.by])
        if math.isnan(m):
            lines.append(f"| {C} | {reported} | {what} | {crit_text} | n/a | no | not measurable in these rules |")
            continue
        ok = crit(m)
        why = "" if ok else _cause(d, C, kind, unit, m, crit_text)
        digits = 2 if unit == " goals" else 1
        lines.append(f"| {C} | {reported} | {what} | {crit_text} | {fmt(m, h, digits, unit)} | {'yes' if ok else 'no'} | "
                     f"{why} |")
    return lines + [""]
