"""The progress bar of `sweep` and `fit` (tqdm, on standard error), counting runs."""

from tqdm import tqdm

#: A count of runs without a bar, where their number is not known in advance (a fit's).
COUNT = "{desc}: {n} runs [{elapsed}, {rate_fmt}{postfix}]"


def progress_bar(progress: bool | None, desc: str, total: int | None = None) -> tqdm:
    """A tqdm bar of `total` runs (a count where None): shown when `progress` is True, hidden
    when False, and when None shown only on a terminal (tqdm's own test of standard error)."""
    disable = None if progress is None else not progress
    return tqdm(total=total, desc=desc, unit="run", disable=disable, dynamic_ncols=True,
                bar_format=COUNT if total is None else None)
