#!/usr/bin/env python3
"""Writes the scenario files of DREAM's parameter studies (Tables 6.1-6.15, Sec. 6.4.2).

Usage: dream_study_scenarios.py [--check] [DIR]

One file per experiment, DIR/table6_<T>_exp<N>.yaml (DIR default deploy/scenarios/dream). The
files are generated so that the ~90 near-identical documents share one setup (BASE below, the
fixed parameters of Sec. 6.4.1.4 and 6.4.2) and each experiment states only what its table
varies (STUDIES). The generated files are committed; --check compares DIR with what this script
would write and exits 1 on any difference or missing file (the CTest
lab.dream_study_scenarios_generated runs it), so edit this script, not the files.

Experiments the lab cannot express are listed in MISSING (with the reason) and get no file.
"""
import os
import sys

STUDY_RUNS_SINGLE = 1000  # Sec. 6.4.1.3: single-robot experiments of Sec. 6.4.2
STUDY_RUNS_MULTI = 100    # multi-robot experiments (Tables 6.14, 6.15)
TEAM_INFINITE = 1000.0    # T_team = infinity: longer than any plan (DreamConfig needs finite)

# Experiments of Tables 6.1-6.15 without a scenario file, and why.
MISSING = {}
# Table 6.14's "Constraint" rows (DSHTs as hard constraints in the search) have no DREAM key:
# only the "Cost" rows (DREAM's method, the default) have files.
CONSTRAINT_ROWS_MISSING = "Table 6.14 'Constraint' rows: no DREAM option enforces DSHTs as search constraints"

