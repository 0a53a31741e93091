"""The README's two set-up commands exist, and CI runs exactly the README's test command."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    return re.findall(r"```bash\n(.+?)\n```", text, flags=re.S)[:2]


def test_readme_starts_with_the_main_job_and_the_tests():
    main_job, tests = readme_commands()
    assert main_job.endswith("workbench reproduce")
    assert "pytest" in tests
    assert main_job.startswith("pip install -e") and tests.startswith("pip install -e")


def test_ci_runs_the_readme_test_command():
    _, tests = readme_commands()
    ci_lines = [line.strip() for line in (ROOT / ".ci" / "run").read_text().splitlines()]
    assert tests in ci_lines


def test_docs_cite_papers_a_clone_has():
    """Papers are cited through the README's numbered list, never through a folder outside the clone."""
    numbers = set(re.findall(r"^\| (\d{3}) \|", (ROOT / "README.md").read_text(), flags=re.M))
    assert numbers == {"000", "001", "002", "003", "004"}
    for path in [
        *ROOT.glob("*.md"),
        *ROOT.glob("datasets/**/*.md"),
        *ROOT.glob("workbench/**/*.py"),
    ]:
        text = path.read_text()
        assert "shared/papers" not in text, path
        cited = set(re.findall(r"[Pp]apers? (\d{3})\b", text))
        assert cited <= numbers, (path, cited - numbers)
