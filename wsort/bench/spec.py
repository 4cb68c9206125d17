"""What a bench runs: the :class:`Trial` and the option parsing that expands a command line into trials."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from wsort.errors import InputError
from wsort.motion.baselines import PLANNERS  # the order of every table

MAX_SEED = 2**31 - 1
def _cell_robot() -> str:
    """The default robot of the shipped data/cell.yaml (``robot:``), the robot of a trial that names none."""
    from wsort.config.io import load_yaml
    from wsort.resources import data_path

    doc = load_yaml(data_path("cell.yaml"))
    return str(doc.get("robot", "")) if isinstance(doc, dict) else ""


DEFAULT_ROBOT = _cell_robot()  # data/cell.yaml's robot: trials without a robot run it, tables name only the others


@dataclass(frozen=True, order=True)
class Trial:
    """One physics-scored sorting run of the bench.

    Attributes:
        scenario: Scenario name from data/scenarios.yaml (ABC, BCD, E, random).
        seed: Seed of the scenario's random placement and of the image noise.
        lighting: Lighting preset from data/lighting.yaml.
        planner: ``"wsort"`` or a baseline, ``"stop-and-go"`` or ``"moveit-defaults"``.
        robot: Robot name (data/robots/).
        faults: Faults injected into the simulated cell (:data:`wsort.sim.faults.FAULTS`; ``bench --fault``).
    """

    scenario: str
    seed: int
    lighting: str
    planner: str
    robot: str = DEFAULT_ROBOT
    faults: tuple[str, ...] = ()

    @property
    def label(self) -> str:
        """``"ABC seed 3 neutral wsort"``, the robot named only when it is not :data:`DEFAULT_ROBOT`, the faults with ``+``."""
        text = f"{self.scenario} seed {self.seed} {self.lighting} {self.planner}"
        text = text if self.robot == DEFAULT_ROBOT else f"{text} {self.robot}"
        return text + "".join(f" +{f}" for f in self.faults)


RANDOM_FAULT = "random"  # bench --fault random: one fault per trial, drawn from the trial


def random_fault(scenario: str, seed: int, lighting: str, robot: str) -> str:
    """The fault of ``bench --fault random`` for a trial: one of :data:`~wsort.sim.faults.FAULTS`, drawn from a
    hash of the trial (not of the planner, so every planner meets the same fault; stable across processes)."""
    import hashlib

    from wsort.sim.faults import FAULTS

    digest = hashlib.sha256(repr(("fault", scenario, seed, lighting, robot)).encode()).digest()
    return FAULTS[int.from_bytes(digest[:8], "big") % len(FAULTS)]


@dataclass(frozen=True)
class BenchSpec:
    """The validated options of a bench.

    Attributes:
        scenarios: Scenario names, in the order given.
        seeds: Seeds, ascending, without duplicates.
        lighting: Lighting presets, in the order given.
        planners: Planners to run, in :data:`PLANNERS` order.
        moveit_seeds: Seeds on which the MoveIt-defaults baseline runs (it costs ~10x the physics of a run);
            a subset of ``seeds``.
        cubes: Cube count of the random scenario (``None``: the scenario's own).
        robots: The robots, each running every trial (robot folder names).
        faults: Faults injected into every trial (``bench --fault``), or ``("random",)`` for one per trial
            (:func:`random_fault`).
    """

    scenarios: tuple[str, ...]
    seeds: tuple[int, ...]
    lighting: tuple[str, ...] = ("neutral",)
    planners: tuple[str, ...] = PLANNERS
    moveit_seeds: tuple[int, ...] = ()
    cubes: int | None = None
    fixed_scenarios: tuple[str, ...] = ()
    robots: tuple[str, ...] = (DEFAULT_ROBOT,)
    faults: tuple[str, ...] = ()

    def trials(self) -> tuple[Trial, ...]:
        """Every trial, in a fixed order: scenario, lighting, seed, planner (the order of every output).

        A fixed scenario (its cubes from data, not drawn from the seed) gives the same run for every seed,
        so it runs with the first seed only.
        """
        out = []
        for robot in self.robots:
            for scenario in self.scenarios:
                seeds = self.seeds[:1] if scenario in self.fixed_scenarios else self.seeds
                for lighting in self.lighting:
                    for seed in seeds:
                        for planner in self.planners:
                            if planner == "moveit-defaults" and seed not in self.moveit_seeds:
                                continue
                            out.append(Trial(scenario, seed, lighting, planner, robot, self.faults_of(
                                scenario, seed, lighting, robot)))
        return tuple(out)

    def faults_of(self, scenario: str, seed: int, lighting: str, robot: str) -> tuple[str, ...]:
        """The faults of one trial: :attr:`faults`, or the trial's own draw for ``random``."""
        if self.faults == (RANDOM_FAULT,):
            return (random_fault(scenario, seed, lighting, robot),)
        return self.faults

    def to_yaml(self) -> dict[str, object]:
        doc: dict[str, object] = {
            "scenarios": list(self.scenarios), "seeds": format_seeds(self.seeds), "lighting": list(self.lighting),
            "planners": list(self.planners), "moveit_seeds": format_seeds(self.moveit_seeds), "cubes": self.cubes,
            "fixed_scenarios_run_once": list(self.fixed_scenarios)}
        if self.faults:
            doc["faults"] = list(self.faults)
        return doc


def parse_seeds(text: str, option: str = "--seeds") -> tuple[int, ...]:
    """Parse seeds given as ranges and comma lists: ``"0-49"``, ``"0-4,7"``, ``"3"``.

    Returns:
        The seeds ascending, without duplicates.

    Raises:
        InputError: Empty, not integers, negative, or a range whose end is below its start; names ``option``.
    """
    seeds: set[int] = set()
    for part in (p.strip() for p in text.split(",")):
        if not part:
            continue
        lo_text, sep, hi_text = part.partition("-")
        try:
            lo = int(lo_text)
            hi = int(hi_text) if sep else lo
        except ValueError:
            raise InputError(f"{option}: expected seeds like 0-49 or 0-4,7, got {text!r}") from None
        if not 0 <= lo <= hi <= MAX_SEED:
            raise InputError(f"{option}: {part!r} is not a range of seeds in 0..{MAX_SEED} with start <= end")
        seeds.update(range(lo, hi + 1))
    if not seeds:
        raise InputError(f"{option}: no seeds in {text!r}")
    return tuple(sorted(seeds))


def format_seeds(seeds: Sequence[int]) -> str:
    """The inverse of :func:`parse_seeds`: ``(0, 1, 2, 3, 7)`` -> ``"0-3,7"`` (``""`` for none)."""
    parts: list[str] = []
    ordered = sorted(set(seeds))
    i = 0
    while i < len(ordered):
        j = i
        while j + 1 < len(ordered) and ordered[j + 1] == ordered[j] + 1:
            j += 1
        parts.append(str(ordered[i]) if i == j else f"{ordered[i]}-{ordered[j]}")
        i = j + 1
    return ",".join(parts)


def parse_names(text: str, option: str, known: Sequence[str]) -> tuple[str, ...]:
    """Parse a comma list of names, each one of ``known``, keeping the given order without duplicates.

    Raises:
        InputError: Empty, or a name not in ``known``; names ``option`` and the valid choices.
    """
    names: list[str] = []
    for name in (t.strip() for t in text.split(",")):
        if not name:
            continue
        if name not in known:
            raise InputError(f"{option}: {name!r} is not one of: {', '.join(known)}")
        if name not in names:
            names.append(name)
    if not names:
        raise InputError(f"{option}: expected a comma list of: {', '.join(known)}; got {text!r}")
    return tuple(names)


def make_spec(*, scenarios: str, seeds: str, lighting: str = "neutral", planners: str = ",".join(PLANNERS),
              moveit_seeds: str | None = None, cubes: int | None = None, known_scenarios: Sequence[str],
              known_lighting: Sequence[str], fixed_scenarios: Sequence[str] = (),
              robots: Sequence[str] | None = None, faults: str | None = None) -> BenchSpec:
    """Validate the command-line options of a bench into a :class:`BenchSpec`.

    Args:
        scenarios: Comma list, e.g. ``"ABC,BCD,E,random"``.
        seeds: Ranges and comma lists, e.g. ``"0-9"``.
        lighting: Comma list of presets.
        planners: Comma list of :data:`PLANNERS`.
        moveit_seeds: Seeds of the MoveIt-defaults baseline: ranges and lists (each must be in ``seeds``),
            ``"all"``, or ``None`` for the first of ``seeds`` only.
        cubes: Cube count of the random scenario.
        known_scenarios: Valid scenario names.
        known_lighting: Valid lighting presets.
        fixed_scenarios: Scenarios whose placement does not depend on the seed (run with one seed).
        faults: ``--fault``: a comma list of :data:`~wsort.sim.faults.FAULTS` injected into every trial, or
            ``random`` (one fault per trial, drawn from it); ``None``: no faults.

    Raises:
        InputError: Any option is invalid; the message names it.
    """
    seed_list = parse_seeds(seeds)
    chosen = parse_names(planners, "--planners", PLANNERS)
    if moveit_seeds is None:
        mseeds: tuple[int, ...] = seed_list[:1]
    elif moveit_seeds.strip() == "all":
        mseeds = seed_list
    else:
        mseeds = parse_seeds(moveit_seeds, "--moveit-seeds")
        extra = sorted(set(mseeds) - set(seed_list))
        if extra:
            raise InputError(f"--moveit-seeds: {format_seeds(extra)} not in --seeds {format_seeds(seed_list)}")
    if cubes is not None and cubes < 1:
        raise InputError(f"--cubes: expected a count >= 1, got {cubes}")
    chosen_scenarios = parse_names(scenarios, "--scenarios", known_scenarios)
    if faults is not None and faults.strip() == RANDOM_FAULT:
        fault_names: tuple[str, ...] = (RANDOM_FAULT,)
    else:
        from wsort.sim.faults import parse_faults

        try:
            fault_names = parse_faults(faults)
        except InputError as exc:
            raise InputError(f"{exc}, or {RANDOM_FAULT} (one per trial)") from None
    return BenchSpec(
        scenarios=chosen_scenarios,
        seeds=seed_list,
        lighting=parse_names(lighting, "--lighting", known_lighting),
        planners=tuple(p for p in PLANNERS if p in chosen),
        moveit_seeds=mseeds if "moveit-defaults" in chosen else (),
        cubes=cubes,
        fixed_scenarios=tuple(n for n in chosen_scenarios if n in fixed_scenarios),
        robots=tuple(robots) if robots else (DEFAULT_ROBOT,),
        faults=fault_names,
    )
