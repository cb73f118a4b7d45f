"""The classes a run of the stability map falls into, and which of them must never happen."""

STABLE = "stable"                  # exit 0 and every number of summary.json finite
DETECTOR = "stopped by detector"   # exit 1 with a server's diagnostic "instability at cycle N: ENTITY QUANTITY ..."
REFUSED = "refused"                # exit 2: the scenario validation refused a value (the message names the key),
                                   # or the DEM side refused a step above its critical one (dem.force_timestep)
FAILED = "failed"                  # exit 1 without an instability diagnostic (another runtime failure)
SILENT_NAN = "silent NaN"          # exit 0 but NaN or Inf in summary.json (or no summary at all)
CRASH = "crash"                    # ended by a signal, or an exit code other than 0, 1, 2
HANG = "hang"                      # killed by the sweep's own timeout

ALL = (STABLE, DETECTOR, REFUSED, FAILED, SILENT_NAN, CRASH, HANG)

# Classes a run must never fall into: the map exits non-zero when any run does. A run that fails (exit 1)
# without naming an instability is counted as well: a failure has to say what went wrong.
MUST_NEVER = (FAILED, SILENT_NAN, CRASH, HANG)

# Kinds of detector diagnostics, matched in order on the diagnostic text (core/.../instability_error.hpp
# and the detectors in dem_server/engine/model.cpp and fdm_server/engine/src/solver.cpp).
DETECTOR_KINDS = (
    ("(omega dt)^2 of its motion", "motion frequency"),
    ("(inverted)", "inverted zone"),
    ("overlap ratio", "overlap"),
    ("energy", "energy growth"),
    ("displacement per cycle", "node speed"),
    ("grew tenfold", "force growth"),
    ("is not finite", "non-finite"),
)


def detector_kind(diagnostic):
    for pattern, kind in DETECTOR_KINDS:
        if pattern in diagnostic:
            return kind
    return "other"
