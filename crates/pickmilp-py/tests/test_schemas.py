"""The formats' JSON Schemas against the files and the parser: every bundled and test scene
and the plans the package writes are valid under them, the published copies are the generated
ones, and what the schema refuses the parser refuses with the same kind of error."""

from __future__ import annotations

import copy
import json
import pathlib

import jsonschema
import pytest

import pickmilp

REPO = pathlib.Path(__file__).resolve().parents[3]
SCENE_FILES = sorted((REPO / "crates" / "pickmilp" / "scenes").glob("*.json")) + sorted(
    (REPO / "tests" / "scenes").glob("*.json")
)


@pytest.fixture(scope="module")
def scene_validator() -> jsonschema.protocols.Validator:
    schema = pickmilp.schema("scene")
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


@pytest.fixture(scope="module")
def plan_validator() -> jsonschema.protocols.Validator:
    schema = pickmilp.schema("plan")
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def test_the_published_schemas_are_the_generated_ones() -> None:
    for fmt in ("scene", "plan"):
        published = REPO / "docs" / "schemas" / f"pickmilp-{fmt}-1.schema.json"
        assert json.loads(published.read_text()) == pickmilp.schema(fmt)
    with pytest.raises(ValueError, match="format"):
        pickmilp.schema("timeline")


@pytest.mark.parametrize("path", SCENE_FILES, ids=lambda p: p.name)
def test_every_scene_file_is_valid_under_the_schema(scene_validator, path: pathlib.Path) -> None:
    scene = json.loads(path.read_text())
    scene_validator.validate(scene)
    # And the normalised form the package hands back (defaults filled in), when it is valid.
    try:
        scene_validator.validate(pickmilp.validate(scene))
    except pickmilp.SceneError:
        pass


def test_plans_are_valid_under_the_schema(plan_validator) -> None:
    solved = pickmilp.solve(pickmilp.preset("two-grippers"), time_limit=60)
    assert solved["verified"]
    plan_validator.validate(solved)
    refused = pickmilp.solve(REPO / "tests" / "scenes" / "swap-without-buffer.json", time_limit=60)
    assert refused["status"] == "infeasible" and refused["reasons"]
    plan_validator.validate(refused)


def _broken(edit) -> dict:
    scene = copy.deepcopy(pickmilp.preset("one-delivery"))
    edit(scene)
    return scene


@pytest.mark.parametrize(
    ("edit", "kind"),
    [
        (lambda s: s.update(colour="red"), "UnknownField"),
        (lambda s: s["deliveries"][0].update(weight=1.0), "UnknownField"),
        (lambda s: s.pop("planning"), "MissingField"),
        (lambda s: s["end_effectors"][0].pop("max_speed"), "MissingField"),
        (lambda s: s["deliveries"][0].update(size=[0.05, 0.05]), "WrongType"),
        (lambda s: s["planning"].update(steps="ten"), "WrongType"),
        (lambda s: s["planning"].update(steps=-3), "WrongType"),
        (lambda s: s.update(format="pickmilp-scene/2"), "Format"),
    ],
    ids=[
        "unknown-top",
        "unknown-nested",
        "missing-planning",
        "missing-speed",
        "two-coordinates",
        "steps-text",
        "steps-negative",
        "format-tag",
    ],
)
def test_what_the_schema_refuses_the_parser_refuses(scene_validator, edit, kind: str) -> None:
    scene = _broken(edit)
    assert not scene_validator.is_valid(scene)
    with pytest.raises(pickmilp.SceneError) as caught:
        pickmilp.validate(scene)
    assert caught.value.kind == kind, caught.value


def test_geometry_is_the_validators_not_the_schemas(scene_validator) -> None:
    # Structurally fine, geometrically wrong: the schema accepts it, validate names the field.
    scene = _broken(lambda s: s["deliveries"][0].update(start=[5.0, 0.0, 0.025]))
    assert scene_validator.is_valid(scene)
    with pytest.raises(pickmilp.SceneError) as caught:
        pickmilp.validate(scene)
    assert caught.value.field.startswith("deliveries[0]")
