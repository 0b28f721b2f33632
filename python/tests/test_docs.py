"""The Python examples of README.md and docs/python.md run and print what they show."""

import doctest
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("document", ["README.md", "docs/python.md"])
def test_the_documented_examples_run(document):
    result = doctest.testfile(
        str(ROOT / document),
        module_relative=False,
        optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE,
    )
    assert result.attempted >= 5, f"{document}: its >>> examples were not found"
    assert result.failed == 0, f"{document}: {result.failed} of {result.attempted} examples failed"
