"""The formats' JSON Schemas against the files and the parser: every bundled and test scene
and the plans the package writes are valid under them, the published copies are the generated
ones, and what the schema refuses the parser refuses with the same kind of error."""

from __future__ import annotations

import copy
import json
import pathlib
import re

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


def _declared(interface: str) -> dict:
    """The top-level fields of a TypeScript interface of `web/pickmilp.d.ts`: name → (optional,
    the field names of its inline object type, if it has one)."""
    text = (REPO / "web" / "pickmilp.d.ts").read_text()
    body = text.split(f"export interface {interface} {{", 1)[1].split("\n}", 1)[0]
    body = re.sub(r"/\*.*?\*/", "", body, flags=re.S)
    # The members, split at the semicolons outside any brackets.
    members, depth, current = [], 0, ""
    for ch in body:
        depth += ch in "{[(" and 1 or 0
        depth -= ch in "}])" and 1 or 0
        if ch == ";" and depth == 0:
            members.append(" ".join(current.split()))
            current = ""
        else:
            current += ch
    fields = {}
    for member in members:
        match = re.match(r"^(\w+)(\??): (.*)$", member)
        if not match:
            continue
        name, optional, kind = match.groups()
        inner = None
        if kind.startswith("{"):
            object_type = kind[1 : kind.index("}")]
            inner = {m.group(1): bool(m.group(2)) for m in re.finditer(r"(\w+)(\??):", object_type)}
        fields[name] = (bool(optional), inner)
    return fields


def _properties(schema: dict, node: dict) -> dict:
    """A schema node's properties: name → (optional, the properties of its object type)."""
    while "$ref" in node or node.get("type") == "array":
        if "$ref" in node:
            node = schema["$defs"][node["$ref"].rsplit("/", 1)[1]]
        else:
            node = node["items"]
    required = set(node.get("required", []))
    return {
        name: (name not in required, sub)
        for name, sub in node.get("properties", {}).items()
    }


@pytest.mark.parametrize(("interface", "fmt"), [("PickmilpScene", "scene"), ("PickmilpPlan", "plan")])
def test_the_typescript_declarations_are_the_schemas_fields(interface: str, fmt: str) -> None:
    schema = pickmilp.schema(fmt)
    declared = _declared(interface)
    expected = _properties(schema, schema)
    assert sorted(declared) == sorted(expected), f"{interface} against the {fmt} schema"
    for name, (optional, inner) in declared.items():
        schema_optional, sub = expected[name]
        assert optional == schema_optional, f"{interface}.{name}: optional {optional}"
        if inner is not None and fmt == "scene":
            want = {k: o for k, (o, _) in _properties(schema, sub).items()}
            assert inner == want, f"{interface}.{name}'s fields"
