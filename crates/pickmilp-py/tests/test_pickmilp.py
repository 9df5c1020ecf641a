"""The Python package as a user calls it: plans, verification, exports, and every kind of bad
input named. Run by `cargo xtask test` (`cargo xtask python`) against the installed wheel."""

from __future__ import annotations

import copy
import json
import pathlib
import pickle
import subprocess
import sys

import pytest

import pickmilp

REPO = pathlib.Path(__file__).resolve().parents[3]
SCENES = REPO / "crates" / "pickmilp" / "scenes"


@pytest.fixture(scope="module")
def one() -> dict:
    return pickmilp.preset("one-delivery")


@pytest.fixture(scope="module")
def one_plan(one: dict) -> dict:
    return pickmilp.solve(one, model="baseline", time_limit=60)


def test_a_bundled_scene_is_planned_optimally_and_verified(one: dict, one_plan: dict) -> None:
    assert one_plan["format"] == "pickmilp-plan/1"
    assert one_plan["status"] == "optimal"
    assert one_plan["verified"] is True
    assert one_plan["solver"] == "highs"
    assert len(one_plan["steps"]) == one["planning"]["steps"] + 1
    actions = [s["end_effectors"][0]["action"] for s in one_plan["steps"]]
    assert "pick" in actions and "place" in actions
    assert pickmilp.verify(one, one_plan) == {"valid": True, "violations": []}


def test_microlp_finds_the_same_optimum(one: dict, one_plan: dict) -> None:
    plan = pickmilp.solve(one, model="baseline", solver="microlp", time_limit=60)
    assert plan["status"] == "optimal" and plan["verified"]
    assert plan["solver"] == "microlp"
    assert plan["completion_step"] == one_plan["completion_step"]
    assert plan["objective"] == pytest.approx(one_plan["objective"], rel=1e-6, abs=1e-9)


def test_a_scene_as_text_as_a_path_and_as_a_dict_is_the_same_plan(one_plan: dict) -> None:
    path = SCENES / "one-delivery.json"
    from_path = pickmilp.solve(path, model="baseline", time_limit=60)
    from_text = pickmilp.solve(path.read_text(), model="baseline", time_limit=60)
    # Deterministic: the same scene, model and solver give the same plan.
    for plan in (from_path, from_text):
        assert plan["steps"] == one_plan["steps"]
        assert plan["objective"] == one_plan["objective"]


def test_the_verifier_names_a_teleported_box(one: dict, one_plan: dict) -> None:
    plan = copy.deepcopy(one_plan)
    plan["steps"][1]["deliveries"][0][0] += 0.3
    verdict = pickmilp.verify(one, plan)
    assert verdict["valid"] is False
    assert verdict["violations"], verdict
    assert all(isinstance(v["message"], str) and v["message"] for v in verdict["violations"])
    assert any(v["t"] is not None for v in verdict["violations"])


def test_every_model_solves_the_default_scene_to_a_verified_plan() -> None:
    scene = pickmilp.preset(pickmilp.presets()[0])
    for model in pickmilp.MODELS:
        plan = pickmilp.solve(scene, model=model, time_limit=120)
        assert plan["status"] == "optimal", (model, plan["status"])
        assert plan["verified"], (model, plan.get("violations"))
        assert plan["model"] == model


def test_progress_is_reported_and_a_failing_callback_is_raised() -> None:
    scene = pickmilp.preset(pickmilp.presets()[0])
    seen: list = []
    plan = pickmilp.solve(scene, model="baseline", fast=False, time_limit=120, on_progress=seen.append)
    assert plan["verified"]
    assert seen, "HiGHS reports its incumbents on the default scene solved as built"
    assert set(seen[0]) == {"seconds", "objective", "bound", "nodes"}
    assert all(p["seconds"] >= 0 for p in seen)

    def fail(_progress: dict) -> None:
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        pickmilp.solve(scene, model="baseline", fast=False, time_limit=120, on_progress=fail)


def test_no_plan_is_a_plan_that_says_why_not_an_exception() -> None:
    plan = pickmilp.solve(REPO / "tests" / "scenes" / "swap-without-buffer.json", time_limit=60)
    assert plan["status"] == "infeasible"
    assert plan["verified"] is False
    assert plan["steps"] == []
    assert plan["reasons"], "the checks before the solve prove it and say why"


