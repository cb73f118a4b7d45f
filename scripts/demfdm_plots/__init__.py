"""Figures of a coupled DEM-FDM stone-column run (scripts/plot_results DIR).

Modules, one concept each:
  cli                   the command line, exit codes, the list of figures
  errors                BadInput (exit 2) and SkippedPlot (a figure whose inputs are missing)
  measured_csv          the measured load-settlement overlay (settlement_mm, stress_kPa)
  run_results           results.h5 of the FDM side: history, geometry, interface profiles, scenario title
  snapshot_matching     which DEM and FDM snapshot belongs to which interface profile (settlement)
  figure_style          the common look (fonts, sizes, title with the scenario's name, saving)
  load_settlement       load_settlement.png
  stress_concentration  stress_concentration.png
  force_chains          force_chains_<s>mm.png
  shear_stress          shear_stress_<s>mm.png
  bulging_profile       bulging_profile.png
"""
