"""What the stability map runs: each case is a set of dotted-key overrides of the base scenario (the small
coupled cell of tests/coupled/small_cell.toml by default). `quick_plan` is a handful of cases for the test;
`full_plan` the whole map.

Knobs (keys of the unit-cell scenario, read by fdm_server/coupled/src/unit_cell_scene.cpp and the DEM side):
  coupling.time_step_safety   fraction of the step the DEM side reports, itself 0.5 x its critical step
                              (dem_server/coupled): 2 is the DEM's estimated critical step. Beyond it the DEM
                              side refuses the step unless dem.force_timestep = true, which the map sets so
                              that the detectors, not the guard, decide; one case keeps the guard.
  dem.wall.kn (ks = kn / 2)   against clay.mohr_coulomb.young: stiffness ratio kn / (E x 1 m thickness)
  clay.mohr_coulomb.young     the other side of the same ratio
  loading.footing_velocity    m/s, the footing's speed (allowed (0, 10))
  clay.grid.distortion        fraction of the local zone size by which interior grid nodes move
"""

SAFETY = "coupling.time_step_safety"
FORCE = "dem.force_timestep"
WALL_KN = "dem.wall.kn"
WALL_KS = "dem.wall.ks"
YOUNG = "clay.mohr_coulomb.young"
VELOCITY = "loading.footing_velocity"
DISTORTION = "clay.grid.distortion"

# The value of each knob in the base scenario when it does not set it (the scenario readers' defaults).
DEFAULTS = {SAFETY: 0.8, FORCE: False, DISTORTION: 0.0}

# The DEM side reports half its critical step, so a safety factor above this steps beyond critical.
CRITICAL_SAFETY = 2.0


# The standalone engines (`dem_server run`, `fdm_server run`) on scenes of scenarios/, made small and short:
#   DEM: the servo-controlled biaxial test shrunk to about 120 disks and 1 % axial strain; dem.safety_factor is
#        the automatic step's fraction of the critical step (above 1 only with dem.force_timestep = true).
#   FDM: the patch test in dynamic mode; fdm.dynamic_safety is the fraction of 2 sqrt(m / K) (K the nodal
#        stiffness row sum, an upper bound of the stiffness: 1 is still stable).
DEM_SCENE = ("scenarios", "dem_biaxial.toml")
DEM_SMALL = {"biaxial.width": 0.06, "biaxial.height": 0.12, "biaxial.max_axial_strain": 0.01}
DEM_SAFETY = "dem.safety_factor"
FDM_SCENE = ("scenarios", "fdm_patch.toml")
FDM_DYNAMIC = {"fdm.time_step_mode": "dynamic"}
FDM_SAFETY = "fdm.dynamic_safety"


class Case:
    """One run. engine "coupled": `scripts/demfdm run` on the base scenario; "dem" / "fdm": that server's
    `run` on `scene` (a path under the repository)."""

    def __init__(self, name, sweep, overrides, baseline=False, engine="coupled", scene=None):
        self.name = name
        self.sweep = sweep
        self.overrides = dict(overrides)
        self.baseline = baseline
        self.engine = engine
        self.scene = scene


def _dem_alone(safety, force=True):
    overrides = {**DEM_SMALL, DEM_SAFETY: safety}
    if force:
        overrides[FORCE] = True
    suffix = "" if force else "_guard"
    return Case(f"dem_alone_safety{_g(safety)}{suffix}", "dem_alone", overrides, engine="dem", scene=DEM_SCENE)


def _fdm_alone(safety):
    return Case(f"fdm_alone_safety{_g(safety)}", "fdm_alone", {**FDM_DYNAMIC, FDM_SAFETY: safety}, engine="fdm",
                scene=FDM_SCENE)


def _g(value):
    return f"{value:g}".replace("+", "")


def _wall(kn):
    return {WALL_KN: kn, WALL_KS: 0.5 * kn}


def quick_plan():
    """About ten short runs (a few seconds each): the baseline, each knob once well inside and once beyond
    what is stable or allowed."""
    return [
        Case("baseline", "baseline", {}, baseline=True),
        Case("safety_3.0", "time_step", {SAFETY: 3.0, FORCE: True}),
        Case("safety_10.0", "time_step", {SAFETY: 10.0, FORCE: True}),
        Case("safety_4.0_guard", "time_step", {SAFETY: 4.0}),
        Case("safety_12.0", "time_step", {SAFETY: 12.0, FORCE: True}),
        Case("young_3e8", "clay_modulus", {YOUNG: 3.0e8}),
        Case("velocity_9.99", "loading_rate", {VELOCITY: 9.99}),
        Case("velocity_100", "loading_rate", {VELOCITY: 100.0}),
        Case("distortion_0.2", "distortion", {DISTORTION: 0.2}),
        Case("distortion_0.45", "distortion", {DISTORTION: 0.45}),
        Case("distortion_0.5", "distortion", {DISTORTION: 0.5}),
        _dem_alone(0.8),
        _dem_alone(10.0),
        _dem_alone(1.5, force=False),
        _fdm_alone(0.5),
        _fdm_alone(10.0),
    ]


def full_plan():
    cases = [Case("baseline", "baseline", {}, baseline=True)]
    # 2-D map: time-step safety factor against the wall stiffness (so the stiffness ratio kn / E).
    for kn in (5.0e5, 5.0e6, 5.0e7, 5.0e8, 5.0e9):
        for safety in (0.2, 0.5, 0.8, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0):
            cases.append(Case(f"map_kn{_g(kn)}_safety{_g(safety)}", "time_step_x_stiffness",
                              {SAFETY: safety, FORCE: True, **_wall(kn)}))
    cases.append(Case("safety_4_guard", "time_step", {SAFETY: 4.0}))  # the DEM's time-step guard
    cases.append(Case("safety_12", "time_step", {SAFETY: 12.0, FORCE: True}))  # outside the allowed range
    for young in (3.0e3, 3.0e4, 3.0e5, 3.0e7, 3.0e8, 3.0e9, 3.0e10):
        cases.append(Case(f"young_{_g(young)}", "clay_modulus", {YOUNG: young}))
    for velocity in (0.03, 0.1, 1.0, 3.0, 9.99, 100.0):
        cases.append(Case(f"velocity_{_g(velocity)}", "loading_rate", {VELOCITY: velocity}))
    for distortion in (0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5):
        cases.append(Case(f"distortion_{_g(distortion)}", "distortion", {DISTORTION: distortion}))
    # Distortion with a large settlement (45 % of the cell height) and grains stiff enough not to give
    # way first: the distorted clay zones are driven toward folding.
    for distortion in (0.0, 0.1, 0.2, 0.24):
        cases.append(Case(f"distortion_{_g(distortion)}_deep", "distortion_deep",
                          {DISTORTION: distortion, "loading.target_settlement": 0.045, VELOCITY: 1.0,
                           "dem.ball.kn": 1.0e9, "dem.ball.ks": 5.0e8, **_wall(1.0e9)}))
    for safety in (0.2, 0.5, 0.8, 1.0, 1.5, 2.0, 3.0, 5.0, 10.0, 12.0):
        cases.append(_dem_alone(safety))
    cases.append(_dem_alone(1.5, force=False))  # refused by the scene reader without force_timestep
    for safety in (0.2, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 10.0, 12.0):
        cases.append(_fdm_alone(safety))
    return cases
