# Conda environment of every rule (snakemake --sdm conda): the solver's dependencies
# from conda-forge; the solver itself is installed by sph.post-deploy.sh from the
# workflow's own source tree, so a clone runs as it is, at its own version.
channels: [conda-forge]
dependencies:
  - python>=3.11
  - pip
  - numba>=0.60
  - llvmlite
  - numpy>=1.26
  - pandas>=2.0
  - scipy>=1.11
  - scikit-learn>=1.3
  - statsmodels>=0.14
  - xarray>=2024.1
  - netcdf4>=1.6.2
  - matplotlib-base>=3.8
  - pyyaml>=6.0.1
  - tqdm>=4.66
  - meshio>=5.3
