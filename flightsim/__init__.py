"""flightsim: the vehicle's flight data and, to come, the 6-DOF model on the aero database.

Modules: `vehicle` (a vehicle file's mass, inertia, propulsion, viscous drag and control
increments, `load_vehicle`). Trim, stability and time histories are the flight-simulation
issue's, on `aerodb.model.Model.loads`.
"""
