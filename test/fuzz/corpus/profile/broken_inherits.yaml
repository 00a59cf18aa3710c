inherits: generic_marlin
