"""scripts/stability_map: a numerical stability map of the coupled DEM-FDM unit cell (standard library and tomli_w;
the picture is drawn by stability_plot.py under Debian's /usr/bin/python3 with matplotlib)."""
