"""The staircase value: compared, hashed and pickled by its pairs, never changed."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from tubejoin.geometry.staircase import IDENTITY, Staircase

PAIRS = np.array([[0, 0], [0, 1], [1, 2], [2, 2]])


def test_staircases_with_the_same_pairs_are_equal_and_hash_alike() -> None:
    first, second = Staircase(PAIRS), Staircase(PAIRS.tolist())
    assert first == second and hash(first) == hash(second)
    assert Staircase(PAIRS[::-1]) != first
    assert first != IDENTITY and Staircase.of(None) is IDENTITY and Staircase.of(first) is first
    assert len({first, second, IDENTITY, Staircase()}) == 2


def test_a_staircase_copies_its_pairs_and_cannot_be_changed() -> None:
    given = PAIRS.copy()
    staircase = Staircase(given)
    given[1] = (5, 5)
    np.testing.assert_array_equal(staircase.pairs(3), PAIRS)
    with pytest.raises(ValueError):
        staircase.pairs(3)[0, 0] = 1
    with pytest.raises(AttributeError):
        staircase._pairs = None  # type: ignore[misc]


def test_the_identity_pairs_every_vertex_with_its_own() -> None:
    assert IDENTITY.is_identity and not Staircase(PAIRS).is_identity
    np.testing.assert_array_equal(IDENTITY.pairs(4), [[0, 0], [1, 1], [2, 2], [3, 3]])


def test_a_staircase_survives_pickling() -> None:
    for staircase in (IDENTITY, Staircase(PAIRS)):
        again = pickle.loads(pickle.dumps(staircase))
        assert again == staircase
        np.testing.assert_array_equal(again.pairs(3), staircase.pairs(3))
