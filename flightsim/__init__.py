"""flightsim: the 6-DOF flight model on the aero database, trim, stability and time histories.

Empty so far: the flight-simulation issue builds it on `aerodb.model.Model.loads`.
"""
