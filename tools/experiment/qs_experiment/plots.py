"""The report's plots (matplotlib, Agg backend, PNG at 110 dpi): goal difference per game for
every C on one chart, red's role shares per game (one panel per C), the weights of red's top
rules over the games (one panel per C). With several replicates: means with a shaded 95 %
interval. Reads the report's Data; writes three PNGs into the image folder."""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = ["tab:red", "tab:green", "tab:blue", "tab:purple", "tab:orange", "tab:brown"]


def _band(ax, xs, stats, colour, label, log=False):
    m = [s[0] for s in stats]
    ax.plot(xs, m, "o-", color=colour, label=label)
    if any(s[1] is not None for s in stats):
        # on a log axis an interval reaching below zero is cut at a tenth of the mean
        lo = [max(s[0] - (s[1] or 0), 0.1 * s[0]) if log else s[0] - (s[1] or 0) for s in stats]
        hi = [s[0] + (s[1] or 0) for s in stats]
        ax.fill_between(xs, lo, hi, color=colour, alpha=0.12)


def goal_difference(d, path):
    from .report import goal_diff
    fig, ax = plt.subplots(figsize=(7, 4))
    for i, C in enumerate(d.Cs):
        games = d.games_of(C)
        shift = 0.08 * (i - (len(d.Cs) - 1) / 2)  # side by side, so that equal values stay visible
        _band(ax, [g + shift for g in games], [d.across(C, g, lambda k: goal_diff(d, k)) for g in games],
              COLOURS[i % len(COLOURS)], f"C = {C:g}")
    ax.axhline(0, color="grey", lw=0.8)
    ax.set_xlabel("game in the series")
    ax.set_ylabel("goal difference red − blue (goals)")
    ax.set_title("Goal difference per game" + (" (mean, 95 % interval)" if len(d.replicates) > 1 else ""))
    ax.xaxis.get_major_locator().set_params(integer=True)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def role_shares(d, path):
    roles = d.roles()
    fig, axes = plt.subplots(1, len(d.Cs), figsize=(4 * len(d.Cs) + 1.5, 3.8), sharey=True, squeeze=False)
    cmap = plt.get_cmap("tab10")
    for ax, C in zip(axes[0], d.Cs):
        games = d.games_of(C)
        bottom = [0.0] * len(games)
        for j, role in enumerate(roles):
            h = [100 * d.across(C, g, lambda k, r=role: d.shares[k].get(r, 0.0))[0] for g in games]
            ax.bar(games, h, bottom=bottom, color=cmap(j % 10), label=role)
            bottom = [b + x for b, x in zip(bottom, h)]
        ax.set_title(f"C = {C:g}")
        ax.set_xlabel("game in the series")
        ax.xaxis.get_major_locator().set_params(integer=True)
    axes[0][0].set_ylabel("share of red's play time (%)")
    axes[0][-1].legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8)
    fig.suptitle("Red's role shares per game")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def rule_weights(d, path, top=5):
    fig, axes = plt.subplots(1, len(d.Cs), figsize=(4 * len(d.Cs) + 2.5, 3.8), sharey=True, squeeze=False)
    cmap = plt.get_cmap("tab10")
    for ax, C in zip(axes[0], d.Cs):
        games = d.games_of(C)
        for j, rule in enumerate(d.top_rules(C, top)):
            first = d.across(C, games[0], lambda k, r=rule: d.team_weight(k, r, start=True))
            stats = [first] + [d.across(C, g, lambda k, r=rule: d.team_weight(k, r)) for g in games]
            _band(ax, [0] + games, stats, cmap(j % 10), rule, log=True)
        ax.set_yscale("log")
        ax.set_title(f"C = {C:g}")
        ax.set_xlabel("after game (0 = start)")
        ax.xaxis.get_major_locator().set_params(integer=True)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel("rule weight, red mean (log scale)")
    fig.suptitle(f"Weights of red's top {top} rules over the games")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def draw(d, img_dir):
    """Draws the three plots; returns (title, file name) of each."""
    out = [("goal difference per game", "experiment_goal_difference.png", goal_difference),
           ("red's role shares per game", "experiment_role_shares.png", role_shares),
           ("weights of red's top rules over the games", "experiment_rule_weights.png", rule_weights)]
    for _, name, f in out:
        f(d, os.path.join(img_dir, name))
    return [(t, n) for t, n, _ in out]
