#!/usr/bin/env python3
"""Prints one DEM drum run's conditions for the continuum scripts, on one line:
rpm fill theta_deg shear_rate rho1 rho2 d1 d2 (species 1 = [material]/[particle], 2 = [species2]).
Usage: dem_conditions.py RUN.json"""
import json
import sys
import tomllib

j = json.load(open(sys.argv[1]))
t = tomllib.loads(j["case_resolved_toml"])
d1 = t["particle"]["d"]
print(t["tumbler"]["rpm"], j["fill"], j["dynamic_angle"], j["layer_shear_rate"], t["material"]["rho"],
      t["species2"]["rho"], d1, d1 * t["species2"]["d_ratio"])
