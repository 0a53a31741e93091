"""datasets/FORMATS.md lists every format of the table with its options."""

from __future__ import annotations

from pathlib import Path

from workbench.io import formats

FORMATS_MD = Path(__file__).resolve().parents[1] / "datasets" / "FORMATS.md"


def test_every_format_is_documented():
    text = FORMATS_MD.read_text()
    for fmt in formats():
        row = next((line for line in text.splitlines() if line.startswith(f"| `{fmt.id}` |")), None)
        assert row is not None, fmt.id
        assert f"| {fmt.modality} |" in row
        for option in fmt.options:
            assert f"`{option}`" in row, (fmt.id, option)
    for page in ("glove", "tactile", "haptic", "mocap"):
        assert (FORMATS_MD.parent / "formats" / f"{page}.md").is_file()
