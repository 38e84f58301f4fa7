# Conda environment of every rule (used with --sdm conda); the project itself from source.
channels: [conda-forge]
dependencies:
  - python>=3.11
  - numba>=0.59
  - numpy>=1.26
  - pandas>=2.0
  - scipy>=1.11
  - xarray>=2024.1
  - netcdf4>=1.6
  - matplotlib>=3.8
  - pyyaml>=6.0
  - tqdm>=4.66
  - meshio>=5.3
  - pip
  - pip:
      - -e ../..
