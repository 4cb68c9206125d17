"""Teaching: watch a demonstration through the fixed scene camera and learn the sorting rule (rules.yaml)."""

from wsort.teach.learner import LearnedDrop, Learner, LearnState, Track

__all__ = ["LearnState", "LearnedDrop", "Learner", "Track"]
