"""One colour per engine, the same in every plot (plot.py) and in report.html (report_html.py):
the built-in engines fixed, any other engine the next free one of the rest. Standard library
only, so report_html.py can use it without matplotlib."""

KNOWN_COLORS = {"core": "#1f77b4", "bullet": "#d62728", "ode": "#2ca02c", "mujoco": "#9467bd", "dart": "#ff7f0e"}
OTHER_COLORS = ["#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"]


def engine_color(engine, taken):
    """The colour of `engine`; `taken` maps the engines seen so far to theirs."""
    if engine not in taken:
        others = [c for c in OTHER_COLORS if c not in taken.values()] or OTHER_COLORS
        taken[engine] = KNOWN_COLORS.get(engine, others[0])
    return taken[engine]
