"""DEM normal impacts (build/bin/dem_impact) over the time step, against VERIFICATION.md's closed-form contact
duration and coefficient of restitution. The knob is the time step as a fraction of the exact contact duration;
the wall time is dem_impact's own timing of one impact (the fastest of its repetitions)."""
import json
import os

from . import runs
from .ladder import Row

CASES = {
    "dem_impact_undamped": ("none", "no damping: t_c = pi / omega, e = 1"),
    "dem_impact_viscous": ("viscous", "viscous beta = 0.3: t_c = pi / (omega sqrt(1 - beta^2)), e = exp(...)"),
    "dem_impact_local": ("local", "local alpha = 0.3: t_c = pi/(2 omega)(...), e = sqrt((1 - alpha)/(1 + alpha))"),
}
FULL_STEPS = [5, 10, 20, 50, 100, 200, 500, 1000, 5000]
QUICK_STEPS = [10, 100, 1000]
DEFINITION = "max(|t_c / t_c,exact - 1|, |e / e_exact - 1|), disk on a wall"


def run_case(ctx, name, steps_ladder):
    damping, reference = CASES[name]
    rows = []
    for steps in steps_ladder:
        argv = [os.path.join(ctx.bin_dir, "dem_impact"), "--pair", "wall", "--damping", damping,
                "--steps-per-contact", str(steps), "--repeat", "7"]
        row = Row(name, "dt_over_contact_time", f"{1.0 / steps:.4g}", error_definition=DEFINITION, reference=reference)
        code, out, _, err = runs.stdout_of(argv, ctx.timeout_s)
        if code != 0:
            row.status, row.note = "failed", f"exit {code}: {err.strip()[-200:]}"
        else:
            d = json.loads(out)
            row.wall_time_s = row.cpu_time_s = d["wall_time_s"]  # one thread, timed inside
            row.error = max(abs(d["duration_error"]), abs(d["restitution_error"]))
            row.note = (f"{steps} steps per contact; duration {d['duration_error']:+.2e}, "
                        f"restitution {d['restitution_error']:+.2e}")
        ctx.report(row)
        rows.append(row)
    return rows
