"""The typer application, its global options and the one-line error handling."""

from __future__ import annotations

import logging
import sys
from typing import Annotated

import typer
from rich.console import Console

from wsort.errors import ArgumentError, WsortError, one_line

try:  # typer >= 0.20 vendors click
    from typer._click import exceptions as click_exceptions
except ImportError:  # pragma: no cover - older typer depends on click
    from click import exceptions as click_exceptions  # type: ignore[no-redef]

app = typer.Typer(
    name="wsort",
    help="Vision-guided colour sorting with a simulated WidowX 250 6DOF: tune, capture, calibrate, detect, sort, bench.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # help texts carry units in brackets, e.g. [deg]
)
console = Console()
err_console = Console(stderr=True)

EXIT_BAD_INPUT = 2
# the option that hands each library argument over (ArgumentError.argument -> option)
ARGUMENT_OPTIONS = {"acceleration": "--amax", "image": "--out", "lighting": "--lighting", "robot": "--robot",
                    "scenario": "--scenario", "velocity": "--vmax"}


_verbose = {"on": False}  # set by -v before or after the subcommand


def set_verbose() -> None:
    """Log every stage (INFO) to stderr; idempotent, so ``wsort -v detect -v`` logs once."""
    if _verbose["on"]:
        return
    from rich.logging import RichHandler

    _verbose["on"] = True
    handler = RichHandler(console=err_console, show_path=False, show_time=False)
    logging.getLogger("wsort").addHandler(handler)
    logging.getLogger("wsort").setLevel(logging.INFO)


def is_verbose() -> bool:
    """Whether -v was given (before or after the subcommand)."""
    return _verbose["on"]


def _print_version(value: bool) -> None:
    if value:
        from wsort import __version__

        console.print(f"wsort {__version__}", highlight=False)
        raise typer.Exit(0)


@app.callback()
def _root(verbose: Annotated[bool, typer.Option("--verbose", "-v", help="Log every stage and state transition.")] = False,
          version: Annotated[bool, typer.Option("--version", is_eager=True, callback=_print_version,
                                                help="Print wsort's version and exit.")] = False) -> None:
    _verbose["on"] = False
    for h in list(logging.getLogger("wsort").handlers):  # a fresh run (tests call main() repeatedly)
        if type(h).__name__ == "RichHandler":
            logging.getLogger("wsort").removeHandler(h)
    if verbose:
        set_verbose()


def fail(message: str, code: int = EXIT_BAD_INPUT) -> typer.Exit:
    """Print one red error line and return the exit to raise."""
    err_console.print(f"[bold red]error:[/] {message}", highlight=False, soft_wrap=True)
    return typer.Exit(code)


def main(argv: list[str] | None = None) -> int:
    """Console-script entry point: runs the app and turns expected failures into one line and exit code 2."""
    command = typer.main.get_command(app)
    for stream in (sys.stdout, sys.stderr):  # a file name that is not UTF-8 is printed escaped, never a crash
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            reconfigure(errors="backslashreplace")
    try:
        result = command.main(args=argv if argv is not None else sys.argv[1:], prog_name="wsort", standalone_mode=False)
    except WsortError as exc:
        err_console.print(f"[bold red]error:[/] {_escape(_error_message(exc))}", highlight=False, soft_wrap=True)
        return EXIT_BAD_INPUT
    except typer.Abort:
        err_console.print("[bold red]aborted[/]")
        return 130
    except typer.Exit as exc:
        return exc.exit_code
    except click_exceptions.ClickException as exc:  # usage errors: bad option, missing argument, bad value
        if isinstance(exc, getattr(click_exceptions, "NoArgsIsHelpError", ())):
            return 0
        err_console.print(f"[bold red]error:[/] {_escape(_usage_message(exc))}", highlight=False, soft_wrap=True)
        return EXIT_BAD_INPUT
    return result if isinstance(result, int) else 0


def _error_message(exc: WsortError) -> str:
    """The error's message, prefixed with the option that gave a rejected argument (``--scenario: ...``)."""
    option = ARGUMENT_OPTIONS.get(exc.argument) if isinstance(exc, ArgumentError) else None
    return one_line(f"{option}: {exc}" if option else str(exc))


def _usage_message(exc: Exception) -> str:
    """One line for a usage error, naming the option at fault."""
    msg = exc.format_message() if hasattr(exc, "format_message") else str(exc)
    param = getattr(exc, "param", None)
    names = getattr(param, "opts", None) or ([getattr(param, "name", "")] if param is not None else [])
    if names and names[0] and names[0] not in msg:
        msg = f"{names[0]}: {msg}"
    return " ".join(msg.split())


def _escape(text: str) -> str:
    from rich.markup import escape

    return escape(text)
