{
  "format": "tsgflow/1",
"nodes": [
    [2,0 , 0],
[1, 0, 0],
  [1, 0, 0],
 [1, 1, 0],   [0, 1, 0.5],
[.5, 0.5, 1]],
 "bars": [   {"nodes": [1, 2], "mass":1, "diameter":.02}, {"nodes":[3,4], "mass": 1, "diameter": .02}, {"nodes":[5, 6], "mass":0.8, "diameter":.03} ],
  "strings": [{"nodes": [1, 4],"stiffness": 1.},
 {"nodes": [4, 6], "stiffness": 502,"force_density": 10}, {"nodes":[1, 6], "stiffness": 1}
 
  ],  "loads": [{"node":6, "force": [0, 0, 61]}
],  "initial_velocities":[
  [0, 0, 0],[0, 0, 0],  [0, 0, 0],
  [0, 0, 70],
 [0, 0,0],  [0.1,0.1,0]
],
"fluid":{
  
 "velocity": [.5, 0,0],
"coefficients": { "pressure":0,"added_mass":1, "coupling": 2},
  "flow": "shear",
   "shear": {"z0":-1, "height": 2}},
  "simulation": {   "method": "verner65",
  "atol": 2e-09,
"min_step": 1e-12,
"max_drift":0.0001
 }}
