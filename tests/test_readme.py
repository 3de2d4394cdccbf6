"""The README's validation table is what `python -m stability validate` prints."""
import os
import re

import pytest

from stability import validate

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_readme_table_is_current():
    readme = os.path.join(ROOT, "README.md")
    assert validate.current(readme) == validate.render(), \
        "README validation table is stale: run `python -m stability validate --write README.md`"


@pytest.mark.slow
def test_readme_postbuckling_table_is_current():
    from postbuckling import validate as pb
    readme = os.path.join(ROOT, "README.md")
    assert pb.current_block(readme) == pb.render(), \
        "README postbuckling table is stale: run `python -m postbuckling validate --write README.md`"


def test_readme_opens_with_the_two_commands():
    text = open(os.path.join(ROOT, "README.md")).read()
    block = re.search(r"```bash\n(.*?)```", text, re.S).group(1).strip().splitlines()
    assert block[0].startswith("python3 -m venv .venv") and "stability threshold" in block[0]
    assert block[1] == "bash .ci/run"
    ci = open(os.path.join(ROOT, ".ci", "run")).read()
    assert ".venv/bin/python -m pytest" in ci
