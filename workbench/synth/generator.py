"""What a synthetic-demonstration generator is: a name, a modality and a function that writes files."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import pandas as pd

__all__ = ["Generator"]


@dataclass(frozen=True)
class Generator:
    """A synthetic-demonstration generator.

    Parameters
    ----------
    name
        The dataset's name and folder (``"glove-default"``).
    modality
        The modality of the files it writes.
    description
        One line for ``dataset.json``; the card holds the full model.
    generate
        ``generate(raw_dir, seed, n_jobs, scheduler, **subset) -> manifest``
        writes the files and the ground truth into ``raw_dir`` (deterministic
        for a seed, whatever ``n_jobs``) and returns the manifest DataFrame.
    small
        The ``subset`` keywords of the small version (a few subjects and
        trials) that ``make_datasets(small=True)`` writes for a quick look and
        for the end-to-end tests.
    """

    name: str
    modality: str
    description: str
    generate: Callable[..., pd.DataFrame]
    small: Mapping[str, Any] = field(default_factory=dict)