# Each study: table number, title, what varies (for the header), and per experiment the
# settings that differ from BASE (keys below) plus the label of the varied value.
#   rho, dyn, robots, prior (True = shortest path on the map), gamma ([g1, g2] or None = no
#   limits), c, s_hat ((lo, hi) or value), f_hat ((lo, hi) or value), t_search [s], tau [s],
#   t_team [s], sigma_cov, sigma_shape, inflation [m], static_map (YAML flow text), delay,
#   drop.
STUDIES = [
    (1, "Effects of desired trajectory quality (Sec. 6.4.2.1)", "prior, rho, #D", [
        (1, dict(prior=False, rho=0.2, dyn=0), "w/o, rho 0.2, #D 0"),
        (2, dict(prior=True, rho=0.2, dyn=0), "with, rho 0.2, #D 0"),
        (3, dict(prior=False, rho=0.2, dyn=25), "w/o, rho 0.2, #D 25"),
        (4, dict(prior=True, rho=0.2, dyn=25), "with, rho 0.2, #D 25"),
        (5, dict(prior=False, rho=0.3, dyn=50), "w/o, rho 0.3, #D 50"),
        (6, dict(prior=True, rho=0.3, dyn=50), "with, rho 0.3, #D 50"),
    ]),
    (2, "Effects of enforced continuity degree (Sec. 6.4.2.2; no derivative limits)", "c", [
        (6 + c + 1, dict(c=c, gamma=None, rho=0.2, dyn=25), f"c {c}") for c in range(6)
    ]),
    (3, "Effects of dynamic limits (Sec. 6.4.2.3)", "gamma_1, gamma_2", [
        (13, dict(gamma=None, rho=0.2, dyn=25), "gamma inf, inf"),
        (14, dict(gamma=[15.0, 20.0], rho=0.2, dyn=25), "gamma 15, 20"),
        (15, dict(gamma=[10.0, 20.0], rho=0.2, dyn=25), "gamma 10, 20"),
        (16, dict(gamma=[10.0, 15.0], rho=0.2, dyn=25), "gamma 10, 15"),
        (17, dict(gamma=[10.0, 10.0], rho=0.2, dyn=25), "gamma 10, 10"),
        (18, dict(gamma=[10.0, 7.0], rho=0.2, dyn=25), "gamma 10, 7"),
    ]),
    (4, "Effects of repulsion strength (Sec. 6.4.2.4)", "f^", [
        (19 + i, dict(f_hat=f, rho=0.0, dyn=50), f"f^ {f}")
        for i, f in enumerate([-0.5, 0.0, 0.5, 1.5, 3.0, 6.0])
    ]),
    (5, "Effects of dynamic obstacle desired speed (Sec. 6.4.2.5)", "s^", [
        (25 + i, dict(s_hat=s, rho=0.0, dyn=50), f"s^ {s} m/s")
        for i, s in enumerate([0.5, 0.75, 1.0, 1.5, 2.5, 5.0])
    ]),
    (6, "Effects of number of dynamic obstacles (Sec. 6.4.2.6)", "#D", [
        (31 + i, dict(dyn=d, rho=0.0), f"#D {d}") for i, d in enumerate([10, 25, 50, 75, 100, 200])
    ]),
    (7, "Effects of static obstacle density (Sec. 6.4.2.7)", "rho", [
        (37 + i, dict(rho=r, dyn=0), f"rho {r}") for i, r in enumerate([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    ]),
    (8, "Effects of the time limit of search with dynamic limits (Sec. 6.4.2.8)", "T_search", [
        (43 + i, dict(t_search=t, rho=0.2, dyn=100), f"T_search {t * 1000:g} ms")
        for i, t in enumerate([0.075, 0.15, 0.3, 0.6, 1.0, 2.0])
    ]),
    (9, "Effects of the time limit of search without dynamic limits (Sec. 6.4.2.8; c = 1)",
     "T_search", [
        (49 + i, dict(t_search=t, c=1, gamma=None, rho=0.2, dyn=100), f"T_search {t * 1000:g} ms")
        for i, t in enumerate([0.075, 0.15, 0.3, 0.6, 1.0, 2.0])
    ]),
    (10, "Effects of the desired planning horizon (Sec. 6.4.2.9)", "tau", [
        (55 + i, dict(tau=t, rho=0.2, dyn=25), f"tau {t} s")
        for i, t in enumerate([1.0, 2.5, 5.0, 7.5, 10.0, 20.0])
    ]),
    (11, "Effects of dynamic obstacle sensing uncertainty (Sec. 6.4.2.10)", "Sigma, sigma", [
        (61 + i, dict(sigma_cov=s, sigma_shape=g, rho=0.0, dyn=50), f"Sigma {s} I, sigma {g} m")
        for i, (s, g) in enumerate([(0.0, 0.0), (0.1, 0.0), (0.1, 0.1), (0.2, 0.1), (0.2, 0.2),
                                    (0.5, 0.5)])
    ]),
    (12, "Effects of dynamic obstacle inflation under sensing uncertainty Sigma = 0.2 I, "
         "sigma = 0.2 (Sec. 6.4.2.10)", "inflation", [
        (67 + i, dict(inflation=a, sigma_cov=0.2, sigma_shape=0.2, rho=0.0, dyn=50),
         f"inflation {a} m")
        for i, a in enumerate([0.2, 0.5, 1.0, 1.5, 2.0, 4.0])
    ]),
    (13, "Effects of static obstacle sensing uncertainty (Sec. 6.4.2.11)", "imperfections", [
        (73 + i, dict(static_map=ops, rho=0.1, dyn=0), label)
        for i, (label, ops) in enumerate([
            ("L(0.2)", "[{kind: leak, probability: 0.2}]"),
            ("L(0.2)^2", "[{kind: leak, probability: 0.2, repeat: 2}]"),
            ("L(0.3)^2 I", "[{kind: leak, probability: 0.3, repeat: 2}, {kind: increase_uncertainty}]"),
            ("L(0.3)^2 I D", "[{kind: leak, probability: 0.3, repeat: 2}, {kind: increase_uncertainty}, "
                             "{kind: delete}]"),
            ("L(0.3)^2 I D L(0.2)", "[{kind: leak, probability: 0.3, repeat: 2}, {kind: increase_uncertainty}, "
                                    "{kind: delete}, {kind: leak, probability: 0.2}]"),
            ("L(0.3)^2 I D L(0.5)", "[{kind: leak, probability: 0.3, repeat: 2}, {kind: increase_uncertainty}, "
                                    "{kind: delete}, {kind: leak, probability: 0.5}]"),
        ])
    ]),
    (14, "Effects of teammate safety enforcement strategies, the 'Cost' rows (Sec. 6.4.2.12; "
         "T_team = infinity, 16 robots, f^ = 0)", "delta, kappa, #D", [
        (79 + i, dict(robots=16, rho=0.0, dyn=d, f_hat=0.0, t_team=TEAM_INFINITE, delay=dl, drop=kp),
         f"delta {dl} s, kappa {kp}, #D {d}")
        for i, (dl, kp, d) in enumerate([(0.0, 0.0, 0), (0.0, 0.0, 50), (0.25, 0.1, 0), (0.25, 0.1, 50),
                                         (1.0, 0.25, 0), (1.0, 0.25, 50), (5.0, 0.75, 0), (5.0, 0.75, 50)])
    ]),
    (15, "Effects of teammate safety duration (Sec. 6.4.2.13; 16 robots, #D 50, f^ = 0, "
         "delta 0.25 s, kappa 0.1)", "T_team", [
        (87 + i, dict(robots=16, rho=0.0, dyn=50, f_hat=0.0, t_team=t, delay=0.25, drop=0.1),
         f"T_team {t} s")
        for i, t in enumerate([0.0, 0.5, 1.0, 1.5, 2.0, 2.5])
    ]),
]

DEFAULTS = dict(rho=0.2, dyn=25, robots=1, prior=True, gamma=[10.0, 15.0], c=2, s_hat=(0.5, 1.0),
                f_hat=(0.2, 0.5), t_search=0.075, tau=2.5, t_team=1.0, sigma_cov=0.0,
                sigma_shape=0.0, inflation=0.0, static_map="[]", delay=0.0, drop=0.0)


def num(x):
    """YAML number text: shortest round-trip repr, .inf for infinity."""
    if x == float("inf"):
        return ".inf"
    return repr(float(x)) if isinstance(x, float) else str(x)


def attracting(f_hat):
    """True when some obstacle's repulsion strength f^ can be negative (attraction)."""
    return (f_hat[0] if isinstance(f_hat, tuple) else f_hat) < 0


def speed_range(key, value):
    if isinstance(value, tuple):
        return f"  {key}: {num(value[0])}\n  {key}_max: {num(value[1])}"
    return f"  {key}: {num(value)}\n  {key}_max: 0.0"


def scenario(table, exp, p, label, title):
    name = f"table6_{table}_exp{exp}"
    multi = p["robots"] > 1
    runs = STUDY_RUNS_MULTI if multi else STUDY_RUNS_SINGLE
    if p["rho"] > 0.0:
        obstacles = ("obstacles:\n  kind: forest\n  forest:\n"
                     "    forest_radius: 15.0   # Sec. 6.4.1.4: 15 m radius, centred at the origin\n"
                     f"    density: {num(p['rho'])}          # rho\n"
                     "    tree_radius: 0.5\n    tree_height: 6.0\n"
                     "    resolution: 0.5       # octree resolution")
    else:
        obstacles = "obstacles:\n  kind: empty\n  resolution: 0.5"
    gamma = p["gamma"]
    if gamma is None:
        gamma_line = "  max_derivative: [.inf, .inf]    # no derivative limits (gamma = infinity)"
    else:
        gamma_line = (f"  max_derivative: [{num(gamma[0])}, {num(gamma[1])}]   "
                      f"# gamma_1 [m/s], gamma_2 [m/s^2]")
    desired = ("  kind: shortest_path            # the \"with prior\" strategy (Sec. 6.4.2.1)"
               if p["prior"] else
               "  kind: straight                 # the \"without prior\" strategy (Sec. 6.4.2.1)")
    cov = num(p["sigma_cov"])
    lines = [
        f"# Table 6.{table} exp. {exp}: {label}",
        f"# {title}.",
        f"# Generated by tools/experiment/dream_study_scenarios.py (edit it, not this file). Varies:",
        f"# {STUDIES_VARY[table]}; everything else is the setup of Sec. 6.4.1.4 / 6.4.2",
        f"# (docs/results/dream_studies.md). The dissertation ran this experiment {runs} times:",
        f"# --runs {runs}. Run with --planner dream (the file's planner).",
        f"name: {name}",
        f"description: \"Table 6.{table} exp. {exp}: {label}\"",
        "seed: 0",
        "duration: 120.0",
        "replanning_period: 0.4     # the longest per-robot period",
        "workspace: {min: [-25, -25, 0], max: [25, 25, 6]}",
        obstacles,
        "prior_map:\n  kind: same",
        "robots:\n  formation: circle",
        "  # Sec. 6.4.1.4: robot 0 at a random angle on the 21.5 m circle at 2.5 m, the others equally",
        "  # spaced, goals antipodal.",
        f"  circle: {{count: {p['robots']}, radius: 21.5, height: 2.5, random_phase: true}}",
        "  shape: {size: [0.2, 0.2, 0.2], size_max: [0.3, 0.3, 0.3]}  # each edge uniform in [0.2, 0.3] m",
        gamma_line,
        f"  continuity: {p['c']}                  # c",
        "desired:",
        desired,
        "  speed: 1.6667                  # a third of the search's maximum speed 5 m/s",
        "  grid_step: 0.5\n  shortcut: true",
        "  clearance: 0.3                 # margin around the robot shape (docs/results/dream.md)",
        "dynamic_obstacles:",
        f"  count: {p['dyn']}                      # #D",
        "  size_min: [1.0, 1.0, 1.0]      # edges uniform in [1, 4] m (Sec. 6.4.1.4)",
        "  size_max: [4.0, 4.0, 4.0]",
        "  spawn: {min: [-12, -12, -2], max: [12, 12, 6]}",
        "  goals: {min: [-12, -12, -2], max: [12, 12, 6]}",
        "  rotation_centers: {min: [-0.5, -0.5, 0], max: [0.5, 0.5, 6]}",
        "  movements: [goal_attractive, constant_velocity, rotating]",
        "  # s^ [m/s] and f^ [m^3/s]: uniform per obstacle in [x, x_max] when x_max != 0 and x_max > x, else fixed",
        speed_range("desired_speed", p["s_hat"]),
        speed_range("repulsion_strength", p["f_hat"]),
        "  decision_period_min: 0.1       # re-decision period uniform in [0.1, 0.5] s",
        "  decision_period_max: 0.5",
        "sensing:",
        f"  noise_covariance: [{cov}, {cov}, {cov}, {cov}, {cov}, {cov}]   # Sigma = {cov} I_6",
        f"  shape_noise_std: {num(p['sigma_shape'])}                     # sigma [m]",
        f"  obstacle_inflation: {num(p['inflation'])}                  # planning inflation [m] (Table 6.12)",
        "  rate: 10.0",
        f"  static_map: {p['static_map']}",
    ] + ([
        "  # attracting obstacles (f^ < 0): the predictors' f^ estimates may be negative too",
        "  predictor: {min_repulsion_strength: -10.0}",
    ] if attracting(p["f_hat"]) else []) + [
        "planner:",
        "  name: dream",
        "  dream:",
        f"    desired_horizon: {num(p['tau'])}         # tau [s]",
        f"    search_time_limit: {num(p['t_search'])}     # T_search [s] (wall time)",
        f"    teammate_horizon: {num(p['t_team'])}       # T_team [s]"
        + (" (infinity: longer than any plan)" if p["t_team"] == TEAM_INFINITE else ""),
        "  # The studies are DREAM's; RLSS loads with the file's 0.4 s period (safety duration >= it).",
        "  rlss: {safety_duration: 0.44}",
        "  async_rlss: {safety_duration: 0.44}",
        "metrics:",
        "  goal_reach_distance: 0.25",
        "  deadlock_window: 1.0",
        "  deadlock_distance: 0.01",
        "  stop_when_settled: false         # deadlock = not at the goal when the run ends (Sec. 6.4.1.3)",
        "simulation:",
        "  asynchrony:",
        "    enabled: true",
        "    period_min: 0.2                # per-robot replanning period uniform in [0.2, 0.4] s",
        "    period_max: 0.4",
        "    phase: random",
        "    planning_duration: 0.0         # planning time does not delay execution (Sec. 6.4.2.8: frozen)",
        f"  communication: {{mean_delay: {num(p['delay'])}, drop_probability: {num(p['drop'])}}}"
        "  # delta [s], kappa",
    ]
    return name + ".yaml", "\n".join(lines) + "\n"


STUDIES_VARY = {t: vary for t, _, vary, _ in STUDIES}


def files():
    out = {}
    for table, title, _, rows in STUDIES:
        for exp, settings, label in rows:
            if exp in MISSING:
                continue
            p = dict(DEFAULTS)
            p.update(settings)
            name, text = scenario(table, exp, p, label, title)
            out[name] = text
    return out


def main(argv):
    args = argv[1:]
    check = "--check" in args
    args = [a for a in args if a != "--check"]
    if len(args) > 1 or any(a.startswith("-") for a in args):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    directory = args[0] if args else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "..", "deploy", "scenarios", "dream")
    wanted = files()
    if check:
        bad = []
        for name, text in sorted(wanted.items()):
            path = os.path.join(directory, name)
            if not os.path.isfile(path):
                bad.append(f"missing {name}")
                continue
            with open(path, encoding="utf-8") as f:
                if f.read() != text:
                    bad.append(f"differs {name}")
        if bad:
            print("dream_study_scenarios.py --check: regenerate with "
                  "tools/experiment/dream_study_scenarios.py:\n  " + "\n  ".join(bad), file=sys.stderr)
            return 1
        print(f"dream_study_scenarios.py: {len(wanted)} files up to date")
        return 0
    os.makedirs(directory, exist_ok=True)
    for name, text in sorted(wanted.items()):
        with open(os.path.join(directory, name), "w", encoding="utf-8") as f:
            f.write(text)
    print(f"dream_study_scenarios.py: wrote {len(wanted)} files to {directory}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
