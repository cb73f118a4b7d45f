# fdm_server
