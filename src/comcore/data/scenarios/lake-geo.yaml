# The paper's lake setting on real coordinates: a 70 m x 70 m square of the Lower Lake,
# Bhopal (south-west corner 23.2504 N, 77.3834 E), in 10 m cells, with a shore, a jetty and a
# shoal of our own making (lake-shore.geojson; not survey data). Starts and goals are given
# in latitude and longitude and snapped to the cells that contain them.
name: lake-geo
origin: {lat: 23.2504, lon: 77.3834}
land: lake-shore.geojson
grid: {width: 7, height: 7, cell_size: 10}
vessels:
  - {id: dolphin, start: {lat: 23.2507160, lon: 77.3835466}, goal: {lat: 23.2507160, lon: 77.3840352}, heading: E}
  - {id: ghost, start: {lat: 23.2507160, lon: 77.3840352}, goal: {lat: 23.2507160, lon: 77.3835466}, heading: W}
  - {id: skiff, start: {lat: 23.2504451, lon: 77.3838397}, goal: {lat: 23.2509869, lon: 77.3838397}, heading: N}
