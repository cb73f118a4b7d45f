# dem_server
