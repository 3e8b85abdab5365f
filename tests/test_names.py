"""The vocabulary module: one name per quantity, and old names that map onto listed ones."""

from __future__ import annotations

import pytest

from asdtrrt_ompl.names import OLD_NAMES, QUANTITIES, current_name, quantity, with_current_names


def test_each_quantity_is_listed_once():
    names = [entry.name for entry in QUANTITIES]
    assert len(names) == len(set(names))


def test_every_old_name_maps_onto_a_listed_quantity_that_is_not_itself_old():
    listed = {entry.name for entry in QUANTITIES}
    for old, new in OLD_NAMES.items():
        assert new in listed, old
        assert new not in OLD_NAMES, old


def test_old_keys_are_read_under_their_current_name_and_the_current_one_wins():
    assert current_name("operation_time") == "duration_s"
    assert current_name("duration_s") == "duration_s"
    record = {"operation_time": 1.0, "duration_s": 2.0, "other": 3}
    assert with_current_names(record) == {"duration_s": 2.0, "other": 3}
    assert with_current_names({"ee_path_mm": 5.0}) == {"ee_path_length_mm": 5.0}


def test_an_unlisted_quantity_is_a_key_error_naming_it():
    assert quantity("operation_time").unit == "s"
    with pytest.raises(KeyError, match="no_such_thing"):
        quantity("no_such_thing")
