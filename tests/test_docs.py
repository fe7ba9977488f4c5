"""The README is the manual (issue 21): under 15,000 characters, and every relative link in it and
in docs/ points to a file that exists (and to a heading that exists, for a #fragment)."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README_MAX_BYTES = 15_000  # issue 21, item 6; bytes, as `wc -c README.md` counts them
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
FENCE = re.compile(r"^```.*?^```", re.S | re.M)
CODE = re.compile(r"`[^`\n]*`")


def _links(text: str) -> list[str]:
    """Link targets outside code (fenced blocks and `spans` hold examples, not links)."""
    return LINK.findall(CODE.sub("", FENCE.sub("", text)))


def _anchor(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower().replace("`", ""))
    return text.replace(" ", "-")


def _anchors(page: Path) -> set[str]:
    text = FENCE.sub("", page.read_text())
    return {_anchor(m) for m in re.findall(r"^#{1,6} (.+)$", text, re.M)}


def test_readme_is_under_15000_characters():
    assert len((ROOT / "README.md").read_bytes()) < README_MAX_BYTES


def test_readme_holds_the_command_ci_runs():
    ci = [line for line in (ROOT / ".ci" / "run").read_text().splitlines() if line.startswith("pip install")]
    assert len(ci) == 1 and ci[0].startswith('pip install -e ".[test]" && ') and ci[0].endswith(" && python -m pytest")
    assert ci[0] in (ROOT / "README.md").read_text()  # word for word: the README's command 2 is what CI runs


def test_link_check_sees_links_and_skips_code():
    assert _links("see [a](x.md) and ![b](y.png)\n`[c](z.md)`\n```\n[d](w.md)\n```\n") == ["x.md", "y.png"]
    assert _anchor("2026-12-14/15: the pose controller") == "2026-12-1415-the-pose-controller"
    assert _anchor("Speed: `omnitwin bench` (round 2)") == "speed-omnitwin-bench-round-2"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_exists(page):
    broken = []
    for target in _links(page.read_text()):
        if re.match(r"[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
            continue
        path, _, fragment = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        if not dest.exists():
            broken.append(target)
        elif fragment and dest.suffix == ".md" and fragment not in _anchors(dest):
            broken.append(target)
    assert not broken, f"{page.relative_to(ROOT)}: broken links {broken}"
