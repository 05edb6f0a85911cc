# fluid_core and fluid_service
