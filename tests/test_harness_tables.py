"""harness.tables: a generated table is compared as numbers, and a physical
number changed by more than its printed precision fails the comparison."""
import re

import pytest
from hypothesis import given, strategies as st

from harness import tables
from stability import validate

README_LIKE = "\n".join([
    "<!-- s -->",
    "| m | d_w/h | kappa | converged |",
    "|---|---|---|---|",
    "| 7 | 15.36571 | 45.06 | yes |",
    "| N = 64 | < 1e-08 | 9e-09 | 3.2e-08 |",
    "| c | +0.0011 % | -2.78 % | (d*/d_w <= 0.66) |",
    "<!-- e -->"])


def _replace(text, old, new):
    assert text.count(old) == 1
    return text.replace(old, new)


def test_identical_tables_agree():
    assert tables.compare(README_LIKE, README_LIKE, 1e-8) == []


@pytest.mark.parametrize("old,new", [
    ("9e-09", "1e-08"),            # the rounding floor, one machine and the next
    ("3.2e-08", "2.9e-08"),        # within the floor 1e-8
    ("< 1e-08", "1e-08"),          # a bound and a value at it
    ("< 1e-08", "4e-09"),
    ("15.36571", "15.36572"),      # one unit in the last printed place
    ("45.06", "45.05"),
    ("-2.78 %", "-2.79 %"),
])
def test_rounding_differences_agree(old, new):
    assert tables.compare(README_LIKE, _replace(README_LIKE, old, new), 1e-8) == []


@pytest.mark.parametrize("old,new", [
    ("| 7 |", "| 8 |"),            # an integer (m*) is exact
    ("N = 64", "N = 65"),
    ("15.36571", "15.36575"),      # more than the printed precision
    ("45.06", "45.16"),
    ("-2.78 %", "-2.98 %"),
    ("+0.0011 %", "+0.0031 %"),
    ("3.2e-08", "6.2e-08"),        # an error beyond precision + floor
    ("< 1e-08", "3e-08"),
    ("0.66", "0.68"),
    ("yes", "no"),                 # the words
])
def test_changes_beyond_the_printed_precision_fail(old, new):
    bad = tables.compare(README_LIKE, _replace(README_LIKE, old, new), 1e-8)
    assert len(bad) == 1 and bad[0].line in (4, 5, 6)


def test_a_missing_line_fails():
    shorter = "\n".join(README_LIKE.splitlines()[:-2] + README_LIKE.splitlines()[-1:])
    assert tables.compare(README_LIKE, shorter, 1e-8)


def test_error_cell_prints_the_floor_as_a_bound():
    assert tables.error_cell(9e-9, 1e-8) == "< 1e-08"
    assert tables.error_cell(3.21e-8, 1e-8, digits=2) == "3.2e-08"
    with pytest.raises(ValueError, match="error = nan"):
        tables.error_cell(float("nan"), 1e-8)
    with pytest.raises(ValueError, match="floor"):
        tables.compare("", "", -1.0)


@given(st.data())
def test_the_readme_fails_when_any_decimal_moves_beyond_its_precision(data):
    """Take the published stability table, move one decimal number by two units
    of its last place: the comparison with the unchanged table fails."""
    import os
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    text = validate.BLOCK.published(os.path.join(root, "README.md"))
    spans = [m.span() for m in re.finditer(r"(?<![\w.+-])\d+\.\d+(?![\d.eE])", text)]
    assert len(spans) > 50
    a, b = data.draw(st.sampled_from(spans))
    old = text[a:b]
    unit = 10.0 ** -len(old.partition(".")[2])
    sign = data.draw(st.sampled_from((-1, 1)))
    new = f"{float(old) + sign * 2 * unit:.{len(old.partition('.')[2])}f}"
    if new.startswith("-"):
        new = f"{float(old) + 2 * unit:.{len(old.partition('.')[2])}f}"
    changed = text[:a] + new + text[b:]
    assert tables.compare(text, changed, validate.FLOOR), (old, new)
    assert tables.compare(text, text, validate.FLOOR) == []
