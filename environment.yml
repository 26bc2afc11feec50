# conda / mamba / Binder environment for dhlab. Keep in step with pyproject.toml
# (tests/test_packaging.py checks that both name the same packages).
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
  - pytest>=8.0
  - nbval>=0.11
  - hypothesis>=6.90
  - playwright>=1.40
  - pip:
      - -e .
