"""candidates, rank, plan: Python equals the CLI's JSON for the same seed."""
import os

import pushgrasp

from conftest import SCENARIOS, SOURCE, cli_json, without_timing


def test_candidates_equal_cli(scenario_path):
    expected = cli_json("candidates", scenario_path, "--json")
    result = pushgrasp.candidates(pushgrasp.load_scenario(scenario_path))
    assert without_timing(result.to_dict()) == without_timing(expected)
    assert result.kept == len(result.candidates)


def test_rank_equals_cli(scenario_path):
    expected = cli_json("rank", scenario_path, "--json", "--budget", "400", "--seed", "2", "--threads", "2")
    result = pushgrasp.rank(pushgrasp.load_scenario(scenario_path), budget=400, seed=2, threads=2)
    assert without_timing(result.to_dict()) == without_timing(expected)
    # The bandit's pick heads the ranking; the tie rule's choice is among the tied (docs/rank.md).
    assert result.choice.bandit_recommended == result.ranking[0].id
    assert result.recommended in result.choice.tied


def test_rank_of_given_candidates_equals_cli_csv(tmp_path):
    path = SCENARIOS[0]
    csv_file = tmp_path / "c.csv"
    cli_json("candidates", path, "--json", "--out", str(csv_file))
    expected = cli_json("rank", path, "--json", "--budget", "300", "--candidates", str(csv_file))
    scenario = pushgrasp.load_scenario(path)
    from_list = pushgrasp.rank(scenario, candidates=pushgrasp.candidates(scenario), budget=300)
    from_file = pushgrasp.rank(scenario, candidates=str(csv_file), budget=300)
    assert without_timing(from_file.to_dict()) == without_timing(expected)
    assert from_list.ranking[0].to_dict() == expected["ranking"][0]


SMALL_PLAN = {"plan.top": 2, "refine.max_evaluations": 4, "refine.samples": 40}


def test_plan_equals_cli():
    for path in [SCENARIOS[0], [p for p in SCENARIOS if p.endswith("triangle.yaml")][0]]:
        sets = [a for k, v in SMALL_PLAN.items() for a in ("--set", f"{k}={v}")]
        expected = cli_json("plan", path, "--json", "--budget", "300", "--seed", "4", "--threads", "2", *sets)
        result = pushgrasp.plan(pushgrasp.load_scenario(path, overrides=SMALL_PLAN), budget=300, seed=4, threads=2)
        got, want = result.to_dict(), expected
        for key in ("seconds", "command_line", "record"):
            got.pop(key), want.pop(key)
        assert got == want, os.path.basename(path)
        assert result.best.samples >= 2000


def test_rank_and_plan_report_the_event_engines_fallbacks_as_the_cli():
    # A C-shaped part with a step budget shorter than most of its pushes falls back on about two
    # thirds of the samples (tests/fixtures/fallbacks/); the counts equal the CLI's.
    fixtures = os.path.join(SOURCE, "tests", "fixtures", "fallbacks")
    path, own = os.path.join(fixtures, "c_part.yaml"), os.path.join(fixtures, "own_grasp.csv")
    sets = {"simulation.engine": "events", **SMALL_PLAN}
    scenario = pushgrasp.load_scenario(path, overrides=sets)
    flags = [a for k, v in sets.items() for a in ("--set", f"{k}={v}")] + ["--candidates", own]
    ranked = pushgrasp.rank(scenario, candidates=own, budget=200)
    assert without_timing(ranked.to_dict()) == without_timing(cli_json("rank", path, "--json", "--budget", "200", *flags))
    assert ranked.engine == "events" and ranked.fallbacks > ranked.choice.fallbacks > 0
    planned = pushgrasp.plan(scenario, candidates=own, budget=200)
    expected = cli_json("plan", path, "--json", "--budget", "200", *flags)
    assert planned.to_dict()["fallbacks"] == expected["fallbacks"]
    assert planned.engine == "events" and planned.fallbacks["total"] > 0


def test_sweep_equals_cli(tmp_path):
    path = [p for p in SCENARIOS if p.endswith("rectangle.yaml")][0]
    expected = cli_json("sweep", path, "--out", str(tmp_path), "--json", "--positions", "2,8", "--orientations-deg",
                        "5:30:3", "--samples", "40", "--target", "0.9", "--seed", "3")
    result = pushgrasp.sweep(pushgrasp.load_scenario(path), positions=[2, 8], orientations_deg="5:30:3", samples=40,
                             targets=[0.9], seed=3)
    assert without_timing(result.to_dict()) == without_timing(expected)
    assert len(result.cells) == 6 and result.cells[0].position_std == 2


def test_sweep_default_grid_is_the_papers():
    scenario = pushgrasp.load_scenario(SCENARIOS[0])
    result = pushgrasp.sweep(scenario, samples=1, threads=1)
    d = scenario.part.diameter
    assert len(result.positions) == 10 and abs(result.positions[0] - 0.055 * d) < 1e-9
    assert result.orientations_deg[0] == 5 and result.orientations_deg[-1] == 60 and len(result.cells) == 100