def test_a_bad_scene_names_the_field_and_the_reason(one: dict) -> None:
    scene = copy.deepcopy(one)
    scene["deliveries"][0]["size"] = [0.05, -0.05, 0.05]
    with pytest.raises(pickmilp.SceneError) as caught:
        pickmilp.solve(scene)
    err = caught.value
    assert err.field == "deliveries[0].size"
    assert err.kind == "NonPositive"
    assert "size" in err.reason and str(err) == err.reason
    assert isinstance(err, ValueError)
    again = pickle.loads(pickle.dumps(err))
    assert (again.field, again.kind, again.reason) == (err.field, err.kind, err.reason)

    scene = copy.deepcopy(one)
    start = scene["deliveries"][0]["start"]
    scene["obstacles"][0]["center"] = [start[0], start[1], scene["obstacles"][0]["center"][2]]
    with pytest.raises(pickmilp.SceneError) as caught:
        pickmilp.validate(scene)
    assert caught.value.kind == "Overlap"

    scene = copy.deepcopy(one)
    scene["planning"]["stepz"] = 3
    with pytest.raises(pickmilp.SceneError) as caught:
        pickmilp.counts(scene)
    assert caught.value.kind == "UnknownField" and "stepz" in caught.value.reason

    scene = copy.deepcopy(one)
    scene["end_effectors"][0]["max_speed"][1] = float("inf")
    with pytest.raises(pickmilp.SceneError) as caught:
        pickmilp.solve(scene)
    assert (caught.value.field, caught.value.kind) == ("end_effectors[0].max_speed[1]", "NonFinite")

    with pytest.raises(pickmilp.SceneError) as caught:
        pickmilp.export_lp('{"format": "pickmilp-scene/1",')
    assert caught.value.kind == "Syntax"


@pytest.mark.parametrize(
    ("kwargs", "named"),
    [
        ({"model": "fastest"}, "model"),
        ({"solver": "gurobi"}, "solver"),
        ({"time_limit": -1}, "time_limit"),
        ({"time_limit": float("nan")}, "time_limit"),
        ({"threads": 0}, "threads"),
        ({"threads": 2, "solver": "microlp"}, "threads: microlp solves on one thread"),
    ],
)
def test_a_bad_argument_is_named(one: dict, kwargs: dict, named: str) -> None:
    with pytest.raises(ValueError, match=named):
        pickmilp.solve(one, **kwargs)


def test_wrong_types_are_named(one: dict) -> None:
    with pytest.raises(TypeError, match="scene"):
        pickmilp.solve(42)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="threads"):
        pickmilp.solve(one, threads=1.5)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="plan"):
        pickmilp.verify(one, '{"format": "pickmilp-plan/1"}')
    with pytest.raises(ValueError, match="format"):
        pickmilp._native.export_model(json.dumps(one), "hard", False, "xls")
    with pytest.raises(KeyError, match="one-delivery"):
        pickmilp.preset("no-such-scene")


def test_the_exports_and_counts_describe_one_model(one: dict) -> None:
    lp = pickmilp.export_lp(one, model="hard")
    mps = pickmilp.export_mps(one, model="hard")
    assert "Subject To" in lp and lp.rstrip().endswith("End")
    assert "ROWS" in mps and "COLUMNS" in mps
    size = pickmilp.counts(one, model="hard")
    assert size["rows"] == sum(g["rows"] for g in size["groups"].values())
    assert size["binaries"] + size["continuous"] == sum(
        g["binaries"] + g["continuous"] for g in size["groups"].values()
    )
    assert size["steps"] == one["planning"]["steps"]
    # Every row of the model is one constraint of the LP file.
    constraints = lp.split("Subject To", 1)[1].split("Bounds", 1)[0]
    assert sum(1 for line in constraints.splitlines() if ":" in line) == size["rows"]
    assert pickmilp.counts(one, model="baseline")["binaries"] != size["binaries"]


def test_every_bundled_scene_is_offered_and_valid() -> None:
    names = pickmilp.presets()
    assert names[0] == "two-deliveries-wall"
    assert sorted(p.stem for p in SCENES.glob("*.json")) == sorted(names)
    for name in names:
        scene = pickmilp.preset(name)
        assert pickmilp.validate(scene)["name"] == scene["name"]


def test_the_example_plans_and_plots(tmp_path: pathlib.Path) -> None:
    out = tmp_path / "plan.png"
    done = subprocess.run(
        [sys.executable, str(REPO / "examples" / "python" / "plan_and_plot.py"), "--out", str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert "optimal" in done.stdout and " pick " in done.stdout
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert out.stat().st_size > 10_000


@pytest.mark.parametrize("readme", ["README.md", "crates/pickmilp-py/README.md"])
def test_the_readmes_python_examples_run(readme: str, capsys: pytest.CaptureFixture[str]) -> None:
    text = (REPO / readme).read_text()
    blocks = [b.split("```", 1)[0] for b in text.split("```python\n")[1:]]
    assert blocks, f"{readme} has no Python example"
    for block in blocks:
        exec(compile(block, readme, "exec"), {})
    assert "optimal True" in capsys.readouterr().out
