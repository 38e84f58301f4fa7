# conda alternative to `pip install -e ".[test,workflow]"`: the same packages
name: dam-scour
channels: [conda-forge, bioconda]
dependencies:
  - python>=3.11
  - numba>=0.60
  - llvmlite
  - numpy>=1.26
  - pandas>=2.0
  - scipy>=1.11
  - scikit-learn>=1.3
  - statsmodels>=0.14
  - xarray>=2024.1
  - netcdf4>=1.6.2
  - matplotlib>=3.8
  - pyyaml>=6.0.1
  - tqdm>=4.66
  - meshio>=5.3
  - pytest>=8
  - hypothesis>=6.100
  - ruff>=0.5
  - snakemake>=8.10
  - snakemake-executor-plugin-cluster-generic>=1.0.9
  - pip
  - pip:
      - -e .
