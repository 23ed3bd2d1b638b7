"""The README and docs/ as a reader meets them: links that lead somewhere inside the
repository, the Metrics table as the code defines it, and text that states what is."""

import re
from pathlib import Path

import pytest

from unsprung.metrics.quantities import markdown_table

REPO = Path(__file__).resolve().parents[1]
PAGES = [REPO / "README.md", REPO / "CHANGELOG.md", *sorted((REPO / "docs").glob("*.md"))]
LINK = re.compile(r"\]\(([^)\s]+)\)")


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(REPO).as_posix())
def test_every_relative_link_resolves(page):
    broken = []
    for target in LINK.findall(page.read_text(encoding="utf-8")):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue  # an address outside, or an anchor of the page itself
        path = (page.parent / target.split("#")[0]).resolve()
        if not path.exists() or REPO not in path.parents:
            broken.append(target)
    assert not broken, f"{page.name}: links that do not resolve in the repository: {broken}"


def test_readme_metrics_table_is_the_codes():
    text = (REPO / "README.md").read_text(encoding="utf-8")
    block = re.search(r"<!-- metrics-table -->\n(.*?)\n<!-- /metrics-table -->", text, re.S)
    assert block, "README.md has no <!-- metrics-table --> block"
    assert block.group(1) == markdown_table(), "regenerate it: metrics.quantities.markdown_table()"


def _files():
    for folder in ("src", "tests", "scripts", "docs", "studies", "models"):
        for path in sorted((REPO / folder).rglob("*")):
            if path.suffix in (".py", ".md", ".toml", ".xml") and path.name != "test_docs.py":
                yield path
    yield REPO / "README.md"


#: What a page states about the project must not depend on a tracker or a document outside
#: it, nor narrate how the work went (that is CHANGELOG.md's).
OUTSIDE = [
    re.compile(r"\bissues? #?\d+", re.I),
    re.compile("DESIGN" + r" §"),
    re.compile(r"\.\./shared/"),
    re.compile(r"\b(this|a later|the last|the next|previous) " + "sess" + r"ion\b", re.I),
]


def test_no_issue_numbers_outside_references_or_session_narration():
    found = []
    for path in _files():
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if any(p.search(line) for p in OUTSIDE):
                found.append(f"{path.relative_to(REPO)}:{n}: {line.strip()[:80]}")
    assert not found, "\n".join(found)


def test_readme_doubt_table_is_the_codes():
    from unsprung.metrics.doubt import markdown_table as doubt_table

    text = (REPO / "README.md").read_text(encoding="utf-8")
    block = re.search(r"<!-- doubt-table -->\n(.*?)\n<!-- /doubt-table -->", text, re.S)
    assert block, "README.md has no <!-- doubt-table --> block"
    assert block.group(1) == doubt_table(), "regenerate it: metrics.doubt.markdown_table()"


def test_a_script_writes_its_table_between_its_markers_only(tmp_path):
    from unsprung.errors import InputError
    from unsprung.fileio import write_marked_block

    page = tmp_path / "p.md"
    page.write_text("intro\n<!-- t -->\nold\n<!-- /t -->\nafter\n")
    write_marked_block(page, "t", "| a |\n| --- |")
    assert page.read_text() == "intro\n<!-- t -->\n| a |\n| --- |\n<!-- /t -->\nafter\n"
    with pytest.raises(InputError, match="no <!-- other -->"):
        write_marked_block(page, "other", "x")
