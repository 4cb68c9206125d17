"""The sorting loop: the controller's state machine over a cell, and how it orders its picks."""

from wsort.sort.controller import Event, PickRecord, SortController, SortOptions, SortOutcome, State

__all__ = ["Event", "PickRecord", "SortController", "SortOptions", "SortOutcome", "State"]
