"""Figures of the reports: matplotlib without a display."""


def pyplot():
    """matplotlib.pyplot with the Agg back end (no display needed), the one
    every report draws with."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt

