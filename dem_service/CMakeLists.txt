# dem_core and dem_service (see dem_service/README or issue 3)
