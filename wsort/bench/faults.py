"""The documented fault-injection hook of the bench: make chosen trials crash, die or hang, to prove the bench goes on.

Set ``WSORT_BENCH_INJECT_FAULT`` to a comma list of ``SCENARIO:SEED[:PLANNER][:exit|:hang]`` entries. The
variable is read where the bench starts and the faults travel with the trials (so they reach the workers of a
cluster too); the check runs inside the worker, just before the trial function:

- ``ABC:3`` -- every trial of scenario ABC, seed 3, raises :class:`InjectedFault`;
- ``ABC:3:stop-and-go`` -- only that planner's trial;
- ``ABC:3:exit`` -- the worker process dies (``os._exit``), as a segfaulting simulator would;
- ``ABC:3:hang`` -- the trial never ends (it sleeps in short steps, as a cell with tiny limits steps physics for
  hours), until the bench's per-trial timeout stops it.
"""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from dataclasses import dataclass

from wsort.bench.spec import Trial
from wsort.errors import InputError

FAULT_ENV = "WSORT_BENCH_INJECT_FAULT"
EXIT_CODE = 70  # exit status of a worker killed by an ``:exit`` fault
ACTIONS = ("raise", "exit", "hang")
HANG_STEP_S = 0.01  # [s] a hung trial sleeps in steps this short, so a timeout can stop it between two


class InjectedFault(RuntimeError):
    """The exception an injected fault raises inside a trial."""


@dataclass(frozen=True)
class Fault:
    """One entry of :data:`FAULT_ENV`.

    Attributes:
        scenario: Scenario of the trials to crash.
        seed: Seed of the trials to crash.
        planner: Only this planner's trial (``None``: every planner).
        action: ``"raise"`` (:class:`InjectedFault`), ``"exit"`` (the worker process dies) or ``"hang"``.
    """

    scenario: str
    seed: int
    planner: str | None = None
    action: str = "raise"

    def matches(self, trial: Trial) -> bool:
        return (trial.scenario == self.scenario and trial.seed == self.seed
                and (self.planner is None or trial.planner == self.planner))


def parse_faults(text: str) -> tuple[Fault, ...]:
    """Parse the value of :data:`FAULT_ENV`.

    Raises:
        InputError: An entry is not ``SCENARIO:SEED[:PLANNER][:exit|:hang]``.
    """
    faults = []
    for entry in (e.strip() for e in text.split(",")):
        if not entry:
            continue
        parts = entry.split(":")
        action = parts[-1] if parts[-1] in ACTIONS[1:] else "raise"
        if action != "raise":
            parts = parts[:-1]
        if len(parts) not in (2, 3) or not parts[1].strip().isdigit():
            raise InputError(f"{FAULT_ENV}: expected SCENARIO:SEED[:PLANNER][:exit|:hang] entries, got {entry!r}")
        faults.append(Fault(parts[0], int(parts[1]), parts[2] if len(parts) == 3 else None, action))
    return tuple(faults)


def faults_from_env() -> tuple[Fault, ...]:
    """The faults :data:`FAULT_ENV` names in this process's environment (none when unset)."""
    return parse_faults(os.environ.get(FAULT_ENV, ""))


def check_fault(trial: Trial, faults: Sequence[Fault]) -> None:
    """Crash, die or hang now if one of ``faults`` names ``trial`` (called inside the worker, before the trial).

    Raises:
        InjectedFault: A ``raise`` fault names this trial.
    """
    for fault in faults:
        if fault.matches(trial):
            if fault.action == "exit":
                os._exit(EXIT_CODE)
            if fault.action == "hang":
                while True:
                    time.sleep(HANG_STEP_S)
            raise InjectedFault(f"injected by {FAULT_ENV}: {fault.scenario}:{fault.seed}"
                                + (f":{fault.planner}" if fault.planner else ""))
