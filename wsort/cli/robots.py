"""``wsort robots``: the robots installed, with their DOF, tool, reach and limits."""

from __future__ import annotations

from typing import Annotated

import typer
from rich.table import Table

from wsort.cli.app import app, console


@app.command()
def robots(
    as_json: Annotated[bool, typer.Option("--json", help="Print the list as JSON.")] = False,
) -> None:
    """List the robots under data/robots: degrees of freedom, tool, reach and the competition's limits."""
    import json

    from wsort.robots import load_robot, robot_names
    from wsort.robots.summary import summarize

    rows = [summarize(load_robot(name)) for name in robot_names()]
    if as_json:
        typer.echo(json.dumps([r.to_dict() for r in rows]))
        return
    t = Table(title=f"{len(rows)} robots in data/robots")
    for col in ("robot", "DOF", "tool", "reach \\[m]", "velocity \\[rad/s]", "acceleration \\[rad/s²]", "base (x, y) \\[m]"):
        t.add_column(col, justify="left" if col in ("robot", "tool") else "right", no_wrap=True)
    for r in rows:
        t.add_row(r.name, str(r.dof), r.tool, f"{r.reach_m:.3f}", _span(r.velocity), _span(r.acceleration),
                  f"({r.base_xy[0]:.2f}, {r.base_xy[1]:.2f})")
    console.print(t)


def _span(values: tuple[float, ...]) -> str:
    lo, hi = min(values), max(values)
    return f"{lo:g}" if lo == hi else f"{lo:g}-{hi:g}"
