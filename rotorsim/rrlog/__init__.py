"""Run logs as Rerun recordings (.rrd): writing, the default dashboard, reading back.

Take results, never recompute them::

    with RunLog(path, "runup", slug(rotor.name), utc_stamp(), {"rotor": rotor.name}) as log:
        log_rotor(log, rotor)
        log_runup(log, "run1", "run-up", result, rotor)
    recording = open_recording(path)
    recording.series("runs/run1/speed").values      # every sample, float64

Modules: :mod:`.writer` (the file, ids, timelines, events, finalizing),
:mod:`.runs` (time series and decimated geometry of a run), :mod:`.geometry`
(the rotor in 3D), :mod:`.charts` and :mod:`.diagrams` (static charts:
amplitude vs spin speed, Campbell), :mod:`.views` (run-up diagnostics: Bode,
polar, cascade), :mod:`.damping` (the decay traces of ``verify --damping``), :mod:`.steady` (the orbits of
``verify --response``), :mod:`.drive` (a torque-driven run's torques and power),
:mod:`.summary` (critical speeds, checks, tables), :mod:`.blueprint` (the dashboard), :mod:`.reader`.
"""
from .damping import log_damping
from .diagrams import log_amplitude_chart, log_campbell
from .drive import log_drive
from .geometry import log_rotor
from .names import APPLICATION_ID, SPEED_TIMELINE, TIME
from .reader import Recording, RecordingError, Series, open_recording, read_series
from .response import log_response
from .runs import log_runup
from .steady import log_steady
from .summary import log_critical_speeds, log_growth, log_verification, runup_table
from .views import log_diagnostics
from .writer import RunLog, default_path, slug, utc_stamp

__all__ = ["APPLICATION_ID", "Recording", "RecordingError", "RunLog", "SPEED_TIMELINE", "Series", "TIME",
           "default_path", "log_amplitude_chart", "log_campbell", "log_critical_speeds", "log_damping",
           "log_diagnostics", "log_drive", "log_growth", "log_response", "log_rotor", "log_runup", "log_steady",
           "log_verification",
           "open_recording", "read_series", "runup_table", "slug", "utc_stamp"]
