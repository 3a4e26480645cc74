"""`vbi schema` (the deck's JSON Schema, generated from the deck types) against the decks:
every example deck is valid under it, a deck with a wrong type or an unknown key is not."""

import json

import jsonschema
import pytest

from conftest import DECKS, cli, deck_dict

EXAMPLES = sorted(p.name for p in DECKS.glob("*.toml"))


@pytest.fixture(scope="module")
def validator():
    schema = json.loads(cli("schema").stdout)
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


@pytest.mark.parametrize("name", EXAMPLES)
def test_every_example_deck_is_valid_under_the_schema(validator, name):
    errors = [f"{list(e.absolute_path)}: {e.message}" for e in validator.iter_errors(deck_dict(name))]
    assert not errors, errors


def test_a_deck_with_a_wrong_type_is_rejected_at_its_key(validator):
    d = deck_dict("ch2_case1.toml")
    d["beam"][0]["elements"] = "ten"
    errors = list(validator.iter_errors(d))
    assert errors and all(list(e.absolute_path)[:2] == ["beam", 0] for e in errors)


def test_unknown_keys_and_enum_names_are_rejected(validator):
    d = deck_dict("ch2_case1.toml")
    d["beam"][0]["lenght"] = 10.0
    assert not validator.is_valid(d)
    d = deck_dict("ch2_case1.toml")
    d["beam"][0]["start"] = "pinned"
    assert not validator.is_valid(d)
    d = deck_dict("ch2_case1.toml")
    d["analysis"][0]["type"] = "eigen"
    assert not validator.is_valid(d)
