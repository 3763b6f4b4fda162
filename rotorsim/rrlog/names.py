"""Names shared by the writer, the blueprint and the reader: ids, timelines, fixed entity paths."""

APPLICATION_ID = "rotorsim"
#: Duration timeline: seconds from the start of each run.
TIME = "time"
#: Sequence timeline: the spin speed rounded to 1 mrad/s (a Rerun timeline holds integers).
SPEED_TIMELINE = "spin_speed_mrad_s"
INFO = "run/info"
EVENTS = "events"
ROTOR = "rotor"
RUNS = "runs"
CHARTS = "charts"
CHECKS = "checks"
