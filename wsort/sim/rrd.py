"""A Rerun recording written atomically: the stream is saved to a temporary ``.rrd``, renamed on commit.

The common part of :class:`~wsort.sim.recording.RerunRecorder` (a run) and
:class:`~wsort.sim.teach_recording.TeachRecording` (a teaching session): opening the stream, committing it,
and aborting it so that nothing half-written is left.
"""

from __future__ import annotations

import uuid
from pathlib import Path
from typing import Any

from wsort.config.atomic_output import AtomicOutput


class RrdFile:
    """An ``.rrd`` file being recorded (``rec``: the Rerun stream), named ``path`` once committed."""

    def _open_rrd(self, rr: Any, path: str | Path, title: str, blueprint: Any = None) -> None:
        self._out = AtomicOutput(path, "--rerun", (".rrd",))
        self.path = self._out.path
        self.rec = rr.RecordingStream("wsort", recording_id=str(uuid.uuid4()))
        if blueprint is None:
            self.rec.save(str(self._out.tmp))
        else:
            self.rec.save(str(self._out.tmp), default_blueprint=blueprint)
        self.rec.send_recording_name(title)
        self._closed = False

    def _commit(self) -> None:
        """The stream is flushed and disconnected: rename the file into place."""
        self._closed = True
        self._out.commit()

    def abort(self) -> None:
        """Stop recording and remove the temporary file (nothing is written at ``path``)."""
        if not self._closed:
            self._closed = True
            try:
                self.rec.disconnect()
            finally:
                self._out.abort()


__all__ = ["RrdFile"]
