"""The two ways a figure does not get made."""


class BadInput(Exception):
    """The run directory or a file named on the command line is unusable: exit code 2."""


class SkippedPlot(Exception):
    """One figure's inputs are missing (e.g. no DEM snapshots when the DEM side was a mock): a one-line note,
    the other figures are still made."""
