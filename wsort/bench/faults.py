"""The documented fault-injection hook of the bench: make chosen trials crash, to prove the bench goes on.

Set ``WSORT_BENCH_INJECT_FAULT`` to a comma list of ``SCENARIO:SEED[:PLANNER][:exit]`` entries. The check runs
inside the worker process (the variable is inherited by spawned workers), just before the trial function:

- ``ABC:3`` -- every trial of scenario ABC, seed 3, raises :class:`InjectedFault`;
- ``ABC:3:stop-and-go`` -- only that planner's trial;
- ``ABC:3:exit`` -- the worker process dies (``os._exit``), as a segfaulting simulator would.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from wsort.bench.spec import Trial
from wsort.errors import InputError

FAULT_ENV = "WSORT_BENCH_INJECT_FAULT"
EXIT_CODE = 70  # exit status of a worker killed by an ``:exit`` fault


class InjectedFault(RuntimeError):
    """The exception an injected fault raises inside a trial."""


@dataclass(frozen=True)
class Fault:
    """One entry of :data:`FAULT_ENV`.

    Attributes:
        scenario: Scenario of the trials to crash.
        seed: Seed of the trials to crash.
        planner: Only this planner's trial (``None``: every planner).
        exit: Kill the worker process instead of raising.
    """

    scenario: str
    seed: int
    planner: str | None = None
    exit: bool = False

    def matches(self, trial: Trial) -> bool:
        return (trial.scenario == self.scenario and trial.seed == self.seed
                and (self.planner is None or trial.planner == self.planner))


def parse_faults(text: str) -> tuple[Fault, ...]:
    """Parse the value of :data:`FAULT_ENV`.

    Raises:
        InputError: An entry is not ``SCENARIO:SEED[:PLANNER][:exit]``.
    """
    faults = []
    for entry in (e.strip() for e in text.split(",")):
        if not entry:
            continue
        parts = entry.split(":")
        kill = parts[-1] == "exit"
        if kill:
            parts = parts[:-1]
        if len(parts) not in (2, 3) or not parts[1].strip().isdigit():
            raise InputError(f"{FAULT_ENV}: expected SCENARIO:SEED[:PLANNER][:exit] entries, got {entry!r}")
        faults.append(Fault(parts[0], int(parts[1]), parts[2] if len(parts) == 3 else None, kill))
    return tuple(faults)


def check_fault(trial: Trial) -> None:
    """Crash now if :data:`FAULT_ENV` names ``trial`` (call it inside the worker, before the trial runs).

    Raises:
        InjectedFault: The variable names this trial.
    """
    text = os.environ.get(FAULT_ENV, "")
    if not text:
        return
    for fault in parse_faults(text):
        if fault.matches(trial):
            if fault.exit:
                os._exit(EXIT_CODE)
            raise InjectedFault(f"injected by {FAULT_ENV}={text}")
