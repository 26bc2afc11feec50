# conda / mamba / Binder environment for dhlab: the runtime and JupyterLab only, like
# `make lab`. Keep in step with pyproject.toml's dependencies (tests/test_packaging.py checks
# that both name the same packages with the same lower bounds). To run the tests as well:
#   pip install -e '.[dev]'
name: dhlab
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - numpy>=1.26
  - sympy>=1.12
  - matplotlib>=3.8
  - pandas>=2.1
  - ipywidgets>=8.1
  - pybullet>=3.2.6
  - meshcat-python>=0.3.2
  - anywidget>=0.9
  - pyyaml>=6.0
  - jupyterlab>=4.0
  - pip:
      - -e .
