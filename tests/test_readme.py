"""The README's validation tables are what the ``validate`` commands print,
compared as numbers (harness.tables.compare), not as digits."""
import os
import re

import pytest

from stability import validate

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
README = os.path.join(ROOT, "README.md")


def _check(block, table, command):
    bad = block.mismatches(README, table)
    assert block.published(README), f"README has no {block.start} block"
    assert not bad, (f"README table is stale: run `{command} --write README.md`\n"
                     + "\n".join(map(str, bad)))


def test_readme_table_is_current():
    _check(validate.BLOCK, validate.render(), "python -m stability validate")


@pytest.mark.slow
def test_readme_postbuckling_table_is_current():
    from postbuckling import validate as pb
    _check(pb.BLOCK, pb.render(), "python -m postbuckling validate")


def test_readme_opens_with_the_two_commands():
    text = open(README).read()
    block = re.search(r"```bash\n(.*?)```", text, re.S).group(1).strip().splitlines()
    assert block[0].startswith("python3 -m venv .venv") and "stability threshold" in block[0]
    assert block[1] == "bash .ci/run"
    ci = open(os.path.join(ROOT, ".ci", "run")).read()
    assert ".venv/bin/python -m pytest" in ci
